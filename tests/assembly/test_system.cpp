// Every constraint's and force element's Jacobians against central finite differences,
// through the assembled system (so the sparse scatter is checked too): Phi_q, Phi_t, gamma,
// K = d(M a + Phi_q^T lambda - Q)/dq and C = -dQ/dv, at random states off the constraint
// manifold. Reference: the finite differences of the residual functions themselves.
#include <gtest/gtest.h>

#include <random>

#include "support/fixture.h"

namespace flexmbd {
namespace {

using test::build;

// Two rigid bodies in general poses and one joint/force of each kind between them, or between
// one of them and the ground. Time-dependent drives exercise Phi_t and gamma's time terms.
std::string model(const std::string& joint, const std::string& force) {
  return R"({
    "gravity": [0.3, -1.2, -9.81],
    "bodies": [
      {"name": "b1", "type": "rigid", "mass": 2.0, "inertia": [0.3, 0.4, 0.5],
       "position": [0.1, 0.2, 0.3], "orientation": [0.9, 0.1, -0.3, 0.3],
       "velocity": [0.3, -0.2, 0.5], "angular_velocity": [1.0, -2.0, 0.5]},
      {"name": "b2", "type": "rigid", "mass": 1.5,
       "inertia": [0.2, 0.01, 0.0, 0.01, 0.25, 0.02, 0.0, 0.02, 0.3],
       "position": [0.6, -0.1, 0.4], "orientation": [0.8, -0.2, 0.4, 0.4],
       "velocity": [-0.4, 0.1, 0.2], "angular_velocity": [0.3, 0.7, -1.1]}
    ],
    "joints": [)" + joint + R"(],
    "forces": [)" + force + R"(]
  })";
}

struct Case {
  const char* name;
  std::string joint, force;
};

std::vector<Case> cases() {
  const std::string pa = R"J("a": {"body": "b1", "point": [0.1, -0.2, 0.05]})J";
  const std::string pb = R"J("b": {"body": "b2", "point": [-0.1, 0.15, 0.2]})J";
  const std::string pg = R"J("b": {"body": "ground", "point": [0.3, 0.1, 0.2]})J";
  auto j = [](const std::string& body) { return "{\"name\": \"j\", " + body + "}"; };
  return {
      {"spherical", j(R"J("type": "spherical", )J" + pa + ", " + pb), ""},
      {"revolute", j(R"J("type": "revolute", "axis": [0.2, 1, 0.3], )J" + pa + ", " + pb), ""},
      {"prismatic", j(R"J("type": "prismatic", "axis": [1, 0.2, -0.1], )J" + pa + ", " + pb), ""},
      {"cylindrical", j(R"J("type": "cylindrical", "axis": [0, 0.3, 1], )J" + pa + ", " + pb), ""},
      {"fixed", j(R"J("type": "fixed", )J" + pa + ", " + pb), ""},
      {"fixed_ground", j(R"J("type": "fixed", )J" + pa + ", " + pg), ""},
      {"motion_x", j(R"J("type": "motion", "dof": "x", "value": "0.1*sin(3*t)", )J" + pa + ", " + pb), ""},
      {"motion_rz", j(R"J("type": "motion", "dof": "rz", "value": "0.4*t + 0.2*t^2", )J" + pa + ", " + pb), ""},
      {"motion_ry_ground", j(R"J("type": "motion", "dof": "ry", "value": "cos(2*t)", )J" + pa + ", " + pg), ""},
      {"point_force", "", R"J({"name": "f", "type": "point_force", "at": {"body": "b1", "point": [0.2, 0.1, -0.3]},
                              "direction": [0.3, 1, 0.2], "value": "5*sin(t)"})J"},
      {"torque", "", R"J({"name": "f", "type": "torque", "at": {"body": "b2"}, "axis": [1, 0.5, 0.2], "value": "2+t"})J"},
      {"spring_damper", "", R"J({"name": "f", "type": "spring_damper", "a": {"body": "b1", "point": [0.1, 0, 0.2]},
                                "b": {"body": "b2", "point": [0, 0.2, -0.1]}, "stiffness": 300, "damping": 7, "free_length": 0.2})J"},
      {"spring_ground", "", R"J({"name": "f", "type": "spring_damper", "a": {"body": "b1", "point": [0.1, 0, 0.2]},
                                "b": {"body": "ground", "point": [1, 1, 0]}, "stiffness": 50, "damping": 3})J"},
  };
}

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class SystemJacobians : public ::testing::TestWithParam<Case> {};

TEST_P(SystemJacobians, MatchFiniteDifferences) {
  auto sim = build(model(GetParam().joint, GetParam().force));
  test::checkSystemJacobians(sim->system());
}

INSTANTIATE_TEST_SUITE_P(AllElements, SystemJacobians, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace flexmbd
