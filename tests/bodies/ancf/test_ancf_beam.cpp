// The fully parameterized ANCF beam (elastic line approach) against its own energy (finite
// differences), Euler-Bernoulli statics of a thin beam with nu = 0.3 (no Poisson locking),
// the elastica, and the cantilever frequencies.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bodies/ancf/beam_element.h"
#include "support/fixture.h"
#include "support/frequencies.h"

namespace flexmbd {
namespace {

// Steel bar, 0.01 m square, L = 1 m (L/h = 100), nu = 0.3: EI = 166.67 N m^2.
const double kEI = 2e11 * 1e-8 / 12;

std::string cantilever(int elements, const std::string& forces, const std::string& solver) {
  return R"J({"gravity": [0, 0, 0],
    "bodies": [{"name": "bar", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0], "up": [0, 0, 1],
      "section": {"shape": "rectangle", "width": 0.01, "height": 0.01},
      "material": {"density": 7800, "youngs_modulus": 2e11, "poisson_ratio": 0.3},
      "formulation": {"type": "ancf-beam", "elements": )J" + std::to_string(elements) + R"J(}}],
    "joints": [{"name": "clamp", "type": "fixed", "a": {"body": "bar", "s": 0}, "b": {"body": "ground"}}],
    "forces": [)J" + forces + R"J(],
    "sensors": [{"name": "tip", "type": "position", "at": {"body": "bar", "s": 1}}],
    "solver": )J" + solver + "}";
}

Vec3 staticTip(int elements, double load) {
  auto sim = test::build(cantilever(elements,
      R"J({"name": "p", "type": "point_force", "at": {"body": "bar", "s": 1}, "direction": [0, 0, -1], "value": )J" +
          std::to_string(load) + "}",
      R"J({"analysis": "static", "load_steps": 10})J"));
  std::vector<double> last;
  const RunResult r = sim->run([&](double, const std::vector<double>& v) { last = v; });
  EXPECT_EQ(r.status, "ok") << r.error;
  return Vec3(last[0], last[1], last[2]);
}

TEST(AncfBeam, ElasticForceIsMinusTheEnergyGradientAndTheTangentItsHessian) {
  // Reference: central differences of the element's own strain energy and force.
  BeamSection sec{2e7, 160, 170, 130, 6e6, 7e6};
  const BeamElement el(0.25, sec);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  Vec24 e;
  e << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.25, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  for (int i = 0; i < 24; ++i) e[i] += 0.05 * u(rng);
  const test::ElementDerivatives d = test::elementDerivatives(el, e);
  EXPECT_LT(test::relError(-d.Q, d.grad), 1e-6);
  EXPECT_LT(test::relError(d.K, d.hess), 1e-6);
  // Rigid motion stores no energy: a rotated, translated reference element.
  const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  Vec24 r;
  r << Vec3(1, 2, 3), R.col(0), R.col(1), R.col(2), Vec3(1, 2, 3) + 0.25 * R.col(0), R.col(0),
      R.col(1), R.col(2);
  EXPECT_NEAR(el.energy(r), 0.0, 1e-18);
}

TEST(AncfBeam, SystemJacobiansWithJointsForcesAndARigidBody) {
  auto sim = test::build(R"J({"bodies": [
      {"name": "b", "type": "beam", "from": [0, 0, 0], "to": [1, 0.2, 0], "up": [0, 0, 1],
       "section": {"shape": "rectangle", "width": 0.03, "height": 0.02},
       "material": {"density": 7800, "youngs_modulus": 1e8, "poisson_ratio": 0.3},
       "formulation": {"type": "ancf-beam", "elements": 2}},
      {"name": "box", "type": "rigid", "mass": 0.5, "inertia": [0.01, 0.02, 0.03], "position": [1.2, 0.2, 0]}],
    "joints": [{"name": "clamp", "type": "fixed", "a": {"body": "b", "s": 0}, "b": {"body": "ground"}},
               {"name": "weld", "type": "fixed", "a": {"body": "box"}, "b": {"body": "b", "s": 1}},
               {"name": "hinge", "type": "revolute", "axis": [0, 1, 1], "a": {"body": "b", "s": 0.5}, "b": {"body": "ground"}}],
    "forces": [{"name": "f", "type": "point_force", "at": {"body": "b", "s": 0.3}, "direction": [0, 1, 1], "value": "3*t"},
               {"name": "m", "type": "torque", "at": {"body": "b", "s": 0.8}, "axis": [0, 1, 0.2], "value": 2}]})J");
  test::checkSystemJacobians(sim->system(), 0.02);
}

TEST(AncfBeam, ThinBeamWithPoissonRatioBendsWithStiffnessEI) {
  // Reference: Euler-Bernoulli, tip deflection P L^3 / (3 EI) for a small tip load, L/h = 100,
  // nu = 0.3. A continuum element with linear cross-section and the full 3D law would give
  // EI (1 - nu) / ((1 + nu)(1 - 2 nu)) = 1.35 EI here (Poisson locking), and shear locking
  // stiffens coarse meshes further; the elastic line approach with nodal shear gives EI
  // already on 4 elements (cubic centreline: exact for a tip load; shear adds 1e-4 of it).
  const double P = 0.1, exact = P / (3 * kEI);
  for (int ne : {4, 16, 64}) EXPECT_NEAR(-staticTip(ne, P).z() / exact, 1.0, 1e-6) << ne;
}

