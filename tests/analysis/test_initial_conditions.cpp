// Consistent initial conditions: assembly of slightly inconsistent positions, velocity
// projection, and redundant constraints detected and named.
#include <gtest/gtest.h>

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

TEST(InitialConditions, RedundantConstraintsAreNamed) {
  // A planar four-bar with four revolutes is overconstrained in space (Gruebler: -2 dof).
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
    "solver": {"t_end": 0.1}})J");
  std::vector<double> row;
  const RunResult r = sim->run([&](double, const std::vector<double>& v) { row = v; });
  EXPECT_EQ(r.status, "failed");
  EXPECT_NE(r.error.find("redundant constraints"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("joint 'j"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace flexmbd
