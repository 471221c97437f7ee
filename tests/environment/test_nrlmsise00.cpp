// NRLMSISE-00 against the 17 check cases of the reference test program (NRL Fortran release / Brodowski's C port,
// nrlmsise-00_test.c and the test output printed in its DOCUMENTATION), the refusals of bad input, and a few
// physical checks (ground pressure, monotonic density, continuity at the model's seams).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "env_test_support.hpp"
#include "environment/nrlmsise00.hpp"
#include "environment/nrlmsise00_coefficients.hpp"
#include "tables/input_error.hpp"

using namespace facetray;
using namespace facetray::env;
using namespace facetray::env_test;

namespace {

// The 17 inputs of nrlmsise-00_test.c: a base point (day 172, 29000 s UT, 400 km, 60 N, 70 W, 16 h local time,
// F10.7 = F10.7A = 150, Ap = 4) with one change per case; cases 15 and 16 use the Ap history (all 100, switch 9 = -1).
NrlmsiseInput reference_input(int k) {
  NrlmsiseInput in;
  in.day_of_year = 172;
  in.seconds_ut = 29000;
  in.altitude_km = 400;
  in.latitude_deg = 60;
  in.longitude_deg = -70;
  in.local_solar_time_h = 16;
  in.f107a = 150;
  in.f107 = 150;
  in.ap = 4;
  switch (k) {
    case 1:
      in.day_of_year = 81;
      break;
    case 2:
      in.seconds_ut = 75000, in.altitude_km = 1000;
      break;
    case 3:
      in.altitude_km = 100;
      break;
    case 4:
      in.latitude_deg = 0;
      break;
    case 5:
      in.longitude_deg = 0;
      break;
    case 6:
      in.local_solar_time_h = 4;
      break;
    case 7:
      in.f107a = 70;
      break;
    case 8:
      in.f107 = 180;
      break;
    case 9:
      in.ap = 40;
      break;
    case 10:
      in.altitude_km = 0;
      break;
    case 11:
      in.altitude_km = 10;
      break;
    case 12:
      in.altitude_km = 30;
      break;
    case 13:
      in.altitude_km = 50;
      break;
    case 14:
      in.altitude_km = 70;
      break;
    case 16:
      in.altitude_km = 100;
      break;
    default:
      break;
  }
  if (k >= 15) in.ap_history = std::array<double, 7>{100, 100, 100, 100, 100, 100, 100};
  return in;
}

NrlmsiseSwitches reference_switches(int k) {
  NrlmsiseSwitches sw;  // switch 0 = 0 (cgs, irrelevant here), 1..23 = 1
  if (k >= 15) sw[9] = -1;
  return sw;
}

// The reference output, as printed in its DOCUMENTATION ("7. Testing Output", %E, i.e. 7 significant digits), in
// its units and order: He, O, N2, O2, Ar number densities (cm^-3), total mass density (g/cm^3), H, N, anomalous O
// (cm^-3), exospheric and local temperature (K). All 17 cases call gtd7, so the total excludes anomalous O.
// Case 3's anomalous O is the C port's 2.819879E-42; the Fortran prints 0 there (DOCUMENTATION, last note).
constexpr double kReference[17][11] = {
    {6.665177E+05, 1.138806E+08, 1.998211E+07, 4.022764E+05, 3.557465E+03, 4.074714E-15, 3.475312E+04, 4.095913E+06,
     2.667273E+04, 1.250540E+03, 1.241416E+03},
    {3.407293E+06, 1.586333E+08, 1.391117E+07, 3.262560E+05, 1.559618E+03, 5.001846E-15, 4.854208E+04, 4.380967E+06,
     6.956682E+03, 1.166754E+03, 1.161710E+03},
    {1.123767E+05, 6.934130E+04, 4.247105E+01, 1.322750E-01, 2.618848E-05, 2.756772E-18, 2.016750E+04, 5.741256E+03,
     2.374394E+04, 1.239892E+03, 1.239891E+03},
    {5.411554E+07, 1.918893E+11, 6.115826E+12, 1.225201E+12, 6.023212E+10, 3.584426E-10, 1.059880E+07, 2.615737E+05,
     2.819879E-42, 1.027318E+03, 2.068878E+02},
    {1.851122E+06, 1.476555E+08, 1.579356E+07, 2.633795E+05, 1.588781E+03, 4.809630E-15, 5.816167E+04, 5.478984E+06,
     1.264446E+03, 1.212396E+03, 1.208135E+03},
    {8.673095E+05, 1.278862E+08, 1.822577E+07, 2.922214E+05, 2.402962E+03, 4.355866E-15, 3.686389E+04, 3.897276E+06,
     2.667273E+04, 1.220146E+03, 1.212712E+03},
    {5.776251E+05, 6.979139E+07, 1.236814E+07, 2.492868E+05, 1.405739E+03, 2.470651E-15, 5.291986E+04, 1.069814E+06,
     2.667273E+04, 1.116385E+03, 1.112999E+03},
    {3.740304E+05, 4.782720E+07, 5.240380E+06, 1.759875E+05, 5.501649E+02, 1.571889E-15, 8.896776E+04, 1.979741E+06,
     9.121815E+03, 1.031247E+03, 1.024848E+03},
    {6.748339E+05, 1.245315E+08, 2.369010E+07, 4.911583E+05, 4.578781E+03, 4.564420E-15, 3.244595E+04, 5.370833E+06,
     2.667273E+04, 1.306052E+03, 1.293374E+03},
    {5.528601E+05, 1.198041E+08, 3.495798E+07, 9.339618E+05, 1.096255E+04, 4.974543E-15, 2.686428E+04, 4.889974E+06,
     2.805445E+04, 1.361868E+03, 1.347389E+03},
    {1.375488E+14, 0.000000E+00, 2.049687E+19, 5.498695E+18, 2.451733E+17, 1.261066E-03, 0.000000E+00, 0.000000E+00,
     0.000000E+00, 1.027318E+03, 2.814648E+02},
    {4.427443E+13, 0.000000E+00, 6.597567E+18, 1.769929E+18, 7.891680E+16, 4.059139E-04, 0.000000E+00, 0.000000E+00,
     0.000000E+00, 1.027318E+03, 2.274180E+02},
    {2.127829E+12, 0.000000E+00, 3.170791E+17, 8.506280E+16, 3.792741E+15, 1.950822E-05, 0.000000E+00, 0.000000E+00,
     0.000000E+00, 1.027318E+03, 2.374389E+02},
    {1.412184E+11, 0.000000E+00, 2.104370E+16, 5.645392E+15, 2.517142E+14, 1.294709E-06, 0.000000E+00, 0.000000E+00,
     0.000000E+00, 1.027318E+03, 2.795551E+02},
    {1.254884E+10, 0.000000E+00, 1.874533E+15, 4.923051E+14, 2.239685E+13, 1.147668E-07, 0.000000E+00, 0.000000E+00,
     0.000000E+00, 1.027318E+03, 2.190732E+02},
    {5.196477E+05, 1.274494E+08, 4.850450E+07, 1.720838E+06, 2.354487E+04, 5.881940E-15, 2.500078E+04, 6.279210E+06,
     2.667273E+04, 1.426412E+03, 1.408608E+03},
    {4.260860E+07, 1.241342E+11, 4.929562E+12, 1.048407E+12, 4.993465E+10, 2.914304E-10, 8.831229E+06, 2.252516E+05,
     2.415246E-42, 1.027318E+03, 1.934071E+02},
};

// gtd7d's total mass density (g/cm^3, anomalous O included) for the same 17 inputs: the reference C port's own
// output (%E), from running nrlmsise-00_test.c with gtd7 replaced by gtd7d; the DOCUMENTATION does not print it.
constexpr double kReferenceGtd7d[17] = {4.075422E-15, 5.002030E-15, 3.387411E-18, 3.584426E-10, 4.809664E-15,
                                        4.356574E-15, 2.471360E-15, 1.572131E-15, 4.565129E-15, 4.975288E-15,
                                        1.261066E-03, 4.059139E-04, 1.950822E-05, 1.294709E-06, 1.147668E-07,
                                        5.882649E-15, 2.914304E-10};

// Half a unit in the last (7th) significant digit of a value printed with %E: agreement to the printed rounding.
double half_last_digit(double printed) {
  if (printed == 0.0) return 0.0;
  return 0.5e-6 * std::pow(10.0, std::floor(std::log10(std::fabs(printed)))) * (1.0 + 1e-9);
}

// Our output in the reference's order, converted back to its cgs units (m^-3 -> cm^-3, kg/m^3 -> g/cm^3).
std::array<double, 11> as_reference_prints(const NrlmsiseOutput& o) {
  constexpr double cm3 = 1e-6, gcm3 = 1e-3;
  return {o.he * cm3,          o.o * cm3,
          o.n2 * cm3,          o.o2 * cm3,
          o.ar * cm3,          o.mass_density * gcm3,
          o.h * cm3,           o.n * cm3,
          o.anomalous_o * cm3, o.exospheric_temperature_k,
          o.temperature_k};
}

const char* const kNames[11] = {"He", "O", "N2", "O2", "Ar", "rho", "H", "N", "anomalous O", "Tinf", "T"};

}  // namespace

