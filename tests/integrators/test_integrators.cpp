// Properties every registered integrator must have, checked against exact references:
//  - large-amplitude pendulum period = complete elliptic integral formula;
//  - a conservative double pendulum keeps its energy and its constraints;
//  - a free asymmetric body keeps its angular momentum, energy and Euler-parameter norm;
//  - generalized-alpha damps out a mode the step does not resolve and keeps one it resolves
//    (numerical damping rho < 1 at infinity, second order; Arnold & Bruls 2007).
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <sstream>

#include "integrators/integrator.h"
#include "math/euler.h"
#include "support/fixture.h"
#include "support/names.h"

namespace flexmbd {
namespace {

using test::build;

struct Rows {
  std::vector<double> t;
  std::vector<std::vector<double>> v;
};

Rows runModel(const std::string& json, RunResult* result = nullptr) {
  auto sim = build(json);
  Rows rows;
  const RunResult r = sim->run([&](double t, const std::vector<double>& v) {
    rows.t.push_back(t);
    rows.v.push_back(v);
  });
  EXPECT_EQ(r.status, "ok") << r.error;
  if (result) *result = r;
  return rows;
}

using test::ellipticK;

std::string pendulum(const std::string& integrator, double theta0) {
  // Ball 1 m from a revolute about y, released at rest theta0 from the downward vertical.
  const double x = std::sin(theta0), z = -std::cos(theta0);
  return R"({
    "bodies": [{"name": "ball", "type": "rigid", "mass": 1.0, "inertia": [0.001, 0.001, 0.001],
                "position": [)" + std::to_string(x) + ", 0, " + std::to_string(z) + R"(]}],
    "joints": [{"name": "pivot", "type": "revolute", "axis": [0, 1, 0],
                "a": {"body": "ball", "point": [)" + std::to_string(-x) + ", 0, " +
         std::to_string(-z) + R"(]}, "b": {"body": "ground"}}],
    "sensors": [{"name": "p", "type": "position", "at": {"body": "ball"}, "component": "x"}],
    "solver": {"t_end": 6.0, "integrator": ")" + integrator + R"(", "step": 1e-3, "alpha": -0.05}
  })";
}

class EveryIntegrator : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryIntegrator, LargeAmplitudePendulumPeriodMatchesEllipticIntegral) {
  // Reference: T = 4 sqrt(I_O / (m g L)) K(sin(theta0 / 2)), I_O = I_cm + m L^2 (exact).
  const double theta0 = 2.5;  // rad, about 143 degrees
  const Rows rows = runModel(pendulum(GetParam(), theta0));
  const double T_exact = 4 * std::sqrt(1.001 / 9.81) * ellipticK(std::sin(theta0 / 2));
  // Times where x crosses zero going negative (linear interpolation between samples).
  std::vector<double> crossings;
  for (size_t i = 1; i < rows.t.size(); ++i) {
    const double x0 = rows.v[i - 1][0], x1 = rows.v[i][0];
    if (x0 > 0 && x1 <= 0) crossings.push_back(rows.t[i - 1] + (rows.t[i] - rows.t[i - 1]) * x0 / (x0 - x1));
  }
  ASSERT_GE(crossings.size(), 2u);
  const double T = crossings[1] - crossings[0];
  EXPECT_NEAR(T / T_exact, 1.0, 2e-4) << "T = " << T << ", exact " << T_exact;
}

TEST_P(EveryIntegrator, DoublePendulumConservesEnergyAndConstraints) {
  // Reference: exact conservation (no damping, no external work). HHT's numerical damping
  // (alpha = -0.05) removes energy at a rate ~ -alpha omega^2 h / 2: bounded here by 1 %;
  // alpha = 0 is not used since the undamped index-3 scheme leaves the multipliers unstable.
  std::string json = test::readModel("double-pendulum.json");
  spec::Model m;
  ASSERT_TRUE(io::applyOverrides(json, {{"solver.integrator", "\"" + GetParam() + "\""},
                                        {"solver.alpha", "-0.05"},
                                        {"solver.t_end", "5"},
                                        {"solver.step", "1e-3"}})
                  .empty());
  const Rows rows = runModel(json);
  // Columns: tip.x,y,z, e.kinetic, e.potential, e.strain, e.total, c.position, c.velocity.
  double e_max = 0, k_max = 0, c_pos = 0, c_vel = 0;
  const double e0 = rows.v[0][6];
  for (const auto& r : rows.v) {
    e_max = std::max(e_max, std::abs(r[6] - e0));
    k_max = std::max(k_max, r[3]);
    c_pos = std::max(c_pos, r[7]);
    c_vel = std::max(c_vel, r[8]);
  }
  EXPECT_GT(k_max, 10.0);  // it did swing (about 19 J of potential energy released)
  // The explicit integrators (order 4 and 5, no numerical damping) keep the invariants to
  // their truncation error; the implicit ones lose energy to alpha's damping.
  const bool dissipative = integratorTraits(GetParam())->implicit;
  EXPECT_LT(e_max / k_max, dissipative ? 1e-2 : 1e-5);
  EXPECT_LT(c_pos, 1e-7);
  EXPECT_LT(c_vel, dissipative ? 1e-3 : 1e-7);
}

TEST_P(EveryIntegrator, FreeSpinningBodyConservesAngularMomentum) {
  // Reference: torque-free rigid body: world angular momentum and kinetic energy are exact
  // invariants; spin mostly about the major axis with a wobble. The implicit integrators
  // (alpha = -0.05) damp them slowly; ABM and RK45 keep them to their truncation error.
  const std::string json = R"({
    "gravity": [0, 0, 0],
    "bodies": [{"name": "top", "type": "rigid", "mass": 2.0, "inertia": [0.1, 0.2, 0.3],
                "orientation": [0.9, 0.1, -0.3, 0.3], "angular_velocity": [0.5, -1.0, 8.0]}],
    "sensors": [{"name": "q", "type": "orientation", "body": "top"},
                {"name": "e", "type": "energy", "component": "kinetic"}],
    "solver": {"t_end": 4.0, "integrator": ")" + GetParam() + R"(", "step": 5e-4, "alpha": -0.05}
  })";
  auto sim = build(json);
  std::vector<Vec3> H;
  std::vector<double> norm, energy;
  const Mat3 J = Vec3(0.1, 0.2, 0.3).asDiagonal();
  sim->run([&](double, const std::vector<double>& v) {
    const State& s = sim->state();
    const Eigen::Vector4d p = s.q.segment<4>(3), pd = s.v.segment<4>(3);
    const Vec3 omega_B = 2 * euler::G(p) * pd;
    H.push_back(euler::A(p) * (J * omega_B));
    norm.push_back(Eigen::Vector4d(v[0], v[1], v[2], v[3]).norm());
    energy.push_back(v[4]);
  });
  double dH = 0, dn = 0, de = 0;
  for (size_t i = 0; i < H.size(); ++i) {
    dH = std::max(dH, (H[i] - H[0]).norm() / H[0].norm());
    dn = std::max(dn, std::abs(norm[i] - 1));
    de = std::max(de, std::abs(energy[i] - energy[0]) / energy[0]);
  }
  const bool dissipative = integratorTraits(GetParam())->implicit;
  EXPECT_LT(dH, dissipative ? 1e-2 : 1e-6);
  EXPECT_LT(de, dissipative ? 1e-2 : 1e-6);
  EXPECT_LT(dn, 1e-8);
}

