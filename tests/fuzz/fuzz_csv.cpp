// The CSV table reader (tables/csv_io.cpp), then the checks a loaded table passes (Table).
#include "tables/csv_io.hpp"
#include "tables/table.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return facetray::fuzz::refusal_ok(
      [&] { facetray::Table(facetray::read_csv_text(facetray::fuzz::bytes_of(data, size), "fuzz.csv")); });
}
