// What each joint lets through, checked on motions with closed-form answers:
// prismatic = frictionless incline, cylindrical = falling spinning shaft, fixed = weld with a
// static reaction, motion = prescribed angle and displacement followed exactly, spherical =
// point kept, revolute = rotation about the axis only.
#include <gtest/gtest.h>

#include <cmath>

#include "math/euler.h"
#include "support/fixture.h"

namespace flexmbd {
namespace {

using test::build;

// Runs a model and returns the last sampled row and state.
struct Last {
  std::vector<double> row;
  State state;
};
Last runToEnd(const std::string& json) {
  auto sim = build(json);
  Last last;
  const RunResult r = sim->run([&](double, const std::vector<double>& v) { last.row = v; });
  EXPECT_EQ(r.status, "ok") << r.error;
  last.state = sim->state();
  return last;
}

const char* kBlock = R"J("bodies": [{"name": "block", "type": "rigid", "mass": 2.0,
    "inertia": [0.01, 0.02, 0.03], "position": [0, 0, 0]}],)J";

TEST(Joints, PrismaticIsAFrictionlessIncline) {
  // Reference: s(t) = g (d . g_hat) t^2 / 2 along the guide d (30 degrees down the slope).
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6), t = 1.0;
  const Last last = runToEnd(std::string("{") + kBlock + R"J(
    "joints": [{"name": "guide", "type": "prismatic", "axis": [)J" + std::to_string(c) + ", 0, " +
                             std::to_string(-s) + R"J(],
                "a": {"body": "block"}, "b": {"body": "ground"}}],
    "sensors": [{"name": "p", "type": "position", "at": {"body": "block"}},
                {"name": "q", "type": "orientation", "body": "block"}],
    "solver": {"t_end": 1.0, "integrator": "hht", "step": 1e-3}})J");
  const double dist = 0.5 * 9.81 * s * t * t;
  EXPECT_NEAR(last.row[0], dist * c, 1e-6);
  EXPECT_NEAR(last.row[1], 0.0, 1e-9);
  EXPECT_NEAR(last.row[2], -dist * s, 1e-6);
  EXPECT_NEAR(last.row[3], 1.0, 1e-9);  // no rotation
}

TEST(Joints, CylindricalFreesSpinAndSlideAlongTheAxis) {
  // Reference: free fall along z (z = -g t^2 / 2) with a constant spin rate about z.
  const std::string json = R"J({"bodies": [{"name": "block", "type": "rigid", "mass": 2.0,
      "inertia": [0.01, 0.02, 0.03], "angular_velocity": [0, 0, 3]}],
    "joints": [{"name": "shaft", "type": "cylindrical", "axis": [0, 0, 1],
                "a": {"body": "block"}, "b": {"body": "ground"}}],
    "sensors": [{"name": "p", "type": "position", "at": {"body": "block"}},
                {"name": "q", "type": "orientation", "body": "block"}],
    "solver": {"t_end": 0.5, "integrator": "abm-pece", "step": 1e-3}})J";
  const Last spin = runToEnd(json);
  EXPECT_NEAR(spin.row[2], -0.5 * 9.81 * 0.25, 1e-8);
  EXPECT_NEAR(spin.row[0], 0.0, 1e-10);
  // Quaternion of a rotation of 3 * 0.5 rad about z.
  EXPECT_NEAR(spin.row[3], std::cos(0.75), 1e-8);
  EXPECT_NEAR(spin.row[6], std::sin(0.75), 1e-8);
}

TEST(Joints, FixedJointHoldsTheBodyAndCarriesItsWeight) {
  // Reference: statics: the weld carries F = m g upwards and the moment of the weight about the
  // weld point, M = r x (-m g) with r from the weld point to the CM.
  const Last last = runToEnd(R"J({"bodies": [{"name": "arm", "type": "rigid", "mass": 3.0,
      "inertia": [0.01, 0.02, 0.03], "position": [0.5, 0, 0]}],
    "joints": [{"name": "weld", "type": "fixed", "a": {"body": "arm", "point": [-0.5, 0, 0]},
                "b": {"body": "ground"}}],
    "sensors": [{"name": "p", "type": "position", "at": {"body": "arm"}},
                {"name": "r", "type": "reaction", "joint": "weld"}],
    "solver": {"t_end": 0.2, "integrator": "hht", "step": 1e-3}})J");
  EXPECT_NEAR(last.row[0], 0.5, 1e-12);
  EXPECT_NEAR(last.row[2], 0.0, 1e-12);
  // Reaction on the arm at the weld: +m g up, torque balancing the weight's moment.
  EXPECT_NEAR(last.row[5], 3.0 * 9.81, 1e-6);
  // The weight's moment about the weld is r x (-m g z) = +0.5 m g y; the weld balances it.
  EXPECT_NEAR(last.row[7], -0.5 * 3.0 * 9.81, 1e-6);
  EXPECT_NEAR(last.row[3], 0.0, 1e-6);
  EXPECT_NEAR(last.row[6], 0.0, 1e-6);
}

