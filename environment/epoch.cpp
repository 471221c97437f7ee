// ISO-8601 UTC epochs, Julian dates and GMST (environment/epoch.hpp).
#include "environment/epoch.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <regex>

#include "environment/constants.hpp"
#include "tables/input_error.hpp"

namespace facetray::env {

namespace {

bool leap_year(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

int days_in_month(int y, int m) {
  static constexpr int days[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return m == 2 && leap_year(y) ? 29 : days[m - 1];
}

// Inverse of julian_date for formatting: Meeus Ch. 7 (calendar date from JD), Gregorian branch.
void calendar_from_jd(double jd, int& year, int& month, int& day, double& day_fraction) {
  const double z = std::floor(jd + 0.5);
  day_fraction = jd + 0.5 - z;
  const double alpha = std::floor((z - 1867216.25) / 36524.25);
  const double a = z + 1 + alpha - std::floor(alpha / 4);
  const double b = a + 1524;
  const double c = std::floor((b - 122.1) / 365.25);
  const double d = std::floor(365.25 * c);
  const double e = std::floor((b - d) / 30.6001);
  day = static_cast<int>(b - d - std::floor(30.6001 * e));
  month = static_cast<int>(e < 14 ? e - 1 : e - 13);
  year = static_cast<int>(month > 2 ? c - 4716 : c - 4715);
}

}  // namespace

double Epoch::centuries_j2000() const { return (jd - kJulianDateJ2000) / kDaysPerJulianCentury; }

double julian_date(int year, int month, int day, int hour, int minute, double second) {
  // Meeus, Astronomical Algorithms (1998), Eq. 7.1, Gregorian calendar (B = 2 - A + A/4).
  int y = year, m = month;
  if (m <= 2) {
    y -= 1;
    m += 12;
  }
  const int a = y / 100;
  const int b = 2 - a + a / 4;
  const double day_fraction = (hour + (minute + second / 60.0) / 60.0) / 24.0;
  return std::floor(365.25 * (y + 4716)) + std::floor(30.6001 * (m + 1)) + day + b - 1524.5 + day_fraction;
}

Epoch parse_epoch(const std::string& text, const std::string& where) {
  auto fail = [&](const std::string& why) -> Epoch {
    throw InputError(where + ": epoch '" + text + "': " + why +
                     " (expected UTC ISO-8601 like 2026-03-20T00:00:00 or 2026-03-20T00:00:00Z)");
  };
  static const std::regex full(R"((\d{4})-(\d{2})-(\d{2})(?:[T ](\d{2}):(\d{2}):(\d{2}(?:\.\d+)?)([Zz]?))?)");
  static const std::regex offset(R"(.*T\d{2}:\d{2}:\d{2}(\.\d+)?[+-]\d{2}:?\d{2})");
  std::smatch m;
  if (!std::regex_match(text, m, full)) {
    if (std::regex_match(text, offset)) return fail("only UTC is supported (drop the offset or write Z)");
    return fail("not a date-time");
  }
  const int year = std::stoi(m[1]), month = std::stoi(m[2]), day = std::stoi(m[3]);
  const int hour = m[4].matched ? std::stoi(m[4]) : 0, minute = m[5].matched ? std::stoi(m[5]) : 0;
  const double second = m[6].matched ? std::stod(m[6]) : 0.0;
  if (year < 1583) return fail("year must be 1583 or later (Gregorian calendar)");
  if (month < 1 || month > 12) return fail("month must be 01..12");
  if (day < 1 || day > days_in_month(year, month))
    return fail("day must be 01.." + std::to_string(days_in_month(year, month)) + " in that month");
  if (hour > 23) return fail("hour must be 00..23");
  if (minute > 59) return fail("minute must be 00..59");
  if (!(second < 60.0)) return fail("second must be below 60 (leap seconds are not represented)");
  return {julian_date(year, month, day, hour, minute, second)};
}

std::string format_epoch(const Epoch& e) {
  // Civil day number z (JD at noon of that date) and milliseconds since its midnight, carried on rounding.
  double z = std::floor(e.jd + 0.5);
  long long ms = std::llround((e.jd + 0.5 - z) * 86400000.0);
  if (ms >= 86400000LL) {
    z += 1.0;
    ms -= 86400000LL;
  }
  int year = 0, month = 0, day = 0;
  double frac = 0.0;
  calendar_from_jd(z, year, month, day, frac);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02lld:%02lld:%02lld.%03lldZ", year, month, day, ms / 3600000,
                (ms / 60000) % 60, (ms / 1000) % 60, ms % 1000);
  return buf;
}

CivilTime civil_time(const Epoch& e) {
  CivilTime c;
  const double z = std::floor(e.jd + 0.5);
  double frac = 0.0;
  calendar_from_jd(z, c.year, c.month, c.day, frac);
  c.day_number = static_cast<long long>(z);
  c.seconds_of_day = std::clamp((e.jd + 0.5 - z) * kSecondsPerDay, 0.0, std::nextafter(kSecondsPerDay, 0.0));
  c.day_of_year = c.day;
  for (int m = 1; m < c.month; ++m) c.day_of_year += days_in_month(c.year, m);
  return c;
}

double gmst_rad(const Epoch& e) {
  const double t = e.centuries_j2000();
  // IAU-82 GMST in seconds of time (Vallado Eq. 3-47): 67310.54841 + (876600 h + 8640184.812866) T + ...
  double s = 67310.54841 + (876600.0 * 3600.0 + 8640184.812866) * t + 0.093104 * t * t - 6.2e-6 * t * t * t;
  s = std::fmod(s, kSecondsPerDay);
  if (s < 0) s += kSecondsPerDay;
  return s / kSecondsPerDay * 2.0 * kPi;  // 86400 s of sidereal time = 360 deg
}

}  // namespace facetray::env
