// The 4-node ANCF plate against exact interpolation of rigid and quadratic fields, its own
// energy (finite differences), the generic strain kernel written with the same strains, and
// Kirchhoff plate theory for a simply supported square plate (first natural frequency and
// centre deflection under its own weight).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "bodies/ancf/adini.h"
#include "bodies/ancf/plate_element.h"
#include "bodies/ancf/strain_kernel.h"
#include "math/gauss_legendre.h"
#include "support/fixture.h"
#include "support/frequencies.h"

namespace flexmbd {
namespace {

// Nodal vectors of a field r(x, y) on an element of sides 2a x 2b centred at the origin.
template <class F, class Fx, class Fy>
Vec48 nodal(double a, double b, F r, Fx rx, Fy ry, const Vec3& d) {
  Vec48 e;
  for (int c = 0; c < 4; ++c) {
    const double x = a * adini::cornerXi(c), y = b * adini::cornerEta(c);
    e.segment<3>(12 * c) = r(x, y);
    e.segment<3>(12 * c + 3) = rx(x, y);
    e.segment<3>(12 * c + 6) = ry(x, y);
    e.segment<3>(12 * c + 9) = d;
  }
  return e;
}

Vec3 interpolate(const Vec48& e, const adini::Derivs w[16], double adini::Derivs::*part) {
  Vec3 v = Vec3::Zero();
  for (int k = 0; k < 16; ++k) v += w[k].*part * e.segment<3>(3 * k);
  return v;
}

TEST(AncfPlate, AdiniInterpolationIsExactForRigidAndCubicFields) {
  // Reference: the Adini rectangle contains the complete cubic; a rigidly placed plane and
  // w = x^3 - 2 x y^2 + y^2 are reproduced with their derivatives.
  const double a = 0.3, b = 0.2;
  const Mat3 R = Eigen::AngleAxisd(0.4, Vec3(1, -1, 2).normalized()).toRotationMatrix();
  const Vec3 o(0.1, 0.2, 0.3);
  const Vec48 plane = nodal(
      a, b, [&](double x, double y) { return Vec3(o + x * R.col(0) + y * R.col(1)); },
      [&](double, double) { return Vec3(R.col(0)); }, [&](double, double) { return Vec3(R.col(1)); },
      R.col(2));
  auto w3 = [](double x, double y) { return Vec3(x, y, x * x * x - 2 * x * y * y + y * y); };
  const Vec48 cubic = nodal(
      a, b, w3, [](double x, double y) { return Vec3(1, 0, 3 * x * x - 2 * y * y); },
      [](double x, double y) { return Vec3(0, 1, -4 * x * y + 2 * y); }, Vec3::UnitZ());
  for (double xi : {-0.7, 0.1, 0.6})
    for (double eta : {-0.4, 0.3, 0.9}) {
      adini::Derivs w[16];
      adini::midSurface(xi, eta, a, b, w);
      const double x = a * xi, y = b * eta;
      EXPECT_LT((interpolate(plane, w, &adini::Derivs::v) - (o + x * R.col(0) + y * R.col(1))).norm(), 1e-14);
      EXPECT_LT((interpolate(plane, w, &adini::Derivs::x) - R.col(0)).norm(), 1e-13);
      EXPECT_LT(interpolate(plane, w, &adini::Derivs::xy).norm(), 1e-12);
      EXPECT_NEAR(interpolate(cubic, w, &adini::Derivs::v).z(), w3(x, y).z(), 1e-14);
      EXPECT_NEAR(interpolate(cubic, w, &adini::Derivs::xx).z(), 6 * x, 1e-12);
      EXPECT_NEAR(interpolate(cubic, w, &adini::Derivs::yy).z(), -4 * x + 2, 1e-12);
      EXPECT_NEAR(interpolate(cubic, w, &adini::Derivs::xy).z(), -4 * y, 1e-12);
    }
}

TEST(AncfPlate, ElasticForceIsMinusTheEnergyGradientAndTheTangentItsHessian) {
  const PlateElement el(0.2, 0.3, 0.01, 2e9, 0.3);
  const Vec48 flat = nodal(
      0.1, 0.15, [](double x, double y) { return Vec3(x, y, 0); },
      [](double, double) { return Vec3(1, 0, 0); }, [](double, double) { return Vec3(0, 1, 0); },
      Vec3::UnitZ());
  EXPECT_NEAR(el.energy(flat), 0.0, 1e-20);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  Vec48 e = flat;
  for (int i = 0; i < 48; ++i) e[i] += 0.03 * u(rng);
  const test::ElementDerivatives d = test::elementDerivatives(el, e);
  EXPECT_LT(test::relError(-d.Q, d.grad), 1e-6);
  EXPECT_LT(test::relError(d.K, d.hess), 1e-6);
}

// The plate's strains as terms of the generic kernel (strain_kernel.h): 3 x 3 Gauss points
// with (E_xx + E_yy), (E_xx - E_yy), 2 E_xy, (k_xx + k_yy), (k_xx - k_yy), k_xy, and at each
// corner r_x.d, r_y.d and (d.d - 1) / 2, with the weights of plate_element.h.
StrainKernel<16> genericPlate(double dx, double dy, double t, double E, double nu) {
  using Term = StrainKernel<16>::Term;
  StrainKernel<16> k;
  const double a = dx / 2, b = dy / 2, G = E / (2 * (1 + nu));
  const double C = E * t / (1 - nu * nu), D = E * t * t * t / (12 * (1 - nu * nu));
  auto dot = [](const double* u, const double* v, double w, double s0) {
    Term term;
    for (int n = 0; n < 16; ++n) term.a[0][n] = u[n], term.b[0][n] = v[n];
    term.weight = w, term.s0 = s0;
    return term;
  };
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double xi = gauss::kPoints[3][i], eta = gauss::kPoints[3][j];
      adini::Derivs w[16];
      adini::midSurface(xi, eta, a, b, w);
      double x[16], y[16], hx[16], hy[16], pp[16], pm[16], xy[16], d[16] = {};
      for (int n = 0; n < 16; ++n) {
        x[n] = w[n].x, y[n] = w[n].y, hx[n] = 0.5 * w[n].x, hy[n] = 0.5 * w[n].y;
        pp[n] = w[n].xx + w[n].yy, pm[n] = w[n].xx - w[n].yy, xy[n] = w[n].xy;
      }
      for (int c = 0; c < 4; ++c) d[4 * c + 3] = adini::bilinear(c, xi, eta);
      const double dA = gauss::kWeights[3][i] * gauss::kWeights[3][j] * a * b;
      // (r_x.r_x +- r_y.r_y) / 2 as two products each.
      Term sum = dot(hx, x, dA * C * (1 + nu) / 2, -1.0), diff = dot(hx, x, dA * C * (1 - nu) / 2, 0.0);
      sum.products = diff.products = 2;
      for (int n = 0; n < 16; ++n) sum.a[1][n] = hy[n], diff.a[1][n] = -hy[n], sum.b[1][n] = diff.b[1][n] = y[n];
      k.add(sum);
      k.add(diff);
      k.add(dot(x, y, dA * G * t, 0.0));
      k.add(dot(pp, d, dA * D * (1 + nu) / 2, 0.0));
      k.add(dot(pm, d, dA * D * (1 - nu) / 2, 0.0));
      k.add(dot(xy, d, dA * 2 * (1 - nu) * D, 0.0));
    }
  for (int c = 0; c < 4; ++c) {
    adini::Derivs w[16];
    adini::midSurface(adini::cornerXi(c), adini::cornerEta(c), a, b, w);
    double x[16], y[16], d[16] = {}, hd[16] = {};
    for (int n = 0; n < 16; ++n) x[n] = w[n].x, y[n] = w[n].y;
    d[4 * c + 3] = 1.0, hd[4 * c + 3] = 0.5;
    k.add(dot(x, d, a * b * 5.0 / 6.0 * G * t, 0.0));
    k.add(dot(y, d, a * b * 5.0 / 6.0 * G * t, 0.0));
    k.add(dot(hd, d, a * b * E * t, -0.5));
  }
  return k;
}

// A strongly bent and twisted element: the flat element plus a quadratic bend and twist of
// its nodal fields and a random perturbation of every coordinate.
Vec48 bentElement(double a, double b, std::mt19937& rng, double amplitude) {
  std::uniform_real_distribution<double> u(-1, 1);
  Vec48 e = nodal(
      a, b, [](double x, double y) { return Vec3(x, y, 0.5 * x * x - 0.3 * x * y); },
      [](double x, double y) { return Vec3(1, 0, x - 0.3 * y); },
      [](double x, double) { return Vec3(0, 1, -0.3 * x); }, Vec3::UnitZ());
  for (int i = 0; i < 48; ++i) e[i] += amplitude * u(rng);
  return e;
}

TEST(AncfPlate, ForceAndTangentMatchTheGenericStrainKernelWithTheSameStrains) {
  // Reference: the same strains through the generic kernel (strain_kernel.h), which builds
  // the tangent term by term from ds/dn and s d2s/dn2 (the element's implementation before
  // issue 18); agreement to round-off, with K added to and scaled by c.
  std::mt19937 rng(7);
  for (int trial = 0; trial < 4; ++trial) {
    const double dx = trial % 2 ? 0.075 : 0.2, dy = trial % 2 ? 0.05 : 0.3;
    const double t = trial % 2 ? 0.001 : 0.01, E = trial % 2 ? 2e11 : 2e9, nu = trial % 2 ? 0.25 : 0.3;
    const PlateElement el(dx, dy, t, E, nu);
    const StrainKernel<16> ref = genericPlate(dx, dy, t, E, nu);
    const Vec48 e = bentElement(dx / 2, dy / 2, rng, 0.02 * (trial + 1));
    const Mat48 K0 = Mat48::Identity();
    Vec48 Q = Vec48::Ones(), Qr = Vec48::Ones();
    Mat48 K = K0, Kr = K0;
    el.addForce(e, Q, &K, 0.7);
    ref.addForce(e, Qr, &Kr, 0.7);
    EXPECT_NEAR(el.energy(e) / ref.energy(e), 1.0, 1e-13);
    EXPECT_LT(test::relError(Q - Vec48::Ones(), Qr - Vec48::Ones()), 1e-13);
    EXPECT_LT(test::relError(K - K0, Kr - K0), 1e-13);
    EXPECT_EQ((K - K.transpose()).norm(), 0.0);
  }
}

TEST(AncfPlate, TangentIsTheForceDerivativeOnStronglyBentElements) {
  // Reference: central differences of the element's own energy and force.
  std::mt19937 rng(11);
  const PlateElement el(0.075, 0.05, 0.001, 2e11, 0.25);
  for (int trial = 0; trial < 3; ++trial) {
    const Vec48 e = bentElement(0.0375, 0.025, rng, 0.01 * (trial + 1));
    const test::ElementDerivatives d = test::elementDerivatives(el, e);
    EXPECT_LT(test::relError(-d.Q, d.grad), 1e-6);
    EXPECT_LT(test::relError(d.K, d.hess), 1e-6);
  }
}

// A 1 m steel square plate, 10 mm thick, n x n elements, pinned (spherical) at every
// boundary node: simply supported in Kirchhoff's sense.
std::string supportedPlate(int n, const std::string& solver, const std::string& gravity) {
  std::ostringstream j;
  j << R"J({"gravity": )J" << gravity << R"J(, "bodies": [{"name": "sheet", "type": "plate",
      "origin": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0], "thickness": 0.01,
      "material": {"density": 7800, "youngs_modulus": 2e11, "poisson_ratio": 0.3},
      "formulation": {"type": "ancf-plate", "elements": [)J" << n << ", " << n << R"J(]}}], "joints": [)J";
  int k = 0;
  for (int i = 0; i <= n; ++i)
    for (int jj = 0; jj <= n; ++jj) {
      if (i != 0 && i != n && jj != 0 && jj != n) continue;
      j << (k ? "," : "") << R"J({"name": "pin)J" << k++ << R"J(", "type": "spherical", "a": {"body": "sheet", "uv": [)J"
        << static_cast<double>(i) / n << ", " << static_cast<double>(jj) / n << R"J(]}, "b": {"body": "ground"}})J";
    }
  j << R"J(], "sensors": [{"name": "c", "type": "position", "at": {"body": "sheet", "uv": [0.5, 0.5]}, "component": "z"}],
    "solver": )J" << solver << "}";
  return j.str();
}