TEST(Joints, MotionDriversFollowTheirExpressions) {
  // Reference: the drivers' own expressions, theta(t) = 2 t + sin(t) about z and
  // x(t) = 0.1 t^2 for a second body sliding on a prismatic along x.
  const Last last = runToEnd(R"J({"gravity": [0, 0, -9.81],
    "bodies": [{"name": "disc", "type": "rigid", "mass": 1.0, "inertia": [0.1, 0.1, 0.2]},
               {"name": "cart", "type": "rigid", "mass": 1.0, "inertia": [0.1, 0.1, 0.1],
                "position": [0, 1, 0]}],
    "joints": [{"name": "axle", "type": "revolute", "axis": [0, 0, 1],
                "a": {"body": "disc"}, "b": {"body": "ground"}},
               {"name": "spin", "type": "motion", "dof": "rz", "value": "2*t + sin(t)",
                "a": {"body": "disc"}, "b": {"body": "ground"}},
               {"name": "rail", "type": "prismatic", "axis": [1, 0, 0],
                "a": {"body": "cart"}, "b": {"body": "ground"}},
               {"name": "push", "type": "motion", "dof": "x", "value": "0.1*t^2",
                "a": {"body": "cart"}, "b": {"body": "ground"}}],
    "sensors": [{"name": "q", "type": "orientation", "body": "disc"},
                {"name": "p", "type": "position", "at": {"body": "cart"}},
                {"name": "v", "type": "velocity", "at": {"body": "cart"}, "component": "x"},
                {"name": "f", "type": "reaction", "joint": "push", "component": "fx"}],
    "solver": {"t_end": 1.5, "integrator": "hht", "step": 1e-3}})J");
  const double th = 2 * 1.5 + std::sin(1.5);
  EXPECT_NEAR(last.row[0], std::cos(th / 2), 1e-7);
  EXPECT_NEAR(last.row[3], std::sin(th / 2), 1e-7);
  EXPECT_NEAR(last.row[4], 0.1 * 1.5 * 1.5, 1e-9);
  EXPECT_NEAR(last.row[7], 0.2 * 1.5, 1e-4);      // index-3 velocities: O(h) accurate
  EXPECT_NEAR(last.row[8], 1.0 * 0.2, 1e-3);      // driving force m x'' on the cart
}

TEST(Joints, SphericalKeepsThePointAndRevoluteKeepsTheAxis) {
  // Reference: kinematics: |p - pivot| = L for the spherical pendulum, and the revolute
  // body's rotation axis stays the joint axis (its y axis stays world y).
  const Last sph = runToEnd(R"J({"bodies": [{"name": "bob", "type": "rigid", "mass": 1.0,
      "inertia": [0.01, 0.01, 0.01], "position": [0.6, 0, -0.8], "velocity": [0, 1.5, 0]}],
    "joints": [{"name": "ball", "type": "spherical", "a": {"body": "bob", "point": [-0.6, 0, 0.8]},
                "b": {"body": "ground"}}],
    "sensors": [{"name": "p", "type": "position", "at": {"body": "bob"}}],
    "solver": {"t_end": 2.0, "integrator": "abm-pece", "step": 1e-3}})J");
  EXPECT_NEAR(Vec3(sph.row[0], sph.row[1], sph.row[2]).norm(), 1.0, 1e-8);
  EXPECT_GT(std::abs(sph.row[1]), 0.05);  // it left the x-z plane (conical motion)

  const Last rev = runToEnd(R"J({"bodies": [{"name": "bar", "type": "rigid", "mass": 1.0,
      "inertia": [0.01, 0.02, 0.03], "position": [0.3, 0, 0.4], "angular_velocity": [1, 0, 2]}],
    "joints": [{"name": "hinge", "type": "revolute", "axis": [0, 1, 0],
                "a": {"body": "bar", "point": [-0.3, 0, -0.4]}, "b": {"body": "ground"}}],
    "sensors": [{"name": "q", "type": "orientation", "body": "bar"}],
    "solver": {"t_end": 1.0, "integrator": "hht", "step": 1e-3}})J");
  const Eigen::Vector4d p(rev.row[0], rev.row[1], rev.row[2], rev.row[3]);
  EXPECT_NEAR((euler::A(p) * Vec3::UnitY() - Vec3::UnitY()).norm(), 0.0, 1e-8);
}

}  // namespace
}  // namespace flexmbd
