#pragma once
// NRLMSISE-00 empirical model of the neutral atmosphere, ground to the lower exosphere (Picone, Hedin, Drob &
// Aikin 2002, J. Geophys. Res. 107(A12), 1468). Written for facetray after the NRL Fortran release and Brodowski's
// C port; docs/environment.md, "NRLMSISE-00". Inputs use the model's own units (km, degrees, hours, solar flux
// units); outputs are SI: number densities in m^-3, mass densities in kg/m^3, temperatures in K.
#include <array>
#include <cstddef>
#include <optional>

namespace facetray::env {

struct NrlmsiseInput {
  int year = 0;                   // unused by the model (as in the reference), kept for callers
  int day_of_year = 1;            // 1..366
  double seconds_ut = 0;          // seconds in the day, UT, 0..86400
  double altitude_km = 0;         // geodetic altitude, >= 0
  double latitude_deg = 0;        // geodetic latitude, -90..90
  double longitude_deg = 0;       // geodetic longitude (any finite value; east positive)
  double local_solar_time_h = 0;  // local apparent solar time, hours (any finite value)
  double f107a = 150;             // 81-day mean of F10.7 centred on the day, solar flux units, > 0
  double f107 = 150;              // F10.7 of the previous day, solar flux units, > 0
  double ap = 4;                  // daily magnetic index Ap, >= 0
  // The 3-hour magnetic history (all >= 0): daily Ap, 3 h Ap now, 3 h before, 6 h before, 9 h before, the mean of
  // the eight 3 h values 12..33 h before, and of those 36..57 h before. When set (and switch 9 is 1 or -1) the model
  // uses it in place of `ap` (the reference's switch 9 = -1); its first value, like the reference's, is not used.
  std::optional<std::array<double, 7>> ap_history;
};

// The reference's 24 switches, same numbering: 0 off, 1 on, 2 main effect off but cross terms on.
//   0 unused here (the reference's choice of cgs or SI output; the output is always SI)
//   1 F10.7 effect on mean     2 time independent        3 symmetrical annual      4 symmetrical semiannual
//   5 asymmetrical annual      6 asymmetrical semiannual 7 diurnal                 8 semidiurnal
//   9 daily Ap (-1: use ap_history, which must then be set; 1 uses ap_history too when it is set)
//  10 all UT/longitude effects 11 longitudinal          12 UT and mixed UT/long   13 mixed Ap/UT/long
//  14 terdiurnal              15 departures from diffusive equilibrium            16 all TINF variations
//  17 all TLB variations      18 all TN1 variations     19 all S variations       20 all TN2 variations
//  21 all NLB variations      22 all TN3 variations     23 turbopause scale height variations
struct NrlmsiseSwitches {
  std::array<int, 24> sw{0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
  int& operator[](std::size_t i) { return sw[i]; }
  int operator[](std::size_t i) const { return sw[i]; }
};

struct NrlmsiseOutput {
  // Number densities, m^-3. O, H and N (and anomalous O) are zero below 72.5 km.
  double he = 0, o = 0, n2 = 0, o2 = 0, ar = 0, h = 0, n = 0, anomalous_o = 0;
  double mass_density = 0;                   // kg/m^3, all species but anomalous O (the reference's gtd7)
  double mass_density_with_anomalous_o = 0;  // kg/m^3, "effective" total for drag above 500 km (gtd7d)
  double exospheric_temperature_k = 0;       // global average below 120 km
  double temperature_k = 0;                  // at the altitude
};

// The model at one point (the reference's gtd7 and gtd7d together). Throws facetray::InputError naming the field
// for a non-finite value, day_of_year outside 1..366, seconds_ut outside 0..86400, altitude_km < 0, latitude
// outside -90..90, F10.7 <= 0, a negative Ap, a switch outside 0..2 (-1..2 for switch 9), or switch 9 = -1 without
// ap_history. Thread-safe: it keeps no state between calls.
NrlmsiseOutput nrlmsise00(const NrlmsiseInput& input, const NrlmsiseSwitches& switches = {});

}  // namespace facetray::env
