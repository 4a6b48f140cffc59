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
using test::fdJacobian;
using test::relError;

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
  MultibodySystem& sys = sim->system();
  const int n = sys.numCoordinates(), m = sys.numConstraints();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  VecX q, v;
  sys.initialState(q, v);
  for (int i = 0; i < n; ++i) q[i] += 0.05 * u(rng);  // off the manifold, p not unit
  const VecX a = VecX::NullaryExpr(n, [&] { return u(rng); });
  const VecX lambda = VecX::NullaryExpr(m, [&] { return 10 * u(rng); });
  const double t = 0.37;

  // Residual r(q, v) = M(q) a + Phi_q(q)^T lambda - Q(t, q, v).
  auto residual = [&](const VecX& qq, const VecX& vv) {
    VecX Ma(n), CL(n);
    sys.evaluate(t, qq, vv);
    sys.massTimes(a, Ma);
    sys.constraintForces(lambda, CL);
    return VecX(Ma + CL - sys.Q());
  };
  const MatX K_fd = fdJacobian([&](const VecX& x) { return residual(x, v); }, q);
  const MatX C_fd = fdJacobian([&](const VecX& x) { return residual(q, x); }, v);
  const MatX Phiq_fd = fdJacobian(
      [&](const VecX& x) { sys.evaluate(t, x, v); return VecX(sys.phi()); }, q);

  sys.evaluate(t, q, v);
  sys.assembleKkt(a, lambda, {0.0, 1.0, 0.0, 1.0});
  const MatX kkt = MatX(sys.kkt());
  EXPECT_LT(relError(kkt.topLeftCorner(n, n), K_fd), 1e-6) << "K";
  EXPECT_LT(relError(kkt.bottomLeftCorner(m, n), Phiq_fd), 1e-6) << "Phi_q";
  EXPECT_LT(relError(kkt.topRightCorner(n, m), Phiq_fd.transpose()), 1e-6) << "Phi_q^T";
  sys.assembleKkt(a, lambda, {0.0, 0.0, 1.0, 1.0});
  EXPECT_LT(relError(MatX(sys.kkt()).topLeftCorner(n, n), C_fd), 1e-6) << "C";
  sys.assembleKkt(a, lambda, {1.0, 0.0, 0.0, 1.0});
  const MatX M = MatX(sys.kkt()).topLeftCorner(n, n);
  EXPECT_LT(relError(M, M.transpose()), 1e-14) << "M symmetric";

  if (m == 0) return;
  // Phi_t by differences in t at fixed q.
  const double ht = 1e-5;
  auto phiAt = [&](double tt, const VecX& qq) { sys.evaluate(tt, qq, v); return VecX(sys.phi()); };
  const VecX phit_fd = (phiAt(t + ht, q) - phiAt(t - ht, q)) / (2 * ht);
  sys.evaluate(t, q, v);
  EXPECT_LT(relError(sys.phiT(), phit_fd), 1e-6) << "Phi_t";
  // gamma: along q(s) = q + v s + a s^2 / 2, Phi_ddot = Phi_q a - gamma.
  const VecX gamma = sys.gamma();
  const double hs = 1e-4;
  auto phiPath = [&](double s) { return phiAt(t + s, VecX(q + v * s + 0.5 * a * s * s)); };
  const VecX phidd = (phiPath(hs) - 2 * phiPath(0) + phiPath(-hs)) / (hs * hs);
  EXPECT_LT(relError(Phiq_fd * a - gamma, phidd), 1e-5) << "gamma";
}

INSTANTIATE_TEST_SUITE_P(AllElements, SystemJacobians, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace flexmbd
