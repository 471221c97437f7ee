// NRLMSISE-00 building blocks: switches, gravity, corrections, cubic splines, the temperature/density profiles
// and the two spherical-harmonic expansions (environment/nrlmsise00_terms.hpp).
//
// Written for facetray from the model's description: Picone, Hedin, Drob & Aikin (2002), J. Geophys. Res.
// 107(A12), 1468; Hedin (1987, MSIS-86), J. Geophys. Res. 92(A5), 4649 and Hedin (1991, MSISE-90), J. Geophys.
// Res. 96(A2), 1159, for the equations (the "Eq. A24.." below are numbered as in the reference's comments); checked
// line by line against Brodowski's C port (release 20151122) of the NRL Fortran release (NRLMSISE-00.DIST17), whose
// rounded constants (dgtr, dr, hr, sr, rgas, ...) are kept so that the published check values are reproduced.
#include "environment/nrlmsise00_terms.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace facetray::env::nrlmsise_detail {

namespace {

// The reference's rounded constants, kept as published so that its check values are reproduced to the last digit.
constexpr double kDegToRad = 1.74533e-2;  // dgtr: degrees to radians
constexpr double kDayToRad = 1.72142e-2;  // dr: 2 pi / 365 (day of year to the annual phase)
constexpr double kHourToRad = 0.2618;     // hr: 2 pi / 24 (local solar time to the diurnal phase)
constexpr double kSecToRad = 7.2722e-5;   // sr: 2 pi / 86400 (UT seconds to the daily phase)
constexpr double kRgas = 831.4;           // rgas: gas constant in the model's units (km, g, K; with g in cm/s^2)

double sq(double x) { return x * x; }

// Geopotential height of zz above zl (km) on the model's spherical Earth of radius re.
double zeta(double re, double zz, double zl) { return (zz - zl) * (re + zl) / (re + zz); }

// 3-hour magnetic activity: the Ap transformation g0 (Eq. A24d), its normalisation (A24c) and the weighted
// 57-hour history sg0 (A24a). `rate` is p[24], held at or above 1e-4 as the reference does.
double g0(double a, double rate, double mult) {
  return a - 4.0 + (mult - 1.0) * (a - 4.0 + (std::exp(-rate * (a - 4.0)) - 1.0) / rate);
}

double sumex(double ex) { return 1.0 + (1.0 - std::pow(ex, 19.0)) / (1.0 - ex) * std::pow(ex, 0.5); }

double sg0(double ex, std::span<const double, 150> p, const std::array<double, 7>& ap) {
  const double rate = std::max(p[24], 1.0e-4);
  const double mult = p[25];
  auto g = [&](int k) { return g0(ap[static_cast<std::size_t>(k)], rate, mult); };
  return (g(1) + (g(2) * ex + g(3) * ex * ex + g(4) * std::pow(ex, 3.0) +
                  (g(5) * std::pow(ex, 4.0) + g(6) * std::pow(ex, 12.0)) * (1.0 - std::pow(ex, 8.0)) / (1.0 - ex))) /
         sumex(ex);
}

}  // namespace

Switches tselec(const std::array<int, 24>& switches) {
  // Main effects count only for 1, cross terms for 1 and 2 (Fortran TSELEC). Switch 9 keeps its sign: -1 selects
  // the 3-hour Ap history; 2 there means "main effect off", as in the Fortran (SW = mod(2, 2) = 0).
  Switches s;
  for (std::size_t i = 0; i < switches.size(); ++i) {
    const int v = switches[i];
    s.sw[i] = v == 1 ? 1.0 : 0.0;
    s.swc[i] = v == 1 || v == 2 ? 1.0 : 0.0;
  }
  if (switches[9] == -1) s.sw[9] = s.swc[9] = -1.0;
  return s;
}

