// facetray's own OBJ reader (geometry/obj_reader.cpp), then the mesh checks every reader's output passes.
#include "geometry/mesh.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return facetray::fuzz::refusal_ok([&] { facetray::read_mesh_bytes(facetray::fuzz::bytes_of(data, size), "fuzz.obj"); });
}
