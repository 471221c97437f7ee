#pragma once
// Daily solar and geomagnetic indices for NRLMSISE-00 from a space-weather CSV in CelesTrak's SW-All.csv layout
// (docs/environment.md, "Space weather"): F10.7 and the eight 3-hourly Ap values of each day.
#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "environment/epoch.hpp"

namespace facetray::env {

// What NRLMSISE-00 takes from space weather at one instant (Picone et al. 2002; the model's input notes).
struct SolarGeomagneticIndices {
  double f107 = 150.0;   // observed F10.7 of the previous day, sfu
  double f107a = 150.0;  // observed F10.7 averaged over 81 days centred on the day, sfu
  double ap = 4.0;       // daily Ap of the day
  // Daily Ap; the 3-hour ap of the current interval and of 3, 6 and 9 h before; the means of the eight 3-hour
  // values 12-33 h and 36-57 h before.
  std::array<double, 7> ap_history{};
};

class SpaceWeather {
 public:
  struct Day {
    long long day_number = 0;  // CivilTime::day_number of DATE
    std::array<double, 8> ap3h{};
    double ap_daily = 0.0, f107_obs = 0.0, f107_obs_center81 = 0.0;
    int line = 0;
  };

  // A CSV with a header naming at least DATE (YYYY-MM-DD), AP1..AP8, AP_AVG, F10.7_OBS and F10.7_OBS_CENTER81,
  // in any order among other columns (CelesTrak's SW-All.csv has them all). Rows whose needed fields are empty
  // (CelesTrak's monthly predictions) are skipped. InputError file:line for a missing column, a malformed date or
  // number, negative indices and dates that do not strictly increase.
  static SpaceWeather from_csv(const std::filesystem::path& path);
  static SpaceWeather from_csv_text(std::string_view bytes, const std::filesystem::path& name);

  // The indices at an epoch; InputError naming the date when a needed day (that day, the previous day, and the
  // two before for the Ap history) is not in the file.
  SolarGeomagneticIndices at(const Epoch& epoch) const;
  const std::vector<Day>& days() const { return days_; }
  const std::string& source() const { return source_; }

 private:
  const Day& day(long long day_number, const Epoch& epoch) const;
  std::vector<Day> days_;  // consecutive or not; sorted by day_number
  std::string source_;
};

}  // namespace facetray::env
