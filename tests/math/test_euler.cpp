// core/math/euler.h: the Euler-parameter matrices written out element by element, against
// their definitions: A(p) against Eigen's quaternion rotation matrix, rotate(p, s) against
// A(p) s, Jp against central differences of A(p) s, JpHessian against differences of
// Jp(p, s)^T f (linear in p, so the difference quotient is exact to round-off).
#include <gtest/gtest.h>

#include <random>

#include "math/euler.h"

namespace flexmbd::euler {
namespace {

struct Sample {
  Vec4 p;
  Vec3 s, f;
};

// Unit and non-unit p (Jp and JpHessian do not assume p^T p = 1), random s and f.
std::vector<Sample> samples() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Sample> out;
  for (int k = 0; k < 20; ++k) {
    Sample x;
    x.p = Vec4(u(rng), u(rng), u(rng), u(rng));
    if (k % 2 == 0) x.p.normalize();
    x.s = Vec3(u(rng), u(rng), u(rng));
    x.f = Vec3(u(rng), u(rng), u(rng));
    out.push_back(x);
  }
  return out;
}

TEST(Euler, RotationMatrixIsTheQuaternionsAndRotateAppliesIt) {
  for (const Sample& x : samples()) {
    if (std::abs(x.p.norm() - 1.0) > 1e-12) continue;
    const Eigen::Quaterniond q(x.p[0], x.p[1], x.p[2], x.p[3]);
    EXPECT_LT((A(x.p) - q.toRotationMatrix()).norm(), 1e-15);
    EXPECT_LT((rotate(x.p, x.s) - A(x.p) * x.s).norm(), 1e-15);
  }
}

TEST(Euler, JpIsTheDerivativeOfTheRotatedVector) {
  const double h = 1e-6;
  for (const Sample& x : samples()) {
    Mat34 fd;
    for (int k = 0; k < 4; ++k) {
      const Vec4 dp = h * Vec4::Unit(k);
      fd.col(k) = (A(x.p + dp) * x.s - A(x.p - dp) * x.s) / (2 * h);
    }
    EXPECT_LT((Jp(x.p, x.s) - fd).norm(), 1e-9);
  }
}

TEST(Euler, JpHessianIsTheDerivativeOfJpTransposeTimesAForce) {
  const double h = 0.5;  // Jp is linear in p: any step gives the exact difference quotient
  for (const Sample& x : samples()) {
    Mat4 fd;
    for (int k = 0; k < 4; ++k) {
      const Vec4 dp = h * Vec4::Unit(k);
      fd.col(k) = (Jp(x.p + dp, x.s).transpose() * x.f - Jp(x.p - dp, x.s).transpose() * x.f) /
                  (2 * h);
    }
    const Mat4 H = JpHessian(x.s, x.f);
    EXPECT_LT((H - fd).norm(), 1e-13);
    EXPECT_LT((H - H.transpose()).norm(), 1e-15);
  }
}

}  // namespace
}  // namespace flexmbd::euler
