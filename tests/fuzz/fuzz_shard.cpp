// The shard file reader (builder/shard_file.cpp: `facetray merge`).
#include "builder/shard_file.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return facetray::fuzz::refusal_ok(
      [&] { facetray::read_shard_bytes(facetray::fuzz::bytes_of(data, size), "fuzz.shard"); });
}
