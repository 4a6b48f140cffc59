// The ANCF cable against its own energy (finite differences), the Euler elastica, the
// Euler-Bernoulli cantilever frequencies (with and without a tip mass), a pure end moment
// rolling it into a circle, and a rigid body welded to its tip.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bodies/ancf/cable_element.h"
#include "support/fixture.h"
#include "support/frequencies.h"

namespace flexmbd {
namespace {

// Steel, 0.01 m square section, L = 1 m: EI = 2e11 * 1e-8 / 12 = 166.67 N m^2.
const double kE = 2e11, kA = 1e-4, kI = 1e-8 / 12, kRho = 7800, kEI = kE * kI;

std::string cantilever(int elements, const std::string& extra_forces, const std::string& solver,
                       const std::string& gravity = "[0, 0, 0]") {
  return R"J({"gravity": )J" + gravity + R"J(,
    "bodies": [{"name": "beam", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0], "up": [0, 0, 1],
      "section": {"shape": "rectangle", "width": 0.01, "height": 0.01},
      "material": {"density": 7800, "youngs_modulus": 2e11},
      "formulation": {"type": "ancf-cable", "elements": )J" + std::to_string(elements) + R"J(}}],
    "joints": [{"name": "clamp", "type": "fixed", "a": {"body": "beam", "s": 0}, "b": {"body": "ground"}}],
    "forces": [)J" + extra_forces + R"J(],
    "sensors": [{"name": "tip", "type": "position", "at": {"body": "beam", "s": 1}}],
    "solver": )J" + solver + "}";
}

TEST(AncfCable, ElasticForceIsMinusTheEnergyGradientAndTheTangentItsHessian) {
  // Reference: central differences of the element's own strain energy and force.
  const CableElement el(0.25, kE * kA, kEI);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  Vec12 e;
  e << 0, 0, 0, 1, 0, 0, 0.25, 0, 0, 1, 0, 0;
  for (int i = 0; i < 12; ++i) e[i] += 0.05 * u(rng);
  const test::ElementDerivatives d = test::elementDerivatives(el, e);
  EXPECT_LT(test::relError(-d.Q, d.grad), 1e-6);
  EXPECT_LT(test::relError(d.K, d.hess), 1e-6);
  EXPECT_LT(test::relError(d.K, d.K.transpose()), 1e-12);
  // A rigid rotation of the straight element stores no energy.
  Vec12 r;
  const Vec3 t = Vec3(1, 2, 2) / 3;
  r << Vec3::Zero(), t, 0.25 * t, t;
  EXPECT_NEAR(el.energy(r), 0.0, 1e-20);
}

TEST(AncfCable, SystemJacobiansWithJointsForcesAndARigidBody) {
  // Clamp, spherical to a rigid body, point force and torque on the cable: every coupling
  // term against finite differences (no damping: its q-derivative is left out by design).
  auto sim = test::build(R"J({"bodies": [
      {"name": "c", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0], "up": [0, 0, 1],
       "section": {"shape": "circle", "diameter": 0.02},
       "material": {"density": 7800, "youngs_modulus": 1e8}, "formulation": {"type": "ancf-cable", "elements": 3}},
      {"name": "box", "type": "rigid", "mass": 0.5, "inertia": [0.01, 0.02, 0.03], "position": [1.2, 0, 0]}],
    "joints": [{"name": "clamp", "type": "fixed", "a": {"body": "c", "s": 0}, "b": {"body": "ground"}},
               {"name": "weld", "type": "fixed", "a": {"body": "box"}, "b": {"body": "c", "s": 1}},
               {"name": "pin", "type": "spherical", "a": {"body": "c", "s": 0.5}, "b": {"body": "ground"}}],
    "forces": [{"name": "f", "type": "point_force", "at": {"body": "c", "s": 0.3}, "direction": [0, 1, 1], "value": "3*t"},
               {"name": "m", "type": "torque", "at": {"body": "c", "s": 0.8}, "axis": [0, 1, 0.2], "value": 2},
               {"name": "k", "type": "spring_damper", "a": {"body": "c", "s": 0.6}, "b": {"body": "box"}, "stiffness": 50, "damping": 2}]})J");
  test::checkSystemJacobians(sim->system(), 0.02);
}