TEST(Nrlmsise00, SeventeenReferenceCasesAgreeToThePrintedSevenDigits) {
  for (int k = 0; k < 17; ++k) {
    const auto got = as_reference_prints(nrlmsise00(reference_input(k), reference_switches(k)));
    for (int j = 0; j < 11; ++j) {
      const double want = kReference[k][j];
      if (want == 0.0)
        EXPECT_EQ(got[static_cast<std::size_t>(j)], 0.0) << "case " << k << " " << kNames[j];
      else
        EXPECT_NEAR(got[static_cast<std::size_t>(j)], want, half_last_digit(want)) << "case " << k << " " << kNames[j];
    }
  }
}

TEST(Nrlmsise00, SiUnitsAreTheReferenceCgsTimesTheirFactors) {
  // Case 0 read directly in SI: cm^-3 x 1e6 = m^-3, g/cm^3 x 1e3 = kg/m^3.
  const NrlmsiseOutput o = nrlmsise00(reference_input(0));
  EXPECT_NEAR(o.o, 1.138806E+14, half_last_digit(1.138806E+08) * 1e6);
  EXPECT_NEAR(o.mass_density, 4.074714E-12, half_last_digit(4.074714E-15) * 1e3);
  EXPECT_NEAR(o.temperature_k, 1241.416, 0.0005);
}

