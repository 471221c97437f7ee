// The environment readers (environment/csv_rows.cpp): an atmosphere density table (`--atmosphere file:CSV`) and
// the five-column attitude history (`--attitude csv:FILE`). The first byte picks which.
#include "environment/atmosphere.hpp"
#include "environment/csv_rows.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string bytes = facetray::fuzz::bytes_of(data + 1, size - 1);
  return facetray::fuzz::refusal_ok([&] {
    if (data[0] % 2 == 0) {
      const auto atm = facetray::env::TabulatedAtmosphere::from_csv_text(bytes, "fuzz.csv");
      (void)atm.density(400e3);
    } else {
      facetray::env::read_numeric_csv_text(bytes, 5, "time_s, q0, q1, q2, q3", "fuzz.csv");
    }
  });
}