void glatf(double latitude_deg, double& gravity, double& effective_radius) {
  // Latitude-dependent surface gravity (cm/s^2) and the radius (km) that makes g(z) = g0 / (1 + z/re)^2 fit it.
  const double c2 = std::cos(2.0 * kDegToRad * latitude_deg);
  gravity = 980.616 * (1.0 - 0.0026373 * c2);
  effective_radius = 2.0 * gravity / (3.085462e-6 + 2.27e-9 * c2) * 1.0e-5;
}

double ccor(double alt, double r, double h1, double zh) {
  // Chemistry/dissociation correction: a factor exp(r) far below zh that fades to 1 above, over scale h1.
  const double e = (alt - zh) / h1;
  if (e > 70.0) return 1.0;
  if (e < -70.0) return std::exp(r);
  return std::exp(r / (1.0 + std::exp(e)));
}

double ccor2(double alt, double r, double h1, double zh, double h2) {
  // The same with two transition scales, averaged (used for O and O2).
  const double e1 = (alt - zh) / h1, e2 = (alt - zh) / h2;
  if (e1 > 70.0 || e2 > 70.0) return 1.0;
  if (e1 < -70.0 && e2 < -70.0) return std::exp(r);
  return std::exp(r / (1.0 + 0.5 * (std::exp(e1) + std::exp(e2))));
}

double scalh(const Context& c, double alt, double xm, double temp) {
  // Pressure scale height (km) of a gas of molecular mass xm at temperature temp and altitude alt.
  const double g = c.gsurf / sq(1.0 + alt / c.re);
  return kRgas * temp / (g * xm);
}

double dnet(double dd, double dm, double zhm, double xmm, double xm) {
  // Turbopause: blends the diffusive density dd and the fully mixed one dm, weighted by their ratio, into one
  // profile. Zero inputs are handled as the reference does (its "dnet log error" cases).
  const double a = zhm / (xmm - xm);
  if (!(dm > 0.0 && dd > 0.0)) {
    if (dd == 0.0 && dm == 0.0) return 1.0;
    if (dm == 0.0) return dd;
    if (dd == 0.0) return dm;
  }
  const double ylog = a * std::log(dm / dd);
  if (ylog < -10.0) return dd;
  if (ylog > 10.0) return dm;
  return dd * std::pow(1.0 + std::exp(ylog), 1.0 / a);
}

void spline(std::span<const double> x, std::span<const double> y, double yp1, double ypn, std::span<double> y2) {
  // Second derivatives of the cubic spline through (x, y) with end slopes yp1, ypn (Press et al., Numerical
  // Recipes, "spline"; a slope >= 1e30 asks for a natural end). At most 10 nodes here.
  const std::size_t n = x.size();
  std::array<double, 10> u{};
  if (yp1 > 0.99e30) {
    y2[0] = 0.0;
    u[0] = 0.0;
  } else {
    y2[0] = -0.5;
    u[0] = (3.0 / (x[1] - x[0])) * ((y[1] - y[0]) / (x[1] - x[0]) - yp1);
  }
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double sig = (x[i] - x[i - 1]) / (x[i + 1] - x[i - 1]);
    const double p = sig * y2[i - 1] + 2.0;
    y2[i] = (sig - 1.0) / p;
    const double slope_jump = (y[i + 1] - y[i]) / (x[i + 1] - x[i]) - (y[i] - y[i - 1]) / (x[i] - x[i - 1]);
    u[i] = (6.0 * slope_jump / (x[i + 1] - x[i - 1]) - sig * u[i - 1]) / p;
  }
  double qn = 0.0, un = 0.0;
  if (ypn <= 0.99e30) {
    qn = 0.5;
    un = (3.0 / (x[n - 1] - x[n - 2])) * (ypn - (y[n - 1] - y[n - 2]) / (x[n - 1] - x[n - 2]));
  }
  y2[n - 1] = (un - qn * u[n - 2]) / (qn * y2[n - 2] + 1.0);
  for (std::size_t k = n - 1; k-- > 0;) y2[k] = y2[k] * y2[k + 1] + u[k];
}