TEST(Nrlmsise00, DragDensityIncludesAnomalousOxygenAsGtd7d) {
  for (int k = 0; k < 17; ++k) {
    const NrlmsiseOutput o = nrlmsise00(reference_input(k), reference_switches(k));
    const double want = kReferenceGtd7d[k];
    EXPECT_NEAR(o.mass_density_with_anomalous_o * 1e-3, want, half_last_digit(want)) << "case " << k;
    // The two totals differ by exactly the anomalous O mass (16 u, the model's 1.66e-27 kg per u).
    EXPECT_NEAR(o.mass_density_with_anomalous_o - o.mass_density, 16.0 * 1.66e-27 * o.anomalous_o,
                1e-12 * o.mass_density_with_anomalous_o)
        << "case " << k;
  }
}

TEST(Nrlmsise00, ApHistoryIsUsedWhenGivenAndSwitch9IsOne) {
  // Switch 9 = 1 with ap_history set selects the history (the reference's -1); switch 9 = 0 turns Ap off.
  NrlmsiseSwitches on;  // switch 9 = 1
  const auto a = nrlmsise00(reference_input(15), on);
  EXPECT_NEAR(a.mass_density * 1e-3, kReference[15][5], half_last_digit(kReference[15][5]));
  NrlmsiseSwitches off;
  off[9] = 0;
  const auto b = nrlmsise00(reference_input(15), off);
  const auto c = nrlmsise00(reference_input(0), off);
  EXPECT_EQ(b.mass_density, c.mass_density);  // without Ap effects the history and the daily Ap do not matter
  EXPECT_LT(b.mass_density, a.mass_density);
}

TEST(Nrlmsise00, CallsKeepNoStateBetweenThem) {
  // The reference keeps its intermediate terms in static variables; here a result must not depend on the call
  // before it. Case 16 (Ap history, 100 km) after case 14 (daily Ap, 70 km), and the other way round.
  const auto first16 = nrlmsise00(reference_input(16), reference_switches(16));
  const auto first14 = nrlmsise00(reference_input(14), reference_switches(14));
  const auto again16 = nrlmsise00(reference_input(16), reference_switches(16));
  const auto again14 = nrlmsise00(reference_input(14), reference_switches(14));
  EXPECT_EQ(first16.mass_density, again16.mass_density);
  EXPECT_EQ(first16.temperature_k, again16.temperature_k);
  EXPECT_EQ(first14.mass_density, again14.mass_density);
  EXPECT_EQ(first14.temperature_k, again14.temperature_k);
}

TEST(Nrlmsise00, GroundPressureAndDensityAreThoseOfTheRealAtmosphere) {
  // At sea level p = n k T should be about one atmosphere, and rho about 1.2 kg/m^3 (case 10: 60 N, June).
  const NrlmsiseOutput o = nrlmsise00(reference_input(10));
  const double n = o.he + o.o + o.n2 + o.o2 + o.ar + o.h + o.n;
  const double p = n * 1.380649e-23 * o.temperature_k;
  EXPECT_NEAR(p, 101325.0, 0.05 * 101325.0);
  EXPECT_NEAR(o.mass_density, 1.26, 0.1);
  EXPECT_NEAR(o.n2 / n, 0.78, 0.01);  // N2 mole fraction
  EXPECT_NEAR(o.o2 / n, 0.21, 0.01);  // O2 mole fraction
}