const double kD = 2e11 * 1e-6 / (12 * (1 - 0.09)), kRhoT = 7800 * 0.01;

TEST(AncfPlate, SimplySupportedSquarePlateFirstFrequencyMatchesKirchhoff) {
  // Reference: Kirchhoff, w_11 = pi^2 (1/a^2 + 1/b^2) sqrt(D / (rho t)) = 302.5 rad/s.
  auto sim = test::build(supportedPlate(8, "{}", "[0, 0, 0]"));
  const std::vector<double> w = test::naturalFrequencies(sim->system(), 0.0);
  const double w11 = 2 * M_PI * M_PI * std::sqrt(kD / kRhoT);
  ASSERT_FALSE(w.empty());
  EXPECT_NEAR(w[0] / w11, 1.0, 1e-2);
}

TEST(AncfPlate, SimplySupportedSquarePlateSagsAsKirchhoffSays) {
  // Reference: Timoshenko & Woinowsky-Krieger, uniform load q on a simply supported square:
  // w_centre = 0.00406 q a^4 / D (nu = 0.3), q = rho t g. The supports are pins at the
  // boundary nodes, so the (non-conforming) edges sag a little between them: 8 x 8 elements
  // come out 1.7 % soft, 16 x 16 within 1 %.
  auto sim = test::build(supportedPlate(16, R"J({"analysis": "static", "load_steps": 1})J", "[0, 0, -9.81]"));
  std::vector<double> last;
  const RunResult r = sim->run([&](double, const std::vector<double>& v) { last = v; });
  ASSERT_EQ(r.status, "ok") << r.error;
  const double w = 0.00406 * kRhoT * 9.81 / kD;
  EXPECT_NEAR(-last[0] / w, 1.0, 1e-2);
}

}  // namespace
}  // namespace flexmbd
