// The EXR table reader (tables/exr_io.cpp): facetray's header walk, then OpenEXR, then the table checks.
#include "tables/exr_io.hpp"
#include "tables/table.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return facetray::fuzz::refusal_ok(
      [&] { facetray::Table(facetray::read_exr_bytes(facetray::fuzz::bytes_of(data, size), "fuzz.exr")); });
}