// Euler elastica of a cantilever with a dead tip load P (reference: the exact ODE
// EI theta'' = -P cos(theta), theta(0) = 0, theta'(L) = 0, solved by shooting with RK4 on
// 20000 steps; Mattiasson (1981) tabulates the same solution: PL^2/EI = 2 gives tip
// deflection 0.49346 L and shortening 0.16064 L).
Vec3 elasticaTip(double load) {
  auto shoot = [&](double k0, Vec3& tip) {
    const int n = 20000;
    const double ds = 1.0 / n;
    double th = 0, k = k0, x = 0, z = 0;
    auto f = [&](double t, double) { return -load / kEI * std::cos(t); };
    for (int i = 0; i < n; ++i) {
      const double k1 = f(th, k), t1 = k;
      const double k2 = f(th + 0.5 * ds * t1, 0), t2 = k + 0.5 * ds * k1;
      const double k3 = f(th + 0.5 * ds * t2, 0), t3 = k + 0.5 * ds * k2;
      const double k4 = f(th + ds * t3, 0), t4 = k + ds * k3;
      const double thn = th + ds / 6 * (t1 + 2 * t2 + 2 * t3 + t4);
      x += ds / 2 * (std::cos(th) + std::cos(thn));
      z -= ds / 2 * (std::sin(th) + std::sin(thn));
      k += ds / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      th = thn;
    }
    tip = Vec3(x, 0, z);
    return k;  // theta'(L)
  };
  double lo = 0, hi = 20 * load / kEI;
  Vec3 tip;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    (shoot(mid, tip) > 0 ? hi : lo) = mid;
  }
  shoot(0.5 * (lo + hi), tip);
  return tip;
}

Vec3 cableTip(int elements, double load, const std::string& extra = "") {
  auto sim = test::build(cantilever(elements,
      R"J({"name": "p", "type": "point_force", "at": {"body": "beam", "s": 1}, "direction": [0, 0, -1], "value": )J" +
          std::to_string(load) + "}" + extra,
      R"J({"analysis": "static", "load_steps": 10})J"));
  std::vector<double> last;
  const RunResult r = sim->run([&](double, const std::vector<double>& v) { last = v; });
  EXPECT_EQ(r.status, "ok") << r.error;
  return Vec3(last[0], last[1], last[2]);
}

TEST(AncfCable, LargeDeflectionCantileverMatchesTheElasticaAndConverges) {
  for (double k : {1.0, 2.0, 5.0}) {
    const double P = k * kEI;  // L = 1
    const Vec3 ref = elasticaTip(P);
    double previous = 1e9;
    for (int ne : {2, 4, 8, 16}) {
      const double err = (cableTip(ne, P) - ref).norm();
      if (ne > 2) EXPECT_LT(err, previous) << "PL^2/EI = " << k << ", " << ne << " elements";
      previous = err;
      if (ne == 16) EXPECT_LT(err, 2e-4) << "PL^2/EI = " << k;
    }
  }
  // Mattiasson's table value, as a check of the reference itself.
  const Vec3 ref2 = elasticaTip(2 * kEI);
  EXPECT_NEAR(-ref2.z(), 0.49346, 5e-5);
  EXPECT_NEAR(1 - ref2.x(), 0.16064, 5e-5);
}

