// The environment readers: an atmosphere density table (`--atmosphere file:CSV`), the five-column attitude
// history (`--attitude csv:FILE`) and a space-weather CSV (`--atmosphere nrlmsise00:space_weather=FILE`). The
// first byte picks which.
#include "environment/atmosphere.hpp"
#include "environment/csv_rows.hpp"
#include "environment/space_weather.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string bytes = facetray::fuzz::bytes_of(data + 1, size - 1);
  return facetray::fuzz::refusal_ok([&] {
    if (data[0] % 3 == 0) {
      const auto atm = facetray::env::TabulatedAtmosphere::from_csv_text(bytes, "fuzz.csv");
      (void)atm.density(400e3);
    } else if (data[0] % 3 == 1) {
      facetray::env::read_numeric_csv_text(bytes, 5, "time_s, q0, q1, q2, q3", "fuzz.csv");
    } else {
      const auto sw = facetray::env::SpaceWeather::from_csv_text(bytes, "fuzz.csv");
      // An instant on the file's last day: the Ap history reaches three days back.
      (void)sw.at(facetray::env::Epoch{static_cast<double>(sw.days().back().day_number) - 0.25});
    }
  });
}
