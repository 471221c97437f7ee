#pragma once
// Internal: the building blocks of NRLMSISE-00 (environment/nrlmsise00_terms.cpp), shared with the profile code in
// environment/nrlmsise00.cpp. Names follow the NRL Fortran release and Brodowski's C port (tselec, glatf, ccor,
// ccor2, scalh, dnet, spline, splint, splini, densu, densm, globe7, glob7s) so that each can be checked against
// them; units are the model's own cgs ones (km, cm^-3, g/cm^3, K, cm/s^2).
#include <array>
#include <span>

namespace facetray::env::nrlmsise_detail {

// One evaluation point, as the model equations read it (already validated).
struct Point {
  double day_of_year = 1, seconds_ut = 0, altitude_km = 0, latitude_deg = 0, longitude_deg = 0, local_solar_time_h = 0,
         f107a = 150, f107 = 150, ap = 4;
  std::array<double, 7> ap_history{};  // read only when sw[9] == -1
};

// Switch values as the equations use them: sw multiplies main effects, swc cross terms (tselec).
struct Switches {
  std::array<double, 24> sw{}, swc{};
};

// What one call of the model shares between its parts. The reference keeps these in static variables (COMMON
// blocks in the Fortran); here they live in one object per call, so the model is reentrant.
struct Context {
  Point in;
  Switches s;
  double gsurf = 0, re = 0;  // surface gravity (cm/s^2) and effective Earth radius (km) at the latitude (glatf)
  // Associated Legendre functions plg[m][n] = P_n^m(sin lat), and sin/cos of 1-3 times the local-time angle:
  // set by globe7, reused by glob7s.
  std::array<std::array<double, 9>, 4> plg{};
  double stloc = 0, ctloc = 0, s2tloc = 0, c2tloc = 0, s3tloc = 0, c3tloc = 0;
  double dfa = 0;   // F10.7A - 150 (globe7)
  double apdf = 0;  // the daily-Ap activity function (globe7, switch 9 = 1)
  double apt0 = 0;  // the 3-hour-Ap activity function of the last globe7 set that has one (switch 9 = -1)
  // Spline nodes of the temperature profile: zn1 (lower thermosphere), zn2 (mesosphere), zn3 (stratosphere and
  // troposphere) altitudes, with node temperatures tn* and end gradients tgn*.
  std::array<double, 5> zn1{};
  std::array<double, 5> tn1{};
  std::array<double, 2> tgn1{};
  std::array<double, 4> tn2{};
  std::array<double, 2> tgn2{};
  std::array<double, 5> tn3{};
  std::array<double, 2> tgn3{};
  double dm28 = 0;  // fully mixed N2 density at the altitude (gts7, cm^-3): the lower atmosphere starts from it
};

inline constexpr std::array<double, 4> kZn2 = {72.5, 55.0, 45.0, 32.5};       // mesosphere nodes, km
inline constexpr std::array<double, 5> kZn3 = {32.5, 20.0, 15.0, 10.0, 0.0};  // troposphere/stratosphere nodes

Switches tselec(const std::array<int, 24>& switches);
void glatf(double latitude_deg, double& gravity, double& effective_radius);
double ccor(double alt, double r, double h1, double zh);
double ccor2(double alt, double r, double h1, double zh, double h2);
double scalh(const Context& c, double alt, double xm, double temp);
double dnet(double dd, double dm, double zhm, double xmm, double xm);

void spline(std::span<const double> x, std::span<const double> y, double yp1, double ypn, std::span<double> y2);
double splint(std::span<const double> xa, std::span<const double> ya, std::span<const double> y2a, double x);
double splini(std::span<const double> xa, std::span<const double> ya, std::span<const double> y2a, double x);

double densu(Context& c, double alt, double dlb, double tinf, double tlb, double xm, double alpha, double& tz,
             double zlb, double s2);
double densm(const Context& c, double alt, double d0, double xm, double& tz);

double globe7(Context& c, std::span<const double, 150> p);
double glob7s(const Context& c, std::span<const double, 100> p);

}  // namespace facetray::env::nrlmsise_detail