TEST(AncfCable, PureEndMomentRollsItIntoACircle) {
  // Reference: M = 2 pi EI / L bends the cantilever into a full circle: the tip returns to the
  // clamp (up to the axial strain, here ~1e-9).
  auto sim = test::build(cantilever(32,
      R"J({"name": "m", "type": "torque", "at": {"body": "beam", "s": 1}, "axis": [0, -1, 0], "value": )J" +
          std::to_string(2 * M_PI * kEI) + "}",
      R"J({"analysis": "static", "load_steps": 20})J"));
  std::vector<double> last, half;
  int row = 0;
  const RunResult r = sim->run([&](double, const std::vector<double>& v) {
    last = v;
    if (++row == 10) half = v;  // M = pi EI / L: a half circle, tip at (0, 0, 2 L / pi)
  });
  ASSERT_EQ(r.status, "ok") << r.error;
  EXPECT_LT(Vec3(last[0], last[1], last[2]).norm(), 2e-3);
  EXPECT_NEAR(half[0], 0.0, 1e-3);
  EXPECT_NEAR(half[2], 2 / M_PI, 1e-3);
}

TEST(AncfCable, CantileverFrequenciesMatchEulerBernoulli) {
  // Reference: w_i = (beta_i L)^2 sqrt(EI / (rho A L^4)), beta_1 L = 1.875104, beta_2 L = 4.694091.
  // Each bending mode appears twice (two transverse directions); the square section makes
  // them equal.
  const double scale = std::sqrt(kEI / (kRho * kA));
  auto sim = test::build(cantilever(16, "", "{}"));
  const auto w = test::naturalFrequencies(sim->system());
  ASSERT_GE(w.size(), 4u);
  EXPECT_NEAR(w[0] / (1.875104 * 1.875104 * scale), 1.0, 1e-4);
  EXPECT_NEAR(w[1] / (1.875104 * 1.875104 * scale), 1.0, 1e-4);
  EXPECT_NEAR(w[2] / (4.694091 * 4.694091 * scale), 1.0, 1e-3);
}

TEST(AncfCable, CantileverWithTipMassMatchesTheFrequencyEquation) {
  // Reference: 1 + cos(b) cosh(b) + mu b (cos(b) sinh(b) - sin(b) cosh(b)) = 0, b = beta L,
  // mu = tip mass / beam mass; the tip mass is a rigid ball welded to the tip (its rotary
  // inertia 1e-9 kg m^2 is negligible).
  const double m_beam = kRho * kA, mu = 0.5 / m_beam;
  auto g = [&](double b) {
    return 1 + std::cos(b) * std::cosh(b) + mu * b * (std::cos(b) * std::sinh(b) - std::sin(b) * std::cosh(b));
  };
  double lo = 0.1, hi = 1.875;  // the first root lies below the bare cantilever's
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((g(lo) > 0) == (g(mid) > 0) ? lo : hi) = mid;
  }
  const double b1 = 0.5 * (lo + hi);
  auto sim = test::build(R"J({"gravity": [0, 0, 0],
    "bodies": [{"name": "beam", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0], "up": [0, 0, 1],
      "section": {"shape": "rectangle", "width": 0.01, "height": 0.01},
      "material": {"density": 7800, "youngs_modulus": 2e11}, "formulation": {"type": "ancf-cable", "elements": 16}},
      {"name": "ball", "type": "rigid", "mass": 0.5, "inertia": [1e-9, 1e-9, 1e-9], "position": [1, 0, 0]}],
    "joints": [{"name": "clamp", "type": "fixed", "a": {"body": "beam", "s": 0}, "b": {"body": "ground"}},
               {"name": "weld", "type": "fixed", "a": {"body": "ball"}, "b": {"body": "beam", "s": 1}}]})J");
  const auto w = test::naturalFrequencies(sim->system());
  ASSERT_FALSE(w.empty());
  EXPECT_NEAR(w[0] / (b1 * b1 * std::sqrt(kEI / (kRho * kA))), 1.0, 1e-4);
}

