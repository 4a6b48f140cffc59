// The fully parameterized ANCF beam (elastic line approach) against its own energy (finite
// differences), Euler-Bernoulli statics of thin and short beams with nu = 0.3 (no Poisson
// locking, no shear deflection), the elastica and the circle of a pure end moment with their
// mesh convergence, and the cantilever frequencies.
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

std::string cantilever(int elements, const std::string& forces, const std::string& solver,
                       double h = 0.01) {
  const std::string side = std::to_string(h);
  return R"J({"gravity": [0, 0, 0],
    "bodies": [{"name": "bar", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0], "up": [0, 0, 1],
      "section": {"shape": "rectangle", "width": )J" + side + R"J(, "height": )J" + side + R"J(},
      "material": {"density": 7800, "youngs_modulus": 2e11, "poisson_ratio": 0.3},
      "formulation": {"type": "ancf-beam", "elements": )J" + std::to_string(elements) + R"J(}}],
    "joints": [{"name": "clamp", "type": "fixed", "a": {"body": "bar", "s": 0}, "b": {"body": "ground"}}],
    "forces": [)J" + forces + R"J(],
    "sensors": [{"name": "tip", "type": "position", "at": {"body": "bar", "s": 1}}],
    "solver": )J" + solver + "}";
}

Vec3 staticTip(int elements, double load, double h = 0.01) {
  auto sim = test::build(cantilever(elements,
      R"J({"name": "p", "type": "point_force", "at": {"body": "bar", "s": 1}, "direction": [0, 0, -1], "value": )J" +
          std::to_string(load) + "}",
      R"J({"analysis": "static", "load_steps": 10})J", h));
  std::vector<double> last;
  const RunResult r = sim->run([&](double, const std::vector<double>& v) { last = v; });
  EXPECT_EQ(r.status, "ok") << r.error;
  return Vec3(last[0], last[1], last[2]);
}