double splint(std::span<const double> xa, std::span<const double> ya, std::span<const double> y2a, double x) {
  // The spline's value at x: bisect for the bracketing interval, then the cubic (Numerical Recipes, "splint").
  std::size_t lo = 0, hi = xa.size() - 1;
  while (hi - lo > 1) {
    const std::size_t k = (hi + lo) / 2;
    if (xa[k] > x)
      hi = k;
    else
      lo = k;
  }
  const double h = xa[hi] - xa[lo];
  const double a = (xa[hi] - x) / h, b = (x - xa[lo]) / h;
  return a * ya[lo] + b * ya[hi] + ((a * a * a - a) * y2a[lo] + (b * b * b - b) * y2a[hi]) * h * h / 6.0;
}

double splini(std::span<const double> xa, std::span<const double> ya, std::span<const double> y2a, double x) {
  // The spline's integral from xa[0] to x, interval by interval (the closed-form integral of the cubic).
  const std::size_t n = xa.size();
  double sum = 0.0;
  for (std::size_t lo = 0, hi = 1; x > xa[lo] && hi < n; ++lo, ++hi) {
    const double xx = hi + 1 < n ? std::min(x, xa[hi]) : x;  // the last interval integrates all the way to x
    const double h = xa[hi] - xa[lo];
    const double a = (xa[hi] - xx) / h, b = (xx - xa[lo]) / h;
    const double a2 = a * a, b2 = b * b;
    sum += ((1.0 - a2) * ya[lo] / 2.0 + b2 * ya[hi] / 2.0 +
            ((-(1.0 + a2 * a2) / 4.0 + a2 / 2.0) * y2a[lo] + (b2 * b2 / 4.0 - b2 / 2.0) * y2a[hi]) * h * h / 6.0) *
           h;
  }
  return sum;
}

double densu(Context& c, double alt, double dlb, double tinf, double tlb, double xm, double alpha, double& tz,
             double zlb, double s2) {
  // Thermosphere profile (MSIS-86, with MSISE-90's spline below za): above za the Bates
  // temperature T = Tinf - (Tinf - Tlb) exp(-s (zeta)), below it a spline in 1/T through the zn1 nodes, joined
  // with the Bates slope at za. The density follows by hydrostatic integration from dlb at zlb, with thermal
  // diffusion factor alpha; xm = 0 asks for the temperature only.
  const double za = c.zn1[0];
  const double zg2 = zeta(c.re, std::max(alt, za), zlb);
  const double tt = tinf - (tinf - tlb) * std::exp(-s2 * zg2);
  tz = tt;
  double result = tt;

  constexpr std::size_t kNodes = 5;
  std::array<double, kNodes> xs{}, ys{}, y2{};
  double x = 0.0, z1 = 0.0, t1 = 0.0, zgdif = 0.0;
  if (alt < za) {
    // The lowest thermosphere: the first node takes the Bates temperature and slope at za.
    c.tgn1[0] = (tinf - tt) * s2 * sq((c.re + zlb) / (c.re + za));
    c.tn1[0] = tt;
    z1 = c.zn1[0];
    const double z2 = c.zn1[kNodes - 1];
    t1 = c.tn1[0];
    const double t2 = c.tn1[kNodes - 1];
    const double zg = zeta(c.re, std::max(alt, z2), z1);
    zgdif = zeta(c.re, z2, z1);
    for (std::size_t k = 0; k < kNodes; ++k) {
      xs[k] = zeta(c.re, c.zn1[k], z1) / zgdif;
      ys[k] = 1.0 / c.tn1[k];
    }
    const double yd1 = -c.tgn1[0] / (t1 * t1) * zgdif;
    const double yd2 = -c.tgn1[1] / (t2 * t2) * zgdif * sq((c.re + z2) / (c.re + z1));
    spline(xs, ys, yd1, yd2, y2);
    x = zg / zgdif;
    tz = 1.0 / splint(xs, ys, y2, x);
    result = tz;
  }
  if (xm == 0.0) return result;

  // Density above za: the closed form for the Bates profile; the reference caps its factor at 50.
  double glb = c.gsurf / sq(1.0 + zlb / c.re);
  const double gamma = xm * glb / (s2 * kRgas * tinf);
  double expl = std::exp(-s2 * gamma * zg2);
  if (expl > 50.0 || tt <= 0.0) expl = 50.0;
  const double dens_a = dlb * std::pow(tlb / tt, 1.0 + alpha + gamma) * expl;
  if (alt >= za) return dens_a;

  // Below za: integrate 1/T of the spline from za down to the altitude.
  glb = c.gsurf / sq(1.0 + z1 / c.re);
  const double gamm = xm * glb * zgdif / kRgas;
  expl = gamm * splini(xs, ys, y2, x);
  if (expl > 50.0 || tz <= 0.0) expl = 50.0;
  return dens_a * std::pow(t1 / tz, 1.0 + alpha) * std::exp(-expl);
}