TEST(AncfCable, RigidBodyWeldedToTheTipMovesWithIt) {
  // Reference: the weld's equations: no gap and the body's y and z axes stay normal to the
  // tip tangent (solver tolerance), through a large swing under gravity.
  auto sim = test::build(R"J({
    "bodies": [{"name": "beam", "type": "beam", "from": [0, 0, 0], "to": [0.5, 0, 0], "up": [0, 0, 1],
      "section": {"shape": "circle", "diameter": 0.002},
      "material": {"density": 7800, "youngs_modulus": 2e11}, "formulation": {"type": "ancf-cable", "elements": 6}},
      {"name": "ball", "type": "rigid", "mass": 0.05, "inertia": [1e-6, 1e-6, 1e-6], "position": [0.5, 0, 0]}],
    "joints": [{"name": "clamp", "type": "fixed", "a": {"body": "beam", "s": 0}, "b": {"body": "ground"}},
               {"name": "weld", "type": "fixed", "a": {"body": "ball"}, "b": {"body": "beam", "s": 1}}],
    "sensors": [{"name": "tip", "type": "position", "at": {"body": "beam", "s": 1}},
                {"name": "ball", "type": "position", "at": {"body": "ball"}},
                {"name": "c", "type": "constraint_violation"}],
    "solver": {"t_end": 0.5, "integrator": "hht", "step": 1e-3}})J");
  double gap = 0, drop = 0, viol = 0;
  const RunResult r = sim->run([&](double, const std::vector<double>& v) {
    gap = std::max(gap, (Vec3(v[0], v[1], v[2]) - Vec3(v[3], v[4], v[5])).norm());
    drop = std::min(drop, v[2]);
    viol = std::max(viol, v[6]);
  });
  ASSERT_EQ(r.status, "ok") << r.error;
  EXPECT_LT(drop, -0.1);  // it did bend a lot
  EXPECT_LT(gap, 1e-8);
  EXPECT_LT(viol, 1e-8);
}

TEST(AncfElements, MassProportionalDampingSlowsAFreeBodyExponentially) {
  // Reference: Rayleigh damping -(alpha M + beta K) v on a free, undeformed body moving
  // rigidly: K v = 0, so M v' = -alpha M v and v(t) = v0 exp(-alpha t), for every element.
  const std::string material =
      R"J("material": {"density": 7800, "youngs_modulus": 2e11, "poisson_ratio": 0.3,
                       "damping": {"mass_proportional": 2.0, "stiffness_proportional": 1e-4}})J";
  for (const std::string body : {
           R"J({"name": "b", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0], "up": [0, 0, 1],
                "section": {"shape": "circle", "diameter": 0.01}, "velocity": [0, 0, 1], )J" + material +
               R"J(, "formulation": {"type": "ancf-cable", "elements": 4}})J",
           R"J({"name": "b", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0], "up": [0, 0, 1],
                "section": {"shape": "circle", "diameter": 0.01}, "velocity": [0, 0, 1], )J" + material +
               R"J(, "formulation": {"type": "ancf-beam", "elements": 4}})J",
           R"J({"name": "b", "type": "plate", "origin": [0, 0, 0], "u": [0.2, 0, 0], "v": [0, 0.2, 0],
                "thickness": 0.002, "velocity": [0, 0, 1], )J" + material +
               R"J(, "formulation": {"type": "ancf-plate", "elements": [2, 2]}})J"}) {
    auto sim = test::build(R"J({"gravity": [0, 0, 0], "bodies": [)J" + body + R"J(],
      "sensors": [{"name": "v", "type": "velocity", "at": {"body": "b", )J" +
                           (body.find("plate") != std::string::npos ? std::string(R"J("uv": [0.5, 0.5])J")
                                                                   : std::string(R"J("s": 0.5)J")) +
                           R"J(}, "component": "z"}],
      "solver": {"t_end": 1.0, "integrator": "hht", "step": 1e-3}})J");
    std::vector<double> last;
    const RunResult r = sim->run([&](double, const std::vector<double>& v) { last = v; });
    ASSERT_EQ(r.status, "ok") << r.error;
    EXPECT_NEAR(last[0], std::exp(-2.0), 2e-4) << body.substr(0, 60);
  }
}

}  // namespace
}  // namespace flexmbd