// Tip positions of the cantilever under the end moment M = 2 pi EI / L (20 load steps): at
// the full moment and at half of it.
void circleTips(int elements, Vec3& full, Vec3& half) {
  auto sim = test::build(cantilever(elements,
      R"J({"name": "m", "type": "torque", "at": {"body": "bar", "s": 1}, "axis": [0, -1, 0], "value": )J" +
          std::to_string(2 * M_PI * kEI) + "}",
      R"J({"analysis": "static", "load_steps": 20})J"));
  int row = 0;
  const RunResult r = sim->run([&](double, const std::vector<double>& v) {
    (++row == 10 ? half : full) = Vec3(v[0], v[1], v[2]);
  });
  ASSERT_EQ(r.status, "ok") << r.error;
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
  // Strongly bent and stretched: nodal frames 1.2 rad apart about y after 0.5 rad about x
  // (both curvatures; the interpolated directors shrink to |d| = 0.83 mid-element).
  const Mat3 R1 = Eigen::AngleAxisd(0.5, Vec3::UnitX()).toRotationMatrix();
  const Mat3 R2 = R1 * Eigen::AngleAxisd(1.2, Vec3::UnitY()).toRotationMatrix();
  Vec24 b;
  b << Vec3::Zero(), 1.1 * R1.col(0), R1.col(1), R1.col(2), Vec3(0.22, 0.03, -0.12),
      0.9 * R2.col(0), R2.col(1), R2.col(2);
  for (int i = 0; i < 24; ++i) b[i] += 0.02 * u(rng);
  const test::ElementDerivatives db = test::elementDerivatives(el, b);
  EXPECT_LT(test::relError(-db.Q, db.grad), 1e-6);
  EXPECT_LT(test::relError(db.K, db.hess), 1e-6);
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

TEST(AncfBeam, ShortCantileverBendsAsEulerBernoulliWithoutShear) {
  // Reference: Euler-Bernoulli, tip deflection P L^3 / (3 EI) for a small tip load, at
  // L/h = 2, 5, 10 (nu = 0.3). The beam has no shear deflection (beam_element.h): Timoshenko
  // would add P L / (k G A), k = 5/6, i.e. 3 EI / (k G A L^2) = 19.5 %, 3.1 %, 0.78 % of it.
  for (double ratio : {2.0, 5.0, 10.0}) {
    const double h = 1 / ratio, EI = 2e11 * h * h * h * h / 12, P = 1e-6 * EI;
    const double eb = P / (3 * EI), shear = P / (5.0 / 6 * 2e11 / 2.6 * h * h);
    for (int ne : {1, 4}) {
      const double tip = -staticTip(ne, P, h).z();
      EXPECT_NEAR(tip / eb, 1.0, 1e-6) << ratio << " " << ne;
      EXPECT_NEAR(tip / (eb + shear), 1 / (1 + shear / eb), 1e-6) << ratio << " " << ne;
    }
  }
}

TEST(AncfBeam, LargeDeflectionCantileverMatchesTheElastica) {
  // Reference: Mattiasson (1981), PL^2/EI = 2: tip at (1 - 0.16064, -0.49346) L, given to
  // 5e-6; the beam is extensible (axial strain up to P / EA = 1.7e-5). 16 elements are within
  // (5.0e-6, 5.6e-7) L, 32 within (2.9e-6, 4.8e-6) L.
  for (int ne : {16, 32}) {
    const Vec3 tip = staticTip(ne, 2 * kEI);
    EXPECT_NEAR(tip.x(), 1 - 0.16064, 1e-5) << ne;
    EXPECT_NEAR(tip.z(), -0.49346, 1e-5) << ne;
  }
}

TEST(AncfBeam, LargeDeflectionConvergesAtTheElementsRate) {
  // Reference: the same elastica (PL^2/EI = 2) on 128 elements. Measured tip errors at 4, 8,
  // 16, 32 elements: 4.2e-3, 2.3e-4, 4.8e-6, 8.6e-8 L, observed orders 4.2, 5.6, 5.8 (the
  // cubic Hermite centreline; nodal values superconverge). Before the curvature was taken on
  // unit directors: 8.1e-3, 2.8e-3, 7.7e-4, 2.1e-4 L against Mattiasson, order 1.9.
  const Vec3 ref = staticTip(128, 2 * kEI);
  double last = 0;
  for (int ne : {4, 8, 16, 32}) {
    const double err = (staticTip(ne, 2 * kEI) - ref).norm();
    if (ne > 4) EXPECT_GT(std::log2(last / err), 3.8) << ne;
    last = err;
  }
  EXPECT_LT(last, 2e-7);
}

TEST(AncfBeam, PureEndMomentRollsItIntoACircle) {
  // Reference: M = 2 pi EI / L bends the cantilever into a full circle (tip back at the clamp),
  // M = pi EI / L into a half circle (tip at (0, 2 L / pi)). Measured gap of the full circle
  // at 4, 8, 16, 32 elements: 7.1e-2, 9.1e-4, 1.8e-5, 2.5e-5 L (orders 6.3, 5.7; from 16
  // elements on a floor of ~2e-5 L that shrinks as 1/EA, 3.6e-6 L with 100 EA: the model's
  // axial compliance, not the mesh). Before the curvature was taken on unit directors:
  // 2.0e-1, (no static solution), 5.6e-2, 1.4e-2 L.
  Vec3 full, half;
  circleTips(8, full, half);
  EXPECT_LT(full.norm(), 2e-3);
  for (int ne : {16, 32}) {
    circleTips(ne, full, half);
    EXPECT_LT(full.norm(), 1e-4) << ne;
    EXPECT_NEAR(half.x(), 0.0, 1e-4) << ne;
    EXPECT_NEAR(half.z(), 2 / M_PI, 1e-4) << ne;
  }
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
  // Reference: w_1 = 1.875104^2 sqrt(EI / (rho A L^4)) (Euler-Bernoulli, as the beam). Its
  // rotary inertia lowers it by ~1e-5 at L/h = 100 (1/2 (beta_1 r)^2, r^2 = I / A; Timoshenko
  // shear, not in the model, would take ~5e-5 more); the mesh error raises it.
  auto sim = test::build(cantilever(32, "", "{}"));
  const double w1 = test::naturalFrequencies(sim->system())[0];
  const double ratio = w1 / (1.875104 * 1.875104 * std::sqrt(kEI / (7800 * 1e-4)));
  EXPECT_NEAR(ratio, 1.0, 2e-4);
}

}  // namespace
}  // namespace flexmbd
