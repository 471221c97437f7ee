// The RCD control file reader of `simulate --control rcd:FILE` (cli/control_file.cpp).
#include "cli/control_file.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return facetray::fuzz::refusal_ok(
      [&] { facetray::cli::parse_rcd_settings(facetray::fuzz::bytes_of(data, size), "fuzz.toml"); });
}