TEST(Rk45, AdaptiveStepsMeetTheToleranceWithFewerSteps) {
  // The large-amplitude pendulum (theta0 = 2.5 rad): position x against its value one exact
  // period T = 4 sqrt(I_O / (m g L)) K(sin(theta0/2)) later (x(T) = x(0); I_O = 1.001 kg m^2).
  // Tighter rtol, smaller error.
  const double theta0 = 2.5, T = 4 * std::sqrt(1.001 / 9.81) * ellipticK(std::sin(theta0 / 2));
  double errors[2];
  long counts[2];
  const char* rtols[2] = {"1e-5", "1e-9"};
  const auto exact = [](double x) {
    std::ostringstream o;
    o << std::setprecision(17) << x;
    return o.str();
  };
  for (int k = 0; k < 2; ++k) {
    std::string json = pendulum("rk45", theta0);
    json.replace(json.find("\"step\": 1e-3"), 12,
                 "\"step\": 1e-3, \"rtol\": " + std::string(rtols[k]) + ", \"output_step\": " +
                     exact(T / 4));
    json.replace(json.find("\"t_end\": 6.0"), 12, "\"t_end\": " + exact(T));
    RunResult r;
    const Rows rows = runModel(json, &r);
    errors[k] = std::abs(rows.v.back()[0] - rows.v.front()[0]);
    counts[k] = r.stats.steps;
  }
  EXPECT_LT(errors[0], 1e-3);
  EXPECT_LT(errors[1], 1e-6);
  EXPECT_LT(errors[1], errors[0] / 10);
  // The fixed-step runs take T / 1e-3 = 3900 steps; the adaptive ones far fewer at 1e-5.
  EXPECT_LT(counts[0], 1000) << counts[0];
  EXPECT_GT(counts[1], counts[0]);
}

