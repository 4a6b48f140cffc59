// Static analysis with load stepping, against statics solved by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "support/fixture.h"

namespace flexmbd {
namespace {

using test::runRows;

TEST(StaticEquilibrium, SpringCarriesTheWeightInEqualLoadSteps) {
  // Reference: z = z0 - f m g / k at load factor f (linear spring on a vertical guide); the
  // guide carries no vertical load.
  RunResult r;
  const auto rows = runRows(R"J({"bodies": [{"name": "m", "type": "rigid", "mass": 2.0,
      "inertia": [0.01, 0.01, 0.01], "position": [0, 0, -1]}],
    "joints": [{"name": "rail", "type": "prismatic", "axis": [0, 0, 1], "a": {"body": "m"},
                "b": {"body": "ground"}}],
    "forces": [{"name": "s", "type": "spring_damper", "a": {"body": "m"},
                "b": {"body": "ground", "point": [0, 0, 0]}, "stiffness": 1000, "free_length": 1}],
    "sensors": [{"name": "p", "type": "position", "at": {"body": "m"}, "component": "z"},
                {"name": "r", "type": "reaction", "joint": "rail", "component": "fz"}],
    "solver": {"analysis": "static", "load_steps": 4}})J", r);
  ASSERT_EQ(r.status, "ok") << r.error;
  ASSERT_EQ(rows.size(), 4u);
  for (size_t k = 0; k < rows.size(); ++k) {
    const double f = (k + 1) / 4.0;
    EXPECT_DOUBLE_EQ(rows[k][0], f);
    EXPECT_NEAR(rows[k][1], -1 - f * 2.0 * 9.81 / 1000, 1e-12);
    EXPECT_NEAR(rows[k][2], 0.0, 1e-9);
  }
}

TEST(StaticEquilibrium, PendulumReleasedHorizontalHangsDown) {
  // Reference: the only stable equilibrium is straight down, hinge force m g upwards. At the
  // start the tangent stiffness about the hinge is zero (no tension yet): the damped phase
  // must carry the body a quarter turn.
  RunResult r;
  const auto rows = runRows(R"J({"bodies": [{"name": "ball", "type": "rigid", "mass": 1.5,
      "inertia": [0.001, 0.001, 0.001], "position": [1, 0, 0]}],
    "joints": [{"name": "pivot", "type": "revolute", "axis": [0, 1, 0],
                "a": {"body": "ball", "point": [-1, 0, 0]}, "b": {"body": "ground"}}],
    "sensors": [{"name": "p", "type": "position", "at": {"body": "ball"}},
                {"name": "r", "type": "reaction", "joint": "pivot"}],
    "solver": {"analysis": "static", "load_steps": 2}})J", r);
  ASSERT_EQ(r.status, "ok") << r.error;
  const auto& last = rows.back();
  EXPECT_NEAR(last[1], 0.0, 1e-9);
  EXPECT_NEAR(last[3], -1.0, 1e-9);
  EXPECT_NEAR(last[6], 1.5 * 9.81, 1e-9);
  EXPECT_NEAR(last[8], 0.0, 1e-9);  // no moment about the hinge axis at equilibrium
}

TEST(StaticEquilibrium, TwoBarTrussUnderAPointLoad) {
  // Reference: a symmetric two-spring truss (springs from (-1, 0, 0) and (1, 0, 0) to a node
  // at (0, 0, -h)) carrying F downwards: equilibrium 2 k (l - l0) sin(a) = F with
  // sin(a) = h / l, solved here by bisection (geometrically nonlinear, exact).
  RunResult r;
  const double k = 2000, F = 150, l0 = std::sqrt(1.0 + 0.25);
  const auto rows = runRows(R"J({"gravity": [0, 0, 0],
    "bodies": [{"name": "node", "type": "rigid", "mass": 1, "inertia": [0.01, 0.01, 0.01],
                "position": [0, 0, -0.5]}],
    "joints": [{"name": "plane", "type": "prismatic", "axis": [0, 0, 1], "a": {"body": "node"},
                "b": {"body": "ground"}}],
    "forces": [{"name": "left", "type": "spring_damper", "a": {"body": "node"},
                "b": {"body": "ground", "point": [-1, 0, 0]}, "stiffness": 2000},
               {"name": "right", "type": "spring_damper", "a": {"body": "node"},
                "b": {"body": "ground", "point": [1, 0, 0]}, "stiffness": 2000},
               {"name": "load", "type": "point_force", "at": {"body": "node"},
                "direction": [0, 0, -1], "value": 150}],
    "sensors": [{"name": "p", "type": "position", "at": {"body": "node"}, "component": "z"}],
    "solver": {"analysis": "static", "load_steps": 5}})J", r);
  ASSERT_EQ(r.status, "ok") << r.error;
  double lo = 0.5, hi = 2.0;
  for (int i = 0; i < 200; ++i) {
    const double h = 0.5 * (lo + hi), l = std::sqrt(1 + h * h);
    (2 * k * (l - l0) * h / l < F ? lo : hi) = h;
  }
  EXPECT_NEAR(rows.back()[1], -0.5 * (lo + hi), 1e-9);
}

TEST(StaticEquilibrium, AFreeBodyUnderGravityHasNoEquilibrium) {
  RunResult r;
  runRows(R"J({"bodies": [{"name": "b", "type": "rigid", "mass": 1, "inertia": [1, 1, 1]}],
    "solver": {"analysis": "static"}})J", r);
  EXPECT_EQ(r.status, "failed");
  EXPECT_NE(r.error.find("load step 1"), std::string::npos) << r.error;
}

}  // namespace
}  // namespace flexmbd
