// The build checkpoint reader (builder/checkpoint.cpp: `build --resume`).
#include "builder/checkpoint.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return facetray::fuzz::refusal_ok(
      [&] { facetray::read_checkpoint_bytes(facetray::fuzz::bytes_of(data, size), "fuzz.partial"); });
}