TEST(AncfBeam, LargeDeflectionCantileverMatchesTheElastica) {
  // Reference: Mattiasson (1981), PL^2/EI = 2: tip at (1 - 0.16064, -0.49346) L; the mesh
  // converges from the soft side (32 elements: 3.5e-4 L, 64: 5.5e-5 L).
  const Vec3 tip = staticTip(64, 2 * kEI);
  EXPECT_NEAR(tip.x(), 1 - 0.16064, 1e-4);
  EXPECT_NEAR(tip.z(), -0.49346, 1e-4);
}

TEST(AncfBeam, PureEndMomentRollsItIntoACircle) {
  // Reference: M = 2 pi EI / L bends the cantilever into a full circle (tip back at the clamp),
  // M = pi EI / L into a half circle (tip at (0, 2 L / pi)). The element is slightly soft
  // under large rotation (the interpolated directors shorten inside an element, which lowers
  // r_xx . d); the gap converges as h^2 (32 elements: 1.4e-2 L, 64: 4.0e-3 L).
  auto sim = test::build(cantilever(64,
      R"J({"name": "m", "type": "torque", "at": {"body": "bar", "s": 1}, "axis": [0, -1, 0], "value": )J" +
          std::to_string(2 * M_PI * kEI) + "}",
      R"J({"analysis": "static", "load_steps": 20})J"));
  std::vector<double> last, half;
  int row = 0;
  const RunResult r = sim->run([&](double, const std::vector<double>& v) {
    last = v;
    if (++row == 10) half = v;
  });
  ASSERT_EQ(r.status, "ok") << r.error;
  EXPECT_LT(Vec3(last[0], last[1], last[2]).norm(), 6e-3);
  EXPECT_NEAR(half[0], 0.0, 2e-3);
  EXPECT_NEAR(half[2], 2 / M_PI, 2e-3);
}

TEST(AncfBeam, CantileverWithTipMassMatchesTheFrequencyEquation) {
  // Reference: 1 + cos(b) cosh(b) + mu b (cos(b) sinh(b) - sin(b) cosh(b)) = 0, b = beta L,
  // mu = tip mass / beam mass (Euler-Bernoulli); the tip mass is a rigid ball welded to the
  // tip, its rotary inertia negligible. Timoshenko effects are ~1e-4 at L/h = 100.
  const double m_beam = 7800 * 1e-4, mu = 0.5 / m_beam;
  auto g = [&](double b) {
    return 1 + std::cos(b) * std::cosh(b) + mu * b * (std::cos(b) * std::sinh(b) - std::sin(b) * std::cosh(b));
  };
  double lo = 0.1, hi = 1.875;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((g(lo) > 0) == (g(mid) > 0) ? lo : hi) = mid;
  }
  const double b1 = 0.5 * (lo + hi);
  auto sim = test::build(R"J({"gravity": [0, 0, 0],
    "bodies": [{"name": "bar", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0], "up": [0, 0, 1],
      "section": {"shape": "rectangle", "width": 0.01, "height": 0.01},
      "material": {"density": 7800, "youngs_modulus": 2e11, "poisson_ratio": 0.3},
      "formulation": {"type": "ancf-beam", "elements": 16}},
      {"name": "ball", "type": "rigid", "mass": 0.5, "inertia": [1e-9, 1e-9, 1e-9], "position": [1, 0, 0]}],
    "joints": [{"name": "clamp", "type": "fixed", "a": {"body": "bar", "s": 0}, "b": {"body": "ground"}},
               {"name": "weld", "type": "fixed", "a": {"body": "ball"}, "b": {"body": "bar", "s": 1}}]})J");
  const double w = test::naturalFrequencies(sim->system())[0];
  EXPECT_NEAR(w / (b1 * b1 * std::sqrt(kEI / (7800 * 1e-4))), 1.0, 3e-4);
}

TEST(AncfBeam, CantileverFrequenciesMatchEulerBernoulli) {
  // Reference: w_1 = 1.875104^2 sqrt(EI / (rho A L^4)) (Euler-Bernoulli). Rotary inertia and
  // shear (Timoshenko) lower it by ~1e-4 at L/h = 100; the mesh error raises it (16
  // elements: +5e-4, the same stiffening the static test shows at coarse meshes).
  auto sim = test::build(cantilever(32, "", "{}"));
  const double w1 = test::naturalFrequencies(sim->system())[0];
  const double ratio = w1 / (1.875104 * 1.875104 * std::sqrt(kEI / (7800 * 1e-4)));
  EXPECT_NEAR(ratio, 1.0, 2e-4);
}

}  // namespace
}  // namespace flexmbd
