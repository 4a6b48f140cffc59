#include "bodies/ancf/cable_element.h"

#include "bodies/ancf/hermite.h"
#include "math/gauss_legendre.h"

namespace flexmbd {

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// The 3-vector sum_i s[i] e_i over the element's four nodal vectors.
Vec3 combine(const double s[4], const Vec12& e) {
  return s[0] * e.segment<3>(0) + s[1] * e.segment<3>(3) + s[2] * e.segment<3>(6) +
         s[3] * e.segment<3>(9);
}

// kappa^2 = f(a, b) = (A B - C^2) / A^3 with A = a.a, B = b.b, C = a.b; its gradient and
// Hessian with respect to (a, b).
struct Curvature {
  double f;
  Vec3 fa, fb;
  Mat3 faa, fab, fbb;
};

Curvature curvature(const Vec3& a, const Vec3& b, bool hessian) {
  const double A = a.dot(a), B = b.dot(b), C = a.dot(b);
  const double iA = 1 / A, iA2 = iA * iA, iA3 = iA2 * iA, iA4 = iA3 * iA, iA5 = iA4 * iA;
  Curvature k;
  k.f = (A * B - C * C) * iA3;
  const double fA = (3 * C * C - 2 * A * B) * iA4, fB = iA2, fC = -2 * C * iA3;
  k.fa = 2 * fA * a + fC * b;
  k.fb = 2 * fB * b + fC * a;
  if (!hessian) return k;
  const double fAA = (6 * A * B - 12 * C * C) * iA5, fAB = -2 * iA3, fAC = 6 * C * iA4;
  const double fCC = -2 * iA3;
  const Mat3 I = Mat3::Identity();
  k.faa = 2 * fA * I + 4 * fAA * a * a.transpose() + 2 * fAC * (a * b.transpose() + b * a.transpose()) +
          fCC * b * b.transpose();
  k.fab = 4 * fAB * a * b.transpose() + 2 * fAC * a * a.transpose() + fCC * b * a.transpose() +
          fC * I;
  k.fbb = 2 * fB * I + fCC * a * a.transpose();
  return k;
}

}  // namespace

CableElement::CableElement(double L, double EA, double EI) : L_(L), EA_(EA), EI_(EI) {
  double x[5], w[5], dummy[4];
  gauss::onUnit(kAxial, x, w);
  for (int g = 0; g < kAxial; ++g) {
    wa_[g] = w[g] * L;
    hermite::firstDerivatives(x[g], L, da_[g]);
  }
  gauss::onUnit(kBending, x, w);
  for (int g = 0; g < kBending; ++g) {
    wb_[g] = w[g] * L;
    hermite::firstDerivatives(x[g], L, db_[g]);
    hermite::secondDerivatives(x[g], L, dbb_[g]);
  }
  (void)dummy;
}

double CableElement::energy(const Vec12& e) const {
  double U = 0;
  for (int g = 0; g < kAxial; ++g) {
    const Vec3 a = combine(da_[g], e);
    const double eps = 0.5 * (a.dot(a) - 1);
    U += wa_[g] * 0.5 * EA_ * eps * eps;
  }
  for (int g = 0; g < kBending; ++g)
    U += wb_[g] * 0.5 * EI_ * curvature(combine(db_[g], e), combine(dbb_[g], e), false).f;
  return U;
}

void CableElement::addForce(const Vec12& e, Vec12& Q, Mat12* K, double c) const {
  // Axial: dU/da = EA eps a, d2U/da2 = EA (a a^T + eps I).
  for (int g = 0; g < kAxial; ++g) {
    const double* s = da_[g];
    const Vec3 a = combine(s, e);
    const double eps = 0.5 * (a.dot(a) - 1);
    const Vec3 ga = wa_[g] * EA_ * eps * a;
    for (int i = 0; i < 4; ++i) Q.segment<3>(3 * i) -= s[i] * ga;
    if (!K) continue;
    const Mat3 H = (c * wa_[g] * EA_) * (a * a.transpose() + eps * Mat3::Identity());
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i <= j; ++i) K->block<3, 3>(3 * i, 3 * j) += (s[i] * s[j]) * H;
  }
  // Bending: U_g = EI f(a, b) / 2 with a = r_x, b = r_xx.
  for (int g = 0; g < kBending; ++g) {
    const double *s1 = db_[g], *s2 = dbb_[g];
    const Vec3 a = combine(s1, e), b = combine(s2, e);
    const Curvature k = curvature(a, b, K != nullptr);
    const double h = 0.5 * wb_[g] * EI_;
    for (int i = 0; i < 4; ++i) Q.segment<3>(3 * i) -= h * (s1[i] * k.fa + s2[i] * k.fb);
    if (!K) continue;
    const double ch = c * h;
    const Mat3 fba = k.fab.transpose();
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i <= j; ++i)
        K->block<3, 3>(3 * i, 3 * j) +=
            ch * (s1[i] * s1[j] * k.faa + s1[i] * s2[j] * k.fab + s2[i] * s1[j] * fba +
                  s2[i] * s2[j] * k.fbb);
  }
  // The Hessian is symmetric: the blocks above the diagonal were summed, mirror them.
  if (K)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < j; ++i)
        K->block<3, 3>(3 * j, 3 * i) = K->block<3, 3>(3 * i, 3 * j).transpose();
}

}  // namespace flexmbd