namespace {

// One spline segment of the lower atmosphere (densm): temperature at alt from the nodes (zn, tn) and end gradients
// tgn, and the density carried down from the segment's top by hydrostatic integration when xm != 0.
template <std::size_t N>
void lower_segment(const Context& c, double alt, double xm, const std::array<double, N>& zn,
                   const std::array<double, N>& tn, const std::array<double, 2>& tgn, double& tz, double& dens) {
  const double z = std::max(alt, zn[N - 1]);
  const double z1 = zn[0], z2 = zn[N - 1], t1 = tn[0], t2 = tn[N - 1];
  const double zg = zeta(c.re, z, z1), zgdif = zeta(c.re, z2, z1);
  std::array<double, N> xs{}, ys{}, y2{};
  for (std::size_t k = 0; k < N; ++k) {
    xs[k] = zeta(c.re, zn[k], z1) / zgdif;
    ys[k] = 1.0 / tn[k];
  }
  const double yd1 = -tgn[0] / (t1 * t1) * zgdif;
  const double yd2 = -tgn[1] / (t2 * t2) * zgdif * sq((c.re + z2) / (c.re + z1));
  spline(xs, ys, yd1, yd2, y2);
  const double x = zg / zgdif;
  tz = 1.0 / splint(xs, ys, y2, x);
  if (xm != 0.0) {
    const double glb = c.gsurf / sq(1.0 + z1 / c.re);
    const double gamm = xm * glb * zgdif / kRgas;
    const double expl = std::min(gamm * splini(xs, ys, y2, x), 50.0);
    dens = dens * (t1 / tz) * std::exp(-expl);
  }
}

}  // namespace

double densm(const Context& c, double alt, double d0, double xm, double& tz) {
  // Lower atmosphere (below 72.5 km, MSISE-90): temperature from splines in 1/T over the mesosphere nodes kZn2,
  // then the stratosphere/troposphere nodes kZn3; density from d0 at 72.5 km. Returns the temperature if xm = 0.
  double dens = d0;
  if (alt > kZn2[0]) return xm == 0.0 ? tz : d0;
  lower_segment(c, alt, xm, kZn2, c.tn2, c.tgn2, tz, dens);
  if (alt > kZn3[0]) return xm == 0.0 ? tz : dens;
  lower_segment(c, alt, xm, kZn3, c.tn3, c.tgn3, tz, dens);
  return xm == 0.0 ? tz : dens;
}