// A 1 kg mass on a 100 m spring (no gravity) anchored at x = -99 m, displaced 1 cm along it:
// a linear oscillator x(t) - 1 = 1e-2 cos(omega t), omega = sqrt(k) (the spring's turning is
// negligible along its axis).
std::string oscillator(double stiffness, double step, double t_end, const std::string& rho = "") {
  return R"({"gravity": [0, 0, 0],
    "bodies": [{"name": "m", "type": "rigid", "mass": 1.0, "inertia": [0.01, 0.01, 0.01],
                "position": [1.01, 0, 0]}],
    "forces": [{"name": "s", "type": "spring_damper", "a": {"body": "m"},
                "b": {"body": "ground", "point": [-99, 0, 0]},
                "stiffness": )" + std::to_string(stiffness) + R"(, "free_length": 100.0}],
    "sensors": [{"name": "p", "type": "position", "at": {"body": "m"}, "component": "x"}],
    "solver": {"t_end": )" + std::to_string(t_end) + R"(, "integrator": "generalized-alpha",
               "step": )" + std::to_string(step) + R"(, "alpha": -0.1)" +
         (rho.empty() ? "" : ", \"rho_infinity\": " + rho) + "}}";
}

TEST(GeneralizedAlpha, DampsAnUnresolvedModeAndKeepsAResolvedOne) {
  // omega h = 1e5 * 1e-3 = 100: far beyond what the step resolves. With rho = 0.818 < 1 the
  // mode dies out: after 60 steps below 1e-3 of its 1 cm (measured 2e-5). The trapezoidal rule
  // (rho = 1) would keep all of it.
  const Rows stiff = runModel(oscillator(1e10, 1e-3, 0.06));
  double late = 0;
  for (std::size_t i = stiff.t.size() - 5; i < stiff.t.size(); ++i)
    late = std::max(late, std::abs(stiff.v[i][0] - 1.0));
  EXPECT_LT(late, 1e-5);
  // omega h = 10 * 1e-3 = 0.01: resolved; over 5 periods the phase error is about
  // omega t (omega h)^2 / 12 = 2.6e-4 rad, and the amplitude is kept: x - 1 = 1e-2 cos(10 t)
  // to 1e-5.
  const double period = 2 * M_PI / 10;
  const Rows soft = runModel(oscillator(100, 1e-3, 5 * period));
  for (std::size_t i = 0; i < soft.t.size(); i += 50)
    EXPECT_NEAR(soft.v[i][0] - 1.0, 1e-2 * std::cos(10 * soft.t[i]), 1e-5) << soft.t[i];
}

TEST(GeneralizedAlpha, RhoInfinitySetsTheNumericalDamping) {
  // The same unresolved mode (omega h = 100) after 60 steps: rho = 1 is the trapezoidal rule
  // (no numerical damping: the 1 cm stays, to its second-order amplitude error), rho = 0
  // annihilates it faster than the default 0.818.
  auto late = [](const std::string& rho) {
    const Rows rows = runModel(oscillator(1e10, 1e-3, 0.06, rho));
    double m = 0;
    for (std::size_t i = rows.t.size() - 5; i < rows.t.size(); ++i)
      m = std::max(m, std::abs(rows.v[i][0] - 1.0));
    return m;
  };
  EXPECT_GT(late("1"), 0.5e-2);
  EXPECT_LT(late("0"), late("0.818") / 10);
}

INSTANTIATE_TEST_SUITE_P(Registered, EveryIntegrator, ::testing::ValuesIn(registeredIntegrators()),
                         [](const auto& info) { return test::testName(info.param); });

}  // namespace
}  // namespace flexmbd
