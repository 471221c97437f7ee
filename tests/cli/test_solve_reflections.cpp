// `facetray solve` and `build` with reflections followed on (docs/cli.md, docs/physics.md): the --bounces and
// --diffuse-samples options, the JSON energy and error keys, and the refusals, each with exit status 2.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/cli/scratch_dir.hpp"
#include "tests/run_cli.hpp"

namespace {

using facetray::test::quoted;
using facetray::test::run_facetray;

class SolveReflections : public facetray::test::ScratchDirTest {
 protected:
  SolveReflections() : ScratchDirTest("solve-reflections") {}
  // A 90-degree groove of two perfect mirrors, 1 m deep (along the faces) and 2 m long, open to +z.
  std::filesystem::path groove(const std::string& rays = "") {
    std::ostringstream o;
    o.precision(17);
    o << 1.0 / std::sqrt(2.0);
    const std::string s = o.str();
    write("groove.obj", "v 0 -1 0\nv 0 1 0\nv -" + s + " 1 " + s + "\nv -" + s + " -1 " + s + "\nv " + s +
                            " -1 " + s + "\nv " + s + " 1 " + s + "\nf 1 2 3\nf 1 3 4\nf 1 5 6\nf 1 6 2\n");
    return write("groove.toml", "name = \"groove\"\n[materials.mirror]\nspecular = 1.0\n\n[[components]]\n"
                                "name = \"g\"\nmesh = \"groove.obj\"\nmaterial = \"mirror\"\n" + rays);
  }
};

TEST_F(SolveReflections, JsonCarriesEnergyAndInFlightBound) {
  // Lit along the bisector every ray reflects twice and leaves antiparallel: F = -2 A_cross S, A_cross = sqrt(2) L W.
  const double cross = std::sqrt(2.0) * 2.0;
  const auto r = run_facetray("solve --json --dir 0,0,1 --bounces 2 " + quoted(groove()));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out)["results"][0];
  EXPECT_EQ(j["method"], "first-hit");
  EXPECT_NEAR(j["srp"]["force"][2].get<double>(), -2.0 * cross, 5e-3 * 2.0 * cross);
  const auto& e = j["energy"];
  EXPECT_NEAR(e["reflected_escaped"].get<double>(), 1.0, 1e-12);  // nothing is absorbed by perfect mirrors
  EXPECT_EQ(e["in_flight"].get<double>(), 0.0);
  EXPECT_EQ(e["retained"].get<double>(), 0.0);
  EXPECT_EQ(j["error"]["srp_force_in_flight"].get<double>(), 0.0);
  EXPECT_EQ(j["error"]["srp_force_monte_carlo"].get<double>(), 0.0);

  // One bounce: the second mirror's reflection is not followed, so all the light is in flight, and the bound
  // 2 x in_flight x lit_area joins the force error.
  const auto one = run_facetray("solve --json --dir 0,0,1 --bounces 1 " + quoted(groove()));
  ASSERT_EQ(one.status, 0) << one.err;
  const auto k = nlohmann::json::parse(one.out)["results"][0];
  EXPECT_NEAR(k["energy"]["in_flight"].get<double>(), 1.0, 1e-12);
  const double bound = k["error"]["srp_force_in_flight"].get<double>();
  EXPECT_NEAR(bound, 2.0 * cross, 5e-3 * 2.0 * cross);  // 2 x in_flight (1) x A_cross
  EXPECT_GE(k["error"]["srp_force"].get<double>(), bound);

  // The model's [rays] bounces gives the same as the option.
  const auto m = run_facetray("solve --json --dir 0,0,1 " + quoted(groove("[rays]\nbounces = 2\n")));
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_EQ(nlohmann::json::parse(m.out)["results"][0]["srp"], j["srp"]);
}

TEST_F(SolveReflections, ClassicLawReportsAllReflectedLightInFlight) {
  const auto r = run_facetray("solve --json --dir 0,0,1 " + quoted(groove()));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out)["results"][0];
  EXPECT_NEAR(j["srp"]["force"][2].get<double>(), -std::sqrt(2.0) * 2.0, 1e-9);  // exact sum: -A_cross S
  EXPECT_NEAR(j["energy"]["in_flight"].get<double>(), 1.0, 1e-12);
  // The classic law's error is its own: the in-flight bound is reported beside it, not added.
  EXPECT_LT(j["error"]["srp_force"].get<double>(), j["error"]["srp_force_in_flight"].get<double>());
}

TEST_F(SolveReflections, BadValuesAndCombinationsExitWithStatus2) {
  const auto high = run_facetray("solve --dir 0,0,1 --bounces 17 " + quoted(groove()));
  EXPECT_EQ(high.status, 2);
  EXPECT_NE(high.err.find("--bounces 17: expected an integer from 0 to 16"), std::string::npos) << high.err;
  const auto samples = run_facetray("solve --dir 0,0,1 --diffuse-samples -1 " + quoted(groove()));
  EXPECT_EQ(samples.status, 2);
  EXPECT_NE(samples.err.find("--diffuse-samples"), std::string::npos) << samples.err;
  const auto exact = run_facetray("solve --dir 0,0,1 --bounces 1 --method exact-sum " + quoted(groove()));
  EXPECT_EQ(exact.status, 2);
  EXPECT_NE(exact.err.find("exact-sum"), std::string::npos) << exact.err;
  // A linear optical basis would be silently wrong once light reflects twice: refused before any ray is cast.
  const auto basis = run_facetray("build --basis --step 30 --bounces 1 --out " + quoted(dir_ / "t.exr") + " " +
                                  quoted(groove()));
  EXPECT_EQ(basis.status, 2);
  EXPECT_NE(basis.err.find("--basis"), std::string::npos) << basis.err;
  EXPECT_NE(basis.err.find("bounces"), std::string::npos) << basis.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "t.exr"));
}

}  // namespace