double globe7(Context& c, std::span<const double, 150> p) {
  // The thermosphere's G(L): a sum of spherical harmonics in latitude, local time, UT and longitude with F10.7,
  // season and Ap dependence (Hedin 1987; Picone et al. 2002). It also leaves the
  // Legendre functions, local-time harmonics and activity terms in c for glob7s.
  const Point& in = c.in;
  const auto& sw = c.s.sw;
  const auto& swc = c.s.swc;
  std::array<double, 15> t{};

  // Associated Legendre functions of sin(latitude), by closed forms and the usual recurrences.
  const double cl = std::sin(in.latitude_deg * kDegToRad), sl = std::cos(in.latitude_deg * kDegToRad);
  const double c2 = cl * cl, c4 = c2 * c2, s2 = sl * sl;
  auto& plg = c.plg;
  plg[0][1] = cl;
  plg[0][2] = 0.5 * (3.0 * c2 - 1.0);
  plg[0][3] = 0.5 * (5.0 * cl * c2 - 3.0 * cl);
  plg[0][4] = (35.0 * c4 - 30.0 * c2 + 3.0) / 8.0;
  plg[0][5] = (63.0 * c2 * c2 * cl - 70.0 * c2 * cl + 15.0 * cl) / 8.0;
  plg[0][6] = (11.0 * cl * plg[0][5] - 5.0 * plg[0][4]) / 6.0;
  plg[1][1] = sl;
  plg[1][2] = 3.0 * cl * sl;
  plg[1][3] = 1.5 * (5.0 * c2 - 1.0) * sl;
  plg[1][4] = 2.5 * (7.0 * c2 * cl - 3.0 * cl) * sl;
  plg[1][5] = 1.875 * (21.0 * c4 - 14.0 * c2 + 1.0) * sl;
  plg[1][6] = (11.0 * cl * plg[1][5] - 6.0 * plg[1][4]) / 5.0;
  plg[2][2] = 3.0 * s2;
  plg[2][3] = 15.0 * s2 * cl;
  plg[2][4] = 7.5 * (7.0 * c2 - 1.0) * s2;
  plg[2][5] = 3.0 * cl * plg[2][4] - 2.0 * plg[2][3];
  plg[2][6] = (11.0 * cl * plg[2][5] - 7.0 * plg[2][4]) / 4.0;
  plg[2][7] = (13.0 * cl * plg[2][6] - 8.0 * plg[2][5]) / 5.0;
  plg[3][3] = 15.0 * s2 * sl;
  plg[3][4] = 105.0 * s2 * sl * cl;
  plg[3][5] = (9.0 * cl * plg[3][4] - 7.0 * plg[3][3]) / 2.0;
  plg[3][6] = (11.0 * cl * plg[3][5] - 8.0 * plg[3][4]) / 3.0;

  // Diurnal, semidiurnal and terdiurnal harmonics of local solar time.
  const double tloc = in.local_solar_time_h;
  c.stloc = std::sin(kHourToRad * tloc);
  c.ctloc = std::cos(kHourToRad * tloc);
  c.s2tloc = std::sin(2.0 * kHourToRad * tloc);
  c.c2tloc = std::cos(2.0 * kHourToRad * tloc);
  c.s3tloc = std::sin(3.0 * kHourToRad * tloc);
  c.c3tloc = std::cos(3.0 * kHourToRad * tloc);

  // Seasonal phases: annual and semiannual, each with its own phase day.
  const double doy = in.day_of_year;
  const double cd32 = std::cos(kDayToRad * (doy - p[31]));
  const double cd18 = std::cos(2.0 * kDayToRad * (doy - p[17]));
  const double cd14 = std::cos(kDayToRad * (doy - p[13]));
  const double cd39 = std::cos(2.0 * kDayToRad * (doy - p[38]));

  // Solar activity: daily departure df and mean departure dfa of F10.7; f1, f2 scale the asymmetric and tidal terms.
  const double df = in.f107 - in.f107a;
  const double dfa = c.dfa = in.f107a - 150.0;
  t[0] = p[19] * df * (1.0 + p[59] * dfa) + p[20] * df * df + p[21] * dfa + p[29] * dfa * dfa;
  const double f1 = 1.0 + (p[47] * dfa + p[19] * df + p[20] * df * df) * swc[1];
  const double f2 = 1.0 + (p[49] * dfa + p[19] * df + p[20] * df * df) * swc[1];

  // Time independent, then the seasonal terms.
  t[1] = (p[1] * plg[0][2] + p[2] * plg[0][4] + p[22] * plg[0][6]) + (p[14] * plg[0][2]) * dfa * swc[1] +
         p[26] * plg[0][1];
  t[2] = p[18] * cd32;                                        // symmetrical annual
  t[3] = (p[15] + p[16] * plg[0][2]) * cd18;                  // symmetrical semiannual
  t[4] = f1 * (p[9] * plg[0][1] + p[10] * plg[0][3]) * cd14;  // asymmetrical annual
  t[5] = p[37] * plg[0][1] * cd39;                            // asymmetrical semiannual

  if (sw[7] != 0.0) {  // diurnal tide, with its asymmetric-annual modulation
    const double t71 = p[11] * plg[1][2] * cd14 * swc[5];
    const double t72 = p[12] * plg[1][2] * cd14 * swc[5];
    t[6] = f2 * ((p[3] * plg[1][1] + p[4] * plg[1][3] + p[27] * plg[1][5] + t71) * c.ctloc +
                 (p[6] * plg[1][1] + p[7] * plg[1][3] + p[28] * plg[1][5] + t72) * c.stloc);
  }
  if (sw[8] != 0.0) {  // semidiurnal tide
    const double t81 = (p[23] * plg[2][3] + p[35] * plg[2][5]) * cd14 * swc[5];
    const double t82 = (p[33] * plg[2][3] + p[36] * plg[2][5]) * cd14 * swc[5];
    t[7] = f2 * ((p[5] * plg[2][2] + p[41] * plg[2][4] + t81) * c.c2tloc +
                 (p[8] * plg[2][2] + p[42] * plg[2][4] + t82) * c.s2tloc);
  }
  if (sw[14] != 0.0) {  // terdiurnal tide
    t[13] = f2 * ((p[39] * plg[3][3] + (p[93] * plg[3][4] + p[46] * plg[3][6]) * cd14 * swc[5]) * c.s3tloc +
                  (p[40] * plg[3][3] + (p[94] * plg[3][4] + p[48] * plg[3][6]) * cd14 * swc[5]) * c.c3tloc);
  }

  // Magnetic activity: the 3-hour Ap history (switch 9 = -1, Eq. A24a) or the daily Ap (apdf).
  if (sw[9] == -1.0) {
    if (p[51] != 0.0) {  // sets without a history term keep the previous set's apt0, as the reference does
      const double lat_factor = 1.0 + p[138] * (45.0 - std::fabs(in.latitude_deg));
      const double ex = std::min(std::exp(-10800.0 * std::fabs(p[51]) / lat_factor), 0.99999);
      c.apt0 = sg0(ex, p, in.ap_history);
      t[8] = c.apt0 * (p[50] + p[96] * plg[0][2] + p[54] * plg[0][4] +
                       (p[125] * plg[0][1] + p[126] * plg[0][3] + p[127] * plg[0][5]) * cd14 * swc[5] +
                       (p[128] * plg[1][1] + p[129] * plg[1][3] + p[130] * plg[1][5]) * swc[7] *
                           std::cos(kHourToRad * (tloc - p[131])));
    }
  } else {
    const double apd = in.ap - 4.0;
    const double rate = p[43] < 0.0 ? 1.0e-5 : p[43];
    const double mult = p[44];
    c.apdf = apd + (mult - 1.0) * (apd + (std::exp(-rate * apd) - 1.0) / rate);
    if (sw[9] != 0.0) {
      t[8] = c.apdf * (p[32] + p[45] * plg[0][2] + p[34] * plg[0][4] +
                       (p[100] * plg[0][1] + p[101] * plg[0][3] + p[102] * plg[0][5]) * cd14 * swc[5] +
                       (p[121] * plg[1][1] + p[122] * plg[1][3] + p[123] * plg[1][5]) * swc[7] *
                           std::cos(kHourToRad * (tloc - p[124])));
    }
  }

  if (sw[10] != 0.0) {  // all UT and longitude effects
    const double lon = kDegToRad * in.longitude_deg;
    const double sec = in.seconds_ut;
    if (sw[11] != 0.0) {  // longitudinal
      t[10] = (1.0 + p[80] * dfa * swc[1]) *
              ((p[64] * plg[1][2] + p[65] * plg[1][4] + p[66] * plg[1][6] + p[103] * plg[1][1] + p[104] * plg[1][3] +
                p[105] * plg[1][5] + swc[5] * (p[109] * plg[1][1] + p[110] * plg[1][3] + p[111] * plg[1][5]) * cd14) *
                   std::cos(lon) +
               (p[90] * plg[1][2] + p[91] * plg[1][4] + p[92] * plg[1][6] + p[106] * plg[1][1] + p[107] * plg[1][3] +
                p[108] * plg[1][5] + swc[5] * (p[112] * plg[1][1] + p[113] * plg[1][3] + p[114] * plg[1][5]) * cd14) *
                   std::sin(lon));
    }
    if (sw[12] != 0.0) {  // UT, and mixed UT/longitude
      t[11] = (1.0 + p[95] * plg[0][1]) * (1.0 + p[81] * dfa * swc[1]) * (1.0 + p[119] * plg[0][1] * swc[5] * cd14) *
              ((p[68] * plg[0][1] + p[69] * plg[0][3] + p[70] * plg[0][5]) * std::cos(kSecToRad * (sec - p[71])));
      t[11] += swc[11] * (p[76] * plg[2][3] + p[77] * plg[2][5] + p[78] * plg[2][7]) *
               std::cos(kSecToRad * (sec - p[79]) + 2.0 * lon) * (1.0 + p[137] * dfa * swc[1]);
    }
    if (sw[13] != 0.0) {  // magnetic activity mixed with UT and longitude
      if (sw[9] == -1.0) {
        if (p[51] != 0.0) {
          t[12] = c.apt0 * swc[11] * (1.0 + p[132] * plg[0][1]) *
                      ((p[52] * plg[1][2] + p[98] * plg[1][4] + p[67] * plg[1][6]) *
                       std::cos(kDegToRad * (in.longitude_deg - p[97]))) +
                  c.apt0 * swc[11] * swc[5] * (p[133] * plg[1][1] + p[134] * plg[1][3] + p[135] * plg[1][5]) * cd14 *
                      std::cos(kDegToRad * (in.longitude_deg - p[136])) +
                  c.apt0 * swc[12] * (p[55] * plg[0][1] + p[56] * plg[0][3] + p[57] * plg[0][5]) *
                      std::cos(kSecToRad * (sec - p[58]));
        }
      } else {
        t[12] = c.apdf * swc[11] * (1.0 + p[120] * plg[0][1]) *
                    ((p[60] * plg[1][2] + p[61] * plg[1][4] + p[62] * plg[1][6]) *
                     std::cos(kDegToRad * (in.longitude_deg - p[63]))) +
                c.apdf * swc[11] * swc[5] * (p[115] * plg[1][1] + p[116] * plg[1][3] + p[117] * plg[1][5]) * cd14 *
                    std::cos(kDegToRad * (in.longitude_deg - p[118])) +
                c.apdf * swc[12] * (p[83] * plg[0][1] + p[84] * plg[0][3] + p[85] * plg[0][5]) *
                    std::cos(kSecToRad * (sec - p[75]));
      }
    }
  }

  // G(L) = p[30] + sum of the terms, each under its switch (parameters 82, 89, 99, 139-149 are unused).
  double g = p[30];
  for (std::size_t i = 0; i < 14; ++i) g += std::fabs(sw[i + 1]) * t[i];
  return g;
}

