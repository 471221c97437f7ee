// The SPAD reader (tables/spad_reader.cpp: import-spad and every .spo input) and the independent checker
// (tables/spad_check.cpp: check-spad), which must never throw for file content.
#include "tables/spad_check.hpp"
#include "tables/spad_io.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes = facetray::fuzz::bytes_of(data, size);
  facetray::check_spad_text(bytes, "fuzz.spo");
  return facetray::fuzz::refusal_ok([&] {
    const facetray::SpadRecords r = facetray::parse_spad_text(bytes, "fuzz.spo");
    facetray::table_from_spad_records(r, facetray::SpadKind::srp, 1.0, "fuzz.spo");
  });
}
