// The direction file reader of `solve --dirs` and `query --dirs` (cli/directions.cpp).
#include "cli/directions.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return facetray::fuzz::refusal_ok(
      [&] { facetray::cli::parse_direction_text(facetray::fuzz::bytes_of(data, size), "fuzz.txt"); });
}
