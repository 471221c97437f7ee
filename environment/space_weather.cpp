// Space-weather CSV reading and the NRLMSISE-00 index set at an instant (environment/space_weather.hpp).
#include "environment/space_weather.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "tables/input_error.hpp"
#include "tables/text_io.hpp"

namespace facetray::env {

namespace {

std::string date_text(long long day_number) {
  return format_epoch(Epoch{static_cast<double>(day_number) - 0.5}).substr(0, 10);
}

// "YYYY-MM-DD" as a civil day number, or nullopt: parse_epoch's calendar checks, without its message.
std::optional<long long> parse_date(std::string_view s) {
  s = text::trim(s);
  if (s.size() != 10) return std::nullopt;
  try {
    return civil_time(parse_epoch(std::string(s), "DATE")).day_number;
  } catch (const InputError&) {
    return std::nullopt;
  }
}

}  // namespace

SpaceWeather SpaceWeather::from_csv(const std::filesystem::path& path) {
  return from_csv_text(text::read_file(path), path);
}

SpaceWeather SpaceWeather::from_csv_text(std::string_view bytes, const std::filesystem::path& name) {
  SpaceWeather sw;
  sw.source_ = name.string();
  const std::string file = name.string();
  const std::vector<std::string> lines = text::split_lines(bytes);
  static const std::vector<std::string> needed = {"DATE", "AP1", "AP2", "AP3", "AP4", "AP5", "AP6", "AP7",
                                                  "AP8",  "AP_AVG", "F10.7_OBS", "F10.7_OBS_CENTER81"};
  std::vector<int> col(needed.size(), -1);
  size_t k = 0;
  for (; k < lines.size(); ++k) {
    const std::string_view l = text::trim(lines[k]);
    if (l.empty() || l[0] == '#') continue;
    const auto fields = text::split(l, ',');
    for (size_t c = 0; c < fields.size(); ++c)
      for (size_t n = 0; n < needed.size(); ++n)
        if (text::trim(fields[c]) == needed[n]) col[n] = static_cast<int>(c);
    for (size_t n = 0; n < needed.size(); ++n)
      if (col[n] < 0)
        throw InputError(located(file, static_cast<int>(k + 1),
                                 "the header has no " + needed[n] +
                                     " column (a space-weather CSV needs DATE, AP1..AP8, AP_AVG, F10.7_OBS and "
                                     "F10.7_OBS_CENTER81, as in CelesTrak's SW-All.csv)"));
    ++k;
    break;
  }
  if (k > lines.size() || std::all_of(col.begin(), col.end(), [](int c) { return c < 0; }))
    throw InputError(file + ": no header line (expected CelesTrak's SW-All.csv columns)");
  const int max_col = *std::max_element(col.begin(), col.end());
  for (; k < lines.size(); ++k) {
    const std::string_view l = text::trim(lines[k]);
    const int line = static_cast<int>(k + 1);
    if (l.empty() || l[0] == '#') continue;
    const auto f = text::split(l, ',');
    if (static_cast<int>(f.size()) <= max_col)
      throw InputError(located(file, line, std::to_string(f.size()) + " fields, but the header's columns need " +
                                               std::to_string(max_col + 1)));
    const auto date = parse_date(f[col[0]]);
    if (!date)
      throw InputError(located(file, line, "DATE '" + std::string(text::trim(f[col[0]])) + "' is not YYYY-MM-DD"));
    // Predicted months carry F10.7 but no Ap: they cannot drive the Ap history, so they are skipped.
    bool empty = false;
    for (size_t n = 1; n < needed.size(); ++n) empty = empty || text::trim(f[col[n]]).empty();
    if (empty) continue;
    Day d;
    d.day_number = *date;
    d.line = line;
    double v[11];
    for (size_t n = 1; n < needed.size(); ++n) {
      const auto x = text::parse_double(f[col[n]]);
      if (!x || *x < 0.0)
        throw InputError(located(file, line, needed[n] + " '" + std::string(text::trim(f[col[n]])) +
                                                 "' is not a non-negative number"));
      v[n - 1] = *x;
    }
    std::copy(v, v + 8, d.ap3h.begin());
    d.ap_daily = v[8];
    d.f107_obs = v[9];
    d.f107_obs_center81 = v[10];
    if (!sw.days_.empty() && d.day_number <= sw.days_.back().day_number)
      throw InputError(located(file, line, "DATE " + date_text(d.day_number) + " does not follow " +
                                               date_text(sw.days_.back().day_number) + " (dates must increase)"));
    sw.days_.push_back(d);
  }
  if (sw.days_.empty()) throw InputError(file + ": no day with F10.7 and all eight 3-hourly Ap values");
  return sw;
}

const SpaceWeather::Day& SpaceWeather::day(long long n, const Epoch& epoch) const {
  auto it = std::lower_bound(days_.begin(), days_.end(), n, [](const Day& d, long long x) { return d.day_number < x; });
  if (it == days_.end() || it->day_number != n)
    throw InputError(source_ + ": no space weather for " + date_text(n) + ", which NRLMSISE-00 needs at " +
                     format_epoch(epoch) + " (the file covers " + date_text(days_.front().day_number) + " .. " +
                     date_text(days_.back().day_number) + ")");
  return *it;
}

SolarGeomagneticIndices SpaceWeather::at(const Epoch& epoch) const {
  const CivilTime c = civil_time(epoch);
  const Day& today = day(c.day_number, epoch);
  SolarGeomagneticIndices out;
  out.f107 = day(c.day_number - 1, epoch).f107_obs;
  out.f107a = today.f107_obs_center81;
  out.ap = today.ap_daily;
  // 3-hour slots counted back from the current one: slot 0 is now, slot s lies 3s hours earlier.
  const int now = std::min(7, static_cast<int>(c.seconds_of_day / 10800.0));
  auto slot = [&](int back) {
    const int idx = now - back;
    const long long dn = c.day_number + static_cast<long long>(std::floor(idx / 8.0));
    return day(dn, epoch).ap3h[static_cast<size_t>(((idx % 8) + 8) % 8)];
  };
  auto mean8 = [&](int first) {
    double s = 0.0;
    for (int b = first; b < first + 8; ++b) s += slot(b);
    return s / 8.0;
  };
  out.ap_history = {today.ap_daily, slot(0), slot(1), slot(2), slot(3), mean8(4), mean8(12)};
  return out;
}

}  // namespace facetray::env
