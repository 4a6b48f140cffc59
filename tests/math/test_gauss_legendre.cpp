// The Gauss-Legendre table against exact integrals of monomials: the n-point rule integrates
// x^k over [-1, 1] exactly (2 / (k + 1) for even k, 0 for odd) for k <= 2n - 1, and misses
// x^(2n) (the degree it is known not to reach).
#include <cmath>

#include <gtest/gtest.h>

#include "math/gauss_legendre.h"

namespace flexmbd {
namespace {

double integrate(int n, int k) {
  double x[5], w[5];
  gauss::onSymmetric(n, x, w);
  double s = 0;
  for (int i = 0; i < n; ++i) s += w[i] * std::pow(x[i], k);
  return s;
}

double exact(int k) { return k % 2 ? 0.0 : 2.0 / (k + 1); }

TEST(GaussLegendre, ExactToDegreeTwoNMinusOne) {
  for (int n = 1; n <= 5; ++n) {
    for (int k = 0; k <= 2 * n - 1; ++k)
      EXPECT_NEAR(integrate(n, k), exact(k), 1e-15) << "n = " << n << ", x^" << k;
    EXPECT_GT(std::abs(integrate(n, 2 * n) - exact(2 * n)), 1e-3) << "n = " << n;
  }
}

TEST(GaussLegendre, UnitIntervalRule) {
  // int_0^1 x^3 dx = 1/4, exact with 2 points.
  double x[5], w[5];
  gauss::onUnit(2, x, w);
  EXPECT_NEAR(w[0] * x[0] * x[0] * x[0] + w[1] * x[1] * x[1] * x[1], 0.25, 1e-16);
  EXPECT_NEAR(w[0] + w[1], 1.0, 1e-16);
  EXPECT_THROW(gauss::onUnit(6, x, w), std::invalid_argument);
}

}  // namespace
}  // namespace flexmbd
