// Consistent initial conditions: assembly of slightly inconsistent positions, velocity
// projection, and redundant constraints detected and named.
#include <gtest/gtest.h>

#include <algorithm>

#include "analysis/initial_conditions.h"
#include "support/fixture.h"

namespace flexmbd {
namespace {

TEST(InitialConditions, AssemblesPositionsAndProjectsVelocities) {
  // The joint's b point is 1 mm off the body's point: the assembly moves the body onto it.
  // The given velocity (0.3 along the rod, 1 across, no spin) violates the hinge: the
  // kinetic-energy-closest consistent motion drops the radial part and shares the tangential
  // one with the spin it needs: u = v_z m / (m + I / L^2) = 1 / 1.01 (I = 0.01, m = L = 1).
  auto sim = test::build(R"J({"bodies": [{"name": "bob", "type": "rigid", "mass": 1,
      "inertia": [0.01, 0.01, 0.01], "position": [1, 0, 0], "velocity": [0.3, 0, 1]}],
    "joints": [{"name": "hinge", "type": "revolute", "axis": [0, 1, 0],
                "a": {"body": "bob", "point": [-1, 0, 0]},
                "b": {"body": "ground", "point": [0.001, 0, 0]}}]})J");
  State s;
  const auto rep = consistentInitialConditions(sim->system(), s, "klu");
  EXPECT_NEAR(rep.position_correction, 0.001, 1e-4);
  EXPECT_LT(sim->system().phi().lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_NEAR(s.v[0], 0.0, 1e-9);  // radial component removed
  EXPECT_NEAR(s.v[2], 1.0 / 1.01, 2e-6);
}

TEST(InitialConditions, RedundantJointEquationsAreNamedAndTurnedOff) {
  // A planar four-bar with four revolutes is overconstrained in space (Gruebler: -2 dof). The
  // redundant equations (of the last joint) are turned off with a warning naming them, and the
  // linkage still moves as a four-bar: the rocker's ground pivot stays put (reference: the
  // removed equations are implied by the others, so they hold to solver tolerance).
  const std::string bar = R"J("type": "rigid", "mass": 1, "inertia": [0.01, 0.01, 0.01])J";
  auto sim = test::build(R"J({"bodies": [
      {"name": "crank", )J" + bar + R"J(, "position": [0, 0.5, 0]},
      {"name": "coupler", )J" + bar + R"J(, "position": [0.5, 1, 0]},
      {"name": "rocker", )J" + bar + R"J(, "position": [1, 0.5, 0]}],
    "joints": [
      {"name": "j1", "type": "revolute", "axis": [0, 0, 1], "a": {"body": "crank", "point": [0, -0.5, 0]}, "b": {"body": "ground"}},
      {"name": "j2", "type": "revolute", "axis": [0, 0, 1], "a": {"body": "coupler", "point": [-0.5, 0, 0]}, "b": {"body": "crank"}},
      {"name": "j3", "type": "revolute", "axis": [0, 0, 1], "a": {"body": "rocker", "point": [0, 0.5, 0]}, "b": {"body": "coupler"}},
      {"name": "j4", "type": "revolute", "axis": [0, 0, 1], "a": {"body": "rocker", "point": [0, -0.5, 0]}, "b": {"body": "ground"}}],
    "sensors": [{"name": "pivot", "type": "position", "at": {"body": "rocker", "point": [0, -0.5, 0]}},
                {"name": "tip", "type": "position", "at": {"body": "crank", "point": [0, 0.5, 0]}}],
    "gravity": [0.3, -9.81, 0],
    "solver": {"t_end": 0.5}})J");
  std::vector<std::vector<double>> rows;
  const RunResult r = sim->run([&](double, const std::vector<double>& v) { rows.push_back(v); });
  ASSERT_EQ(r.status, "ok") << r.error;
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("redundant constraint equations turned off"), std::string::npos)
      << r.warnings[0];
  EXPECT_NE(r.warnings[0].find("joint 'j4'"), std::string::npos) << r.warnings[0];
  double drift = 0, motion = 0;
  for (const auto& v : rows) {
    drift = std::max({drift, std::abs(v[0] - 1), std::abs(v[1]), std::abs(v[2])});
    motion = std::max(motion, std::abs(v[3] - rows.front()[3]));
  }
  EXPECT_LT(drift, 1e-8);
  EXPECT_GT(motion, 0.05);
  // A second run of the same system finds nothing new to turn off.
  const RunResult again = sim->run([](double, const std::vector<double>&) {});
  EXPECT_EQ(again.status, "ok") << again.error;
  EXPECT_TRUE(again.warnings.empty());
  // Gruebler counts -2 dof; the linkage has 1: 3 redundant equations.
  EXPECT_EQ(sim->data().inactive_rows.size(), 3u);
}

TEST(InitialConditions, ADuplicateDriverIsTurnedOffAndNamed) {
  // Two motion drivers prescribing the same coordinate: the second one's equation depends on
  // the first; it is the one turned off (the joints' order decides), and the run goes on.
  auto sim = test::build(R"J({"bodies": [
      {"name": "a", "type": "rigid", "mass": 1, "inertia": [0.01, 0.01, 0.01]}],
    "joints": [
      {"name": "m1", "type": "motion", "dof": "x", "value": "0", "a": {"body": "a"}, "b": {"body": "ground"}},
      {"name": "m2", "type": "motion", "dof": "x", "value": "0", "a": {"body": "a"}, "b": {"body": "ground"}}],
    "solver": {"t_end": 0.01}})J");
  const RunResult r = sim->run([](double, const std::vector<double>&) {});
  ASSERT_EQ(r.status, "ok") << r.error;
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("joint 'm2'"), std::string::npos) << r.warnings[0];
}

}  // namespace
}  // namespace flexmbd
