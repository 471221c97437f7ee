// NRLMSISE-00: the thermosphere (gts7), the whole atmosphere (gtd7, gtd7d), input checks and SI output
// (environment/nrlmsise00.hpp). The building blocks are in environment/nrlmsise00_terms.cpp.
//
// Written for facetray from the model's description (Picone, Hedin, Drob & Aikin 2002, J. Geophys. Res. 107(A12),
// 1468; Hedin 1987 and 1991 for the MSIS-86 / MSISE-90 structure it keeps) and checked against Brodowski's C port
// (release 20151122) of the NRL Fortran release (NRLMSISE-00.DIST17). The model works in its own cgs units
// (cm^-3, g/cm^3); nrlmsise00() converts to SI at the end.
#include "environment/nrlmsise00.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <string>

#include "environment/nrlmsise00_coefficients.hpp"
#include "environment/nrlmsise00_terms.hpp"
#include "tables/input_error.hpp"

namespace facetray::env {

namespace {

using namespace nrlmsise_detail;
namespace data = nrlmsise_data;

constexpr double kDegToRad = 1.74533e-2;  // the reference's rounded dgtr
constexpr double kDayToRad = 1.72142e-2;  // the reference's rounded dr
constexpr double kAmuGrams = 1.66e-24;    // the atomic mass unit as the model rounds it, g
constexpr double kZmix = 62.5;            // below 72.5 km the densities blend linearly into full mixing by here

// Number densities (cm^-3) and temperatures (K) of one evaluation, in the model's units.
struct Species {
  double he = 0, o = 0, n2 = 0, o2 = 0, ar = 0, h = 0, n = 0, hot_o = 0;
  double tinf = 0, tz = 0;
};

// Total mass density, g/cm^3: gtd7's sum over He, O, N2, O2, Ar, H and N; gtd7d adds anomalous O.
double mass_density_cgs(const Species& d, bool with_anomalous_o) {
  double sum = 4.0 * d.he + 16.0 * d.o + 28.0 * d.n2 + 32.0 * d.o2 + 40.0 * d.ar + d.h + 14.0 * d.n;
  if (with_anomalous_o) sum += 16.0 * d.hot_o;
  return kAmuGrams * sum;
}

// One species' diffusive profile: its density at the lower boundary and what densu needs. Below a per-species height
// (switch 15) gts7 blends it with the fully mixed profile (dnet) and corrects the mixing ratio at the ground (ccor).
struct Diffusing {
  double dlb;    // diffusive density at the lower boundary zlb, cm^-3
  double mass;   // molecular mass, amu
  double alpha;  // thermal diffusion coefficient
  double zh;     // turbopause height, km
};

// The thermosphere above 72.5 km (the reference's gts7): Bates temperature above za, the zn1 spline below it, and
// each species' density from its lower-boundary value, turbopause and chemistry corrections.
Species gts7(Context& c, double alt) {
  const auto& sw = c.s.sw;
  const auto& ptm = data::ptm;
  const auto& pdm = data::pdm;
  const auto& pdl = data::pdl;
  Species out;

  const double za = pdl[1][15];
  c.zn1 = {za, 110.0, 100.0, 90.0, 72.5};

  // Exospheric temperature, lower-boundary temperature and the shape parameter of the Bates profile; Tinf and the
  // gradient vary only where they matter (above za and above 72.5 km).
  const double tinf = alt > za ? ptm[0] * data::pt[0] * (1.0 + sw[16] * globe7(c, data::pt)) : ptm[0] * data::pt[0];
  const double g0 = alt > c.zn1[4] ? ptm[3] * data::ps[0] * (1.0 + sw[19] * globe7(c, data::ps)) : ptm[3] * data::ps[0];
  const double tlb = ptm[1] * (1.0 + sw[17] * globe7(c, data::pd[data::kPdTlb])) * data::pd[data::kPdTlb][0];
  const double s = g0 / (tinf - tlb);
  out.tinf = tinf;

  // Lower-thermosphere node temperatures; their variations do not matter for densities above 300 km.
  const auto& ptl = data::ptl;
  const auto& pma = data::pma;
  if (alt < 300.0) {
    c.tn1[1] = ptm[6] * ptl[0][0] / (1.0 - sw[18] * glob7s(c, ptl[0]));
    c.tn1[2] = ptm[2] * ptl[1][0] / (1.0 - sw[18] * glob7s(c, ptl[1]));
    c.tn1[3] = ptm[7] * ptl[2][0] / (1.0 - sw[18] * glob7s(c, ptl[2]));
    c.tn1[4] = ptm[4] * ptl[3][0] / (1.0 - sw[18] * sw[20] * glob7s(c, ptl[3]));
    c.tgn1[1] = ptm[8] * pma[8][0] * (1.0 + sw[18] * sw[20] * glob7s(c, pma[8])) * c.tn1[4] * c.tn1[4] /
                ((ptm[4] * ptl[3][0]) * (ptm[4] * ptl[3][0]));
  } else {
    c.tn1[1] = ptm[6] * ptl[0][0];
    c.tn1[2] = ptm[2] * ptl[1][0];
    c.tn1[3] = ptm[7] * ptl[2][0];
    c.tn1[4] = ptm[4] * ptl[3][0];
    c.tgn1[1] = ptm[8] * pma[8][0] * c.tn1[4] * c.tn1[4] / ((ptm[4] * ptl[3][0]) * (ptm[4] * ptl[3][0]));
  }

  const double zlb = ptm[5];
  const double z = alt;
  const double xmm = pdm[data::kPdmN2][4];  // mean molecular mass of the mixed atmosphere
  double tz = 0.0;
  auto diffusive = [&](const Diffusing& sp) { return densu(c, z, sp.dlb, tinf, tlb, sp.mass, sp.alpha, tz, zlb, s); };
  // Density at the turbopause of the fully mixed profile, and the mixed density at the altitude.
  auto mixed_at_zh = [&](const Diffusing& sp) {
    return densu(c, sp.zh, sp.dlb, tinf, tlb, sp.mass - xmm, sp.alpha - 1.0, tz, zlb, s);
  };
  auto mixed_at_z = [&](double b, double alpha) { return densu(c, z, b, tinf, tlb, xmm, alpha, tz, zlb, s); };
  // Density variation factor at zlb for one species (switch 21), from its globe7 parameter set.
  auto lower_boundary = [&](int pdm_row, int pd_row) {
    const auto& p = data::pd[static_cast<std::size_t>(pd_row)];
    return pdm[static_cast<std::size_t>(pdm_row)][0] * std::exp(sw[21] * globe7(c, p)) * p[0];
  };
  const bool mixing = sw[15] != 0.0;  // departures from diffusive equilibrium

  // N2: the reference species; its turbopause height varies with latitude and season.
  const double zhf = pdl[1][24] * (1.0 + sw[5] * pdl[0][24] * std::sin(kDegToRad * c.in.latitude_deg) *
                                             std::cos(kDayToRad * (c.in.day_of_year - data::pt[13])));
  const auto& pn2 = pdm[data::kPdmN2];
  const Diffusing n2{lower_boundary(data::kPdmN2, data::kPdN2), 28.0, 0.0, pn2[2] * zhf};
  out.n2 = diffusive(n2);
  const double zhm28 = pn2[3] * pdl[1][5];  // transition scale length of the turbopause, shared by all species
  const double b28 = mixed_at_zh(n2);
  if (z <= 160.0) {
    // The mixed N2 density is also where gtd7 starts the lower atmosphere (evaluated here at 72.5 km). The
    // reference computes it only with switch 15 on and otherwise reuses a stale value; here it is always current.
    c.dm28 = mixed_at_z(b28, n2.alpha);
    if (mixing) out.n2 = dnet(out.n2, c.dm28, zhm28, xmm, 28.0);
  }

  // He
  const auto& phe = pdm[data::kPdmHe];
  const Diffusing he{lower_boundary(data::kPdmHe, data::kPdHe), 4.0, -0.38, phe[2]};
  out.he = diffusive(he);
  if (mixing && z < 200.0) {
    const double b04 = mixed_at_zh(he);
    out.he = dnet(out.he, mixed_at_z(b04, 0.0), zhm28, xmm, 4.0);
    out.he *= ccor(z, std::log(b28 * phe[1] / b04), phe[5] * pdl[1][1], phe[4] * pdl[1][0]);
  }

  // O: mixing-ratio correction with two scales (ccor2), then the chemistry (photodissociation) correction.
  const auto& po = pdm[data::kPdmO];
  const Diffusing o{lower_boundary(data::kPdmO, data::kPdO), 16.0, 0.0, po[2]};
  out.o = diffusive(o);
  if (mixing && z <= 300.0) {
    const double b16 = mixed_at_zh(o);
    out.o = dnet(out.o, mixed_at_z(b16, 0.0), zhm28, xmm, 16.0);
    const double rl = po[1] * pdl[1][16] * (1.0 + sw[1] * pdl[0][23] * (c.in.f107a - 150.0));
    out.o *= ccor2(z, rl, po[5] * pdl[1][3], po[4] * pdl[1][2], po[5] * pdl[1][4]);
    out.o *= ccor(z, po[3] * pdl[1][14], po[7] * pdl[1][13], po[6] * pdl[1][12]);
  }

  // O2: mixing-ratio correction below 250 km, and a general departure from diffusive equilibrium at all heights.
  const auto& po2 = pdm[data::kPdmO2];
  const Diffusing o2{lower_boundary(data::kPdmO2, data::kPdO2), 32.0, 0.0, po2[2]};
  out.o2 = diffusive(o2);
  if (mixing) {
    if (z <= 250.0) {
      const double b32 = mixed_at_zh(o2);
      out.o2 = dnet(out.o2, mixed_at_z(b32, 0.0), zhm28, xmm, 32.0);
      out.o2 *= ccor(z, std::log(b28 * po2[1] / b32), po2[5] * pdl[1][7], po2[4] * pdl[1][6]);
    }
    const double rc32 = po2[3] * pdl[1][23] * (1.0 + sw[1] * pdl[0][23] * (c.in.f107a - 150.0));
    out.o2 *= ccor2(z, rc32, po2[7] * pdl[1][22], po2[6] * pdl[1][21], po2[7] * pdl[0][22]);
  }

  // Ar
  const auto& par = pdm[data::kPdmAr];
  const Diffusing ar{lower_boundary(data::kPdmAr, data::kPdAr), 40.0, 0.17, par[2]};
  out.ar = diffusive(ar);
  if (mixing && z <= 240.0) {
    const double b40 = mixed_at_zh(ar);
    out.ar = dnet(out.ar, mixed_at_z(b40, 0.0), zhm28, xmm, 40.0);
    out.ar *= ccor(z, std::log(b28 * par[1] / b40), par[5] * pdl[1][9], par[4] * pdl[1][8]);
  }

  // H: mixing-ratio and chemistry corrections.
  const auto& ph = pdm[data::kPdmH];
  const Diffusing h{lower_boundary(data::kPdmH, data::kPdH), 1.0, -0.38, ph[2]};
  out.h = diffusive(h);
  if (mixing && z <= 320.0) {
    const double b01 = mixed_at_zh(h);
    out.h = dnet(out.h, mixed_at_z(b01, 0.0), zhm28, xmm, 1.0);
    out.h *= ccor(z, std::log(b28 * ph[1] * std::fabs(pdl[1][17]) / b01), ph[5] * pdl[1][11], ph[4] * pdl[1][10]);
    out.h *= ccor(z, ph[3] * pdl[1][20], ph[7] * pdl[1][19], ph[6] * pdl[1][18]);
  }

  // N: mixing-ratio and chemistry corrections.
  const auto& pn = pdm[data::kPdmN];
  const Diffusing n{lower_boundary(data::kPdmN, data::kPdN), 14.0, 0.0, pn[2]};
  out.n = diffusive(n);
  if (mixing && z <= 450.0) {
    const double b14 = mixed_at_zh(n);
    out.n = dnet(out.n, mixed_at_z(b14, 0.0), zhm28, xmm, 14.0);
    out.n *= ccor(z, std::log(b28 * pn[1] * std::fabs(pdl[0][2]) / b14), pn[5] * pdl[0][1], pn[4] * pdl[0][0]);
    out.n *= ccor(z, pn[3] * pdl[0][5], pn[7] * pdl[0][4], pn[6] * pdl[0][3]);
  }

  // Anomalous (hot) O, new in NRLMSISE-00 (Picone et al. 2002): an isothermal population at 4000 K
  // (pdm[7][9] * pdl[0][6]), diffusive above zlb and cut off below its own height zmho over scale zsht.
  const auto& phot = pdm[data::kPdmHotO];
  const double db16h = lower_boundary(data::kPdmHotO, data::kPdHotO);
  const double tho = phot[9] * pdl[0][6];
  const double dd = densu(c, z, db16h, tho, tho, 16.0, 0.0, tz, zlb, s);
  const double zsht = phot[5], zmho = phot[4];
  const double zsho = scalh(c, zmho, 16.0, tho);
  out.hot_o = dd * std::exp(-zsht / zsho * (std::exp(-(z - zmho) / zsht) - 1.0));

  // Temperature at the altitude, from the main profile.
  densu(c, std::fabs(alt), 1.0, tinf, tlb, 0.0, 0.0, out.tz, zlb, s);
  return out;
}

// The whole atmosphere (the reference's gtd7): gts7 at or above 72.5 km; below it the mesosphere/stratosphere/
// troposphere spline temperatures and fully mixed densities (densm), blended into gts7's between 62.5 and 72.5 km.
Species gtd7(Context& c) {
  const auto& sw = c.s.sw;
  const auto& pma = data::pma;
  const auto& pavgm = data::pavgm;
  const auto& pdm = data::pdm;
  const double alt = c.in.altitude_km;

  glatf(sw[2] == 0.0 ? 45.0 : c.in.latitude_deg, c.gsurf, c.re);  // no latitude variation of gravity if sw[2] = 0
  const double xmm = pdm[data::kPdmN2][4];

  const Species upper = gts7(c, std::max(alt, kZn2[0]));
  if (alt >= kZn2[0]) return upper;

  // Mesosphere nodes: inverse temperature linear in the glob7s expansion; the top node joins the thermosphere's.
  c.tgn2[0] = c.tgn1[1];
  c.tn2[0] = c.tn1[4];
  c.tn2[1] = pma[0][0] * pavgm[0] / (1.0 - sw[20] * glob7s(c, pma[0]));
  c.tn2[2] = pma[1][0] * pavgm[1] / (1.0 - sw[20] * glob7s(c, pma[1]));
  c.tn2[3] = pma[2][0] * pavgm[2] / (1.0 - sw[20] * sw[22] * glob7s(c, pma[2]));
  c.tgn2[1] = pavgm[8] * pma[9][0] * (1.0 + sw[20] * sw[22] * glob7s(c, pma[9])) * c.tn2[3] * c.tn2[3] /
              ((pma[2][0] * pavgm[2]) * (pma[2][0] * pavgm[2]));
  c.tn3[0] = c.tn2[3];
  if (alt <= kZn3[0]) {
    // Stratosphere and troposphere nodes (the reference skips them at exactly 32.5 km, where they are still read).
    c.tgn3[0] = c.tgn2[1];
    c.tn3[1] = pma[3][0] * pavgm[3] / (1.0 - sw[22] * glob7s(c, pma[3]));
    c.tn3[2] = pma[4][0] * pavgm[4] / (1.0 - sw[22] * glob7s(c, pma[4]));
    c.tn3[3] = pma[5][0] * pavgm[5] / (1.0 - sw[22] * glob7s(c, pma[5]));
    c.tn3[4] = pma[6][0] * pavgm[6] / (1.0 - sw[22] * glob7s(c, pma[6]));
    c.tgn3[1] = pma[7][0] * pavgm[7] * (1.0 + sw[22] * glob7s(c, pma[7])) * c.tn3[4] * c.tn3[4] /
                ((pma[6][0] * pavgm[6]) * (pma[6][0] * pavgm[6]));
  }

  // Linear transition from gts7's densities at 72.5 km to full mixing at 62.5 km and below.
  const double dmc = alt > kZmix ? 1.0 - (kZn2[0] - alt) / (kZn2[0] - kZmix) : 0.0;
  const double dz28 = upper.n2;
  Species out;
  out.tinf = upper.tinf;
  double tz = 0.0;
  out.n2 = densm(c, alt, c.dm28, xmm, tz) * (1.0 + (upper.n2 / c.dm28 - 1.0) * dmc);
  // Each other species: the N2 density times its ground mixing ratio, corrected by gts7's ratio near 72.5 km.
  auto mixed = [&](double upper_density, int pdm_row) {
    const double ratio = pdm[static_cast<std::size_t>(pdm_row)][1];
    return out.n2 * ratio * (1.0 + (upper_density / (dz28 * ratio) - 1.0) * dmc);
  };
  out.he = mixed(upper.he, data::kPdmHe);
  out.o2 = mixed(upper.o2, data::kPdmO2);
  out.ar = mixed(upper.ar, data::kPdmAr);
  // O, H, N and anomalous O are zero below 72.5 km (as the reference sets them).
  out.tz = densm(c, alt, 1.0, 0.0, tz);
  return out;
}

std::string shown(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

[[noreturn]] void refuse(const std::string& field, const std::string& value, const std::string& expected) {
  throw InputError("NRLMSISE-00 input " + field + " = " + value + ": expected " + expected);
}

void check_finite(const std::string& field, double v) {
  if (!std::isfinite(v)) refuse(field, shown(v), "a finite number");
}

void check_range(const std::string& field, double v, double lo, double hi, const std::string& expected) {
  check_finite(field, v);
  if (!(v >= lo && v <= hi)) refuse(field, shown(v), expected);
}

void validate(const NrlmsiseInput& in, const NrlmsiseSwitches& switches) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (in.day_of_year < 1 || in.day_of_year > 366) refuse("day_of_year", std::to_string(in.day_of_year), "1..366");
  check_range("seconds_ut", in.seconds_ut, 0.0, 86400.0, "0..86400 s");
  check_range("altitude_km", in.altitude_km, 0.0, kInf, "an altitude >= 0 km");
  check_range("latitude_deg", in.latitude_deg, -90.0, 90.0, "-90..90 deg");
  check_finite("longitude_deg", in.longitude_deg);
  check_finite("local_solar_time_h", in.local_solar_time_h);
  check_finite("f107a", in.f107a);
  if (!(in.f107a > 0.0)) refuse("f107a", shown(in.f107a), "F10.7 > 0 (solar flux units)");
  check_finite("f107", in.f107);
  if (!(in.f107 > 0.0)) refuse("f107", shown(in.f107), "F10.7 > 0 (solar flux units)");
  check_range("ap", in.ap, 0.0, kInf, "Ap >= 0");
  if (in.ap_history) {
    for (std::size_t i = 0; i < in.ap_history->size(); ++i)
      check_range("ap_history[" + std::to_string(i) + "]", (*in.ap_history)[i], 0.0, kInf, "Ap >= 0");
  }
  for (std::size_t i = 0; i < switches.sw.size(); ++i) {
    const int v = switches.sw[i];
    const bool ok = (v >= 0 && v <= 2) || (i == 9 && v == -1);
    if (!ok) refuse("switches[" + std::to_string(i) + "]", std::to_string(v), i == 9 ? "-1, 0, 1 or 2" : "0, 1 or 2");
  }
  if (switches.sw[9] == -1 && !in.ap_history)
    refuse("switches[9]", "-1", "ap_history to be set (switch 9 = -1 uses the 3-hour Ap history)");
}

}  // namespace

NrlmsiseOutput nrlmsise00(const NrlmsiseInput& input, const NrlmsiseSwitches& switches) {
  validate(input, switches);
  Context c;
  c.in.day_of_year = input.day_of_year;
  c.in.seconds_ut = input.seconds_ut;
  c.in.altitude_km = input.altitude_km;
  c.in.latitude_deg = input.latitude_deg;
  c.in.longitude_deg = input.longitude_deg;
  c.in.local_solar_time_h = input.local_solar_time_h;
  c.in.f107a = input.f107a;
  c.in.f107 = input.f107;
  c.in.ap = input.ap;
  std::array<int, 24> sw = switches.sw;
  if (input.ap_history) {
    c.in.ap_history = *input.ap_history;
    if (sw[9] == 1) sw[9] = -1;  // a given history is used (the reference's switch 9 = -1)
  }
  c.s = tselec(sw);

  const Species d = gtd7(c);
  constexpr double kPerCm3ToPerM3 = 1.0e6;     // cm^-3 -> m^-3
  constexpr double kGPerCm3ToKgPerM3 = 1.0e3;  // g/cm^3 -> kg/m^3
  NrlmsiseOutput out;
  out.he = d.he * kPerCm3ToPerM3;
  out.o = d.o * kPerCm3ToPerM3;
  out.n2 = d.n2 * kPerCm3ToPerM3;
  out.o2 = d.o2 * kPerCm3ToPerM3;
  out.ar = d.ar * kPerCm3ToPerM3;
  out.h = d.h * kPerCm3ToPerM3;
  out.n = d.n * kPerCm3ToPerM3;
  out.anomalous_o = d.hot_o * kPerCm3ToPerM3;
  out.mass_density = mass_density_cgs(d, false) * kGPerCm3ToKgPerM3;
  out.mass_density_with_anomalous_o = mass_density_cgs(d, true) * kGPerCm3ToKgPerM3;
  out.exospheric_temperature_k = d.tinf;
  out.temperature_k = d.tz;
  return out;
}

}  // namespace facetray::env