double glob7s(const Context& c, std::span<const double, 100> p) {
  // The lower atmosphere's version of G(L) (MSISE-90, parameter set 2): fewer terms, and it reuses the Legendre
  // functions, local-time harmonics and activity terms that globe7 left in c.
  const Point& in = c.in;
  const auto& sw = c.s.sw;
  const auto& swc = c.s.swc;
  const auto& plg = c.plg;
  std::array<double, 14> t{};
  const double doy = in.day_of_year;
  const double cd32 = std::cos(kDayToRad * (doy - p[31]));
  const double cd18 = std::cos(2.0 * kDayToRad * (doy - p[17]));
  const double cd14 = std::cos(kDayToRad * (doy - p[13]));
  const double cd39 = std::cos(2.0 * kDayToRad * (doy - p[38]));

  t[0] = p[21] * c.dfa;  // F10.7
  t[1] = p[1] * plg[0][2] + p[2] * plg[0][4] + p[22] * plg[0][6] + p[26] * plg[0][1] + p[14] * plg[0][3] +
         p[59] * plg[0][5];                                                  // time independent
  t[2] = (p[18] + p[47] * plg[0][2] + p[29] * plg[0][4]) * cd32;             // symmetrical annual
  t[3] = (p[15] + p[16] * plg[0][2] + p[30] * plg[0][4]) * cd18;             // symmetrical semiannual
  t[4] = (p[9] * plg[0][1] + p[10] * plg[0][3] + p[20] * plg[0][5]) * cd14;  // asymmetrical annual
  t[5] = (p[37] * plg[0][1]) * cd39;                                         // asymmetrical semiannual

  if (sw[7] != 0.0) {  // diurnal
    const double t71 = p[11] * plg[1][2] * cd14 * swc[5];
    const double t72 = p[12] * plg[1][2] * cd14 * swc[5];
    t[6] =
        (p[3] * plg[1][1] + p[4] * plg[1][3] + t71) * c.ctloc + (p[6] * plg[1][1] + p[7] * plg[1][3] + t72) * c.stloc;
  }
  if (sw[8] != 0.0) {  // semidiurnal
    const double t81 = (p[23] * plg[2][3] + p[35] * plg[2][5]) * cd14 * swc[5];
    const double t82 = (p[33] * plg[2][3] + p[36] * plg[2][5]) * cd14 * swc[5];
    t[7] = (p[5] * plg[2][2] + p[41] * plg[2][4] + t81) * c.c2tloc +
           (p[8] * plg[2][2] + p[42] * plg[2][4] + t82) * c.s2tloc;
  }
  if (sw[14] != 0.0) t[13] = p[39] * plg[3][3] * c.s3tloc + p[40] * plg[3][3] * c.c3tloc;  // terdiurnal

  if (sw[9] == 1.0) t[8] = c.apdf * (p[32] + p[45] * plg[0][2] * swc[2]);          // magnetic activity, daily Ap
  if (sw[9] == -1.0) t[8] = p[50] * c.apt0 + p[96] * plg[0][2] * c.apt0 * swc[2];  // ... or the 3-hour history

  if (sw[10] != 0.0 && sw[11] != 0.0) {  // longitudinal, with its seasonal modulation
    const double lon = kDegToRad * in.longitude_deg;
    t[10] = (1.0 +
             plg[0][1] * (p[80] * swc[5] * std::cos(kDayToRad * (doy - p[81])) +
                          p[85] * swc[6] * std::cos(2.0 * kDayToRad * (doy - p[86]))) +
             p[83] * swc[3] * std::cos(kDayToRad * (doy - p[84])) +
             p[87] * swc[4] * std::cos(2.0 * kDayToRad * (doy - p[88]))) *
            ((p[64] * plg[1][2] + p[65] * plg[1][4] + p[66] * plg[1][6] + p[74] * plg[1][1] + p[75] * plg[1][3] +
              p[76] * plg[1][5]) *
                 std::cos(lon) +
             (p[90] * plg[1][2] + p[91] * plg[1][4] + p[92] * plg[1][6] + p[77] * plg[1][1] + p[78] * plg[1][3] +
              p[79] * plg[1][5]) *
                 std::sin(lon));
  }

  double g = 0.0;
  for (std::size_t i = 0; i < 14; ++i) g += std::fabs(sw[i + 1]) * t[i];
  return g;
}

}  // namespace facetray::env::nrlmsise_detail