TEST(Nrlmsise00, DensityFallsWithAltitudeAndIsContinuousAtTheSeams) {
  NrlmsiseInput in = reference_input(0);
  double previous = INFINITY;
  for (double h = 0.0; h <= 1000.0; h += 2.5) {
    in.altitude_km = h;
    const double rho = nrlmsise00(in).mass_density;
    EXPECT_LT(rho, previous) << h << " km";
    previous = rho;
  }
  // 72.5 km joins the thermosphere and the lower atmosphere, 32.5 km two lower-atmosphere splines, za = 123.435 km
  // the Bates profile and the lower-thermosphere spline.
  for (double seam : {32.5, 72.5, 123.435}) {
    in.altitude_km = seam - 1e-7;
    const NrlmsiseOutput below = nrlmsise00(in);
    in.altitude_km = seam;
    const NrlmsiseOutput at = nrlmsise00(in);
    EXPECT_NEAR(below.mass_density, at.mass_density, 1e-6 * at.mass_density) << seam;
    EXPECT_NEAR(below.n2, at.n2, 1e-6 * at.n2) << seam;
    EXPECT_NEAR(below.temperature_k, at.temperature_k, 1e-6 * at.temperature_k) << seam;
  }
}

TEST(Nrlmsise00, LowerAtmosphereSetsCarryTheParameterSetMark) {
  // glob7s (the lower-atmosphere expansion) is written for parameter set 2, which each of its tables marks in p[99].
  for (const auto& p : nrlmsise_data::ptl) EXPECT_EQ(p[99], 2.0);
  for (const auto& p : nrlmsise_data::pma) EXPECT_EQ(p[99], 2.0);
}

TEST(Nrlmsise00, BadInputIsRefusedNamingTheField) {
  auto refuse = [](auto change, std::initializer_list<std::string> fragments) {
    NrlmsiseInput in = reference_input(0);
    NrlmsiseSwitches sw;
    change(in, sw);
    expect_input_error([&] { nrlmsise00(in, sw); }, fragments);
  };
  using In = NrlmsiseInput;
  using Sw = NrlmsiseSwitches;
  refuse([](In& in, Sw&) { in.day_of_year = 0; }, {"day_of_year", "1..366"});
  refuse([](In& in, Sw&) { in.day_of_year = 367; }, {"day_of_year", "1..366"});
  refuse([](In& in, Sw&) { in.seconds_ut = -1; }, {"seconds_ut", "0..86400"});
  refuse([](In& in, Sw&) { in.seconds_ut = NAN; }, {"seconds_ut", "finite"});
  refuse([](In& in, Sw&) { in.altitude_km = -0.5; }, {"altitude_km", ">= 0"});
  refuse([](In& in, Sw&) { in.altitude_km = INFINITY; }, {"altitude_km", "finite"});
  refuse([](In& in, Sw&) { in.latitude_deg = 90.5; }, {"latitude_deg", "-90..90"});
  refuse([](In& in, Sw&) { in.longitude_deg = NAN; }, {"longitude_deg", "finite"});
  refuse([](In& in, Sw&) { in.local_solar_time_h = -INFINITY; }, {"local_solar_time_h", "finite"});
  refuse([](In& in, Sw&) { in.f107a = 0; }, {"f107a", "> 0"});
  refuse([](In& in, Sw&) { in.f107 = -70; }, {"f107", "> 0"});
  refuse([](In& in, Sw&) { in.f107 = NAN; }, {"f107", "finite"});
  refuse([](In& in, Sw&) { in.ap = -1; }, {"ap", ">= 0"});
  refuse([](In& in, Sw&) { in.ap_history = std::array<double, 7>{4, 4, 4, -3, 4, 4, 4}; }, {"ap_history[3]", ">= 0"});
  refuse([](In&, Sw& sw) { sw[4] = 3; }, {"switches[4]", "0, 1 or 2"});
  refuse([](In&, Sw& sw) { sw[7] = -1; }, {"switches[7]", "0, 1 or 2"});
  refuse([](In&, Sw& sw) { sw[9] = -2; }, {"switches[9]", "-1, 0, 1 or 2"});
  refuse([](In&, Sw& sw) { sw[9] = -1; }, {"switches[9]", "ap_history"});
}

TEST(Nrlmsise00, LimitsOfTheAcceptedRangesAreAccepted) {
  NrlmsiseInput in = reference_input(0);
  for (int doy : {1, 366}) {
    in.day_of_year = doy;
    EXPECT_NO_THROW(nrlmsise00(in));
  }
  in = reference_input(0);
  in.latitude_deg = -90;
  in.seconds_ut = 86400;
  in.ap = 0;
  in.altitude_km = 0;
  const auto o = nrlmsise00(in);
  EXPECT_GT(o.mass_density, 0.0);
  EXPECT_TRUE(std::isfinite(o.temperature_k));
}
