#pragma once
// UTC epochs: ISO-8601 parsing, Julian dates and Greenwich mean sidereal time (docs/environment.md, "Time").
#include <string>

namespace facetray::env {

// A Julian date on the UTC scale. UTC is used for UT1 (|UT1 - UTC| < 0.9 s) and for TDB (about 69 s off in the
// 2020s): both errors are far below the 0.01 deg of the Sun ephemeris and the accuracy of the dipole field.
struct Epoch {
  double jd = 2451545.0;  // days; 2451545.0 = 2000-01-01T12:00:00
  // The epoch plus t seconds.
  Epoch plus_seconds(double t) const { return {jd + t / 86400.0}; }
  // Julian centuries from J2000.0.
  double centuries_j2000() const;
};

// Julian date of a Gregorian calendar date and time (Meeus, Astronomical Algorithms, Ch. 7; valid for any
// Gregorian date, i.e. from 1582-10-15).
double julian_date(int year, int month, int day, int hour, int minute, double second);

// Parses "YYYY-MM-DDTHH:MM:SS[.fff][Z]" (UTC; a trailing Z is optional, other offsets are refused) or
// "YYYY-MM-DD" (midnight). Throws InputError "where: epoch '...': ..." naming the bad part.
Epoch parse_epoch(const std::string& text, const std::string& where);

// "YYYY-MM-DDTHH:MM:SS.sssZ" for an epoch (rounded to the millisecond).
std::string format_epoch(const Epoch& e);

// The civil (UTC) calendar date of an epoch: what day-of-year driven models (NRLMSISE-00) and daily indices
// (space weather) are keyed by.
struct CivilTime {
  int year = 2000, month = 1, day = 1;
  int day_of_year = 1;          // 1..366
  double seconds_of_day = 0.0;  // [0, 86400)
  long long day_number = 0;     // floor(JD + 0.5): consecutive integers for consecutive civil days
};
CivilTime civil_time(const Epoch& e);

// Greenwich mean sidereal angle in rad, [0, 2 pi), IAU-82 (Vallado Eq. 3-47 / Algorithm 15), for a UT1 date.
double gmst_rad(const Epoch& e);

}  // namespace facetray::env
