#include "bodies/ancf/curvature_term.h"

namespace flexmbd {

namespace {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
}  // namespace

CurvatureTerm::CurvatureTerm(const double w[3][8], double W) : W_(W) {
  for (int i = 0; i < 8; ++i) {
    for (int k = 0; k < 3; ++k) w_[k][i] = w[k][i];
    if (w[0][i] != 0.0 || w[1][i] != 0.0 || w[2][i] != 0.0) used_[n_used_++] = i;
  }
}

CurvatureTerm::Vec9 CurvatureTerm::local(const Vec24& e) const {
  Vec9 x = Vec9::Zero();
  for (int m = 0; m < n_used_; ++m) {
    const int i = used_[m];
    for (int k = 0; k < 3; ++k) x.segment<3>(3 * k) += w_[k][i] * e.segment<3>(3 * i);
  }
  return x;
}

// kappa = T alpha beta with T = b . d, alpha = 1 / |a|, beta = 1 / |d| (a = r_x, b = r_xx):
// the gradient and the Hessian in closed form, by blocks of [a, b, d]:
//   k_a = -kappa alpha^2 a,   k_b = alpha beta d,   k_d = alpha beta b - kappa beta^2 d,
//   k_aa = kappa alpha^2 (3 alpha^2 a a^T - I),   k_ab = -alpha^2 a k_b^T,   k_ad = -alpha^2 a k_d^T,
//   k_bb = 0,   k_bd = alpha beta (I - beta^2 d d^T),
//   k_dd = kappa beta^2 (3 beta^2 d d^T - I) - alpha beta^3 (b d^T + d b^T).
double CurvatureTerm::kappa(const Vec9& x, Vec9* g, Mat9* H) {
  const Vec3 a = x.segment<3>(0), b = x.segment<3>(3), d = x.segment<3>(6);
  const double alpha = 1 / a.norm(), beta = 1 / d.norm(), T = b.dot(d);
  const double k = T * alpha * beta;
  if (!g) return k;
  const double a2 = alpha * alpha, b2 = beta * beta, ab = alpha * beta;
  const Vec3 ka = -k * a2 * a, kb = ab * d, kd = ab * b - k * b2 * d;
  g->segment<3>(0) = ka;
  g->segment<3>(3) = kb;
  g->segment<3>(6) = kd;
  if (!H) return k;
  const Mat3 I = Mat3::Identity();
  H->block<3, 3>(0, 0) = k * a2 * (3 * a2 * a * a.transpose() - I);
  H->block<3, 3>(0, 3) = -a2 * a * kb.transpose();
  H->block<3, 3>(0, 6) = -a2 * a * kd.transpose();
  H->block<3, 3>(3, 3).setZero();
  H->block<3, 3>(3, 6) = ab * (I - b2 * d * d.transpose());
  H->block<3, 3>(6, 6) = k * b2 * (3 * b2 * d * d.transpose() - I) -
                         ab * b2 * (b * d.transpose() + d * b.transpose());
  H->block<3, 3>(3, 0) = H->block<3, 3>(0, 3).transpose();
  H->block<3, 3>(6, 0) = H->block<3, 3>(0, 6).transpose();
  H->block<3, 3>(6, 3) = H->block<3, 3>(3, 6).transpose();
  return k;
}

double CurvatureTerm::curvature(const Vec24& e) const { return kappa(local(e), nullptr, nullptr); }

void CurvatureTerm::addForce(const Vec24& e, Vec24& Q, Mat24* K, double c) const {
  Vec9 gl;
  Mat9 Hl;
  const double k = kappa(local(e), &gl, K ? &Hl : nullptr);
  // Gradient in the nodal vectors the point uses: dkappa/dn_i = sum_p w_p,i g_p.
  Vec3 G[8];
  for (int m = 0; m < n_used_; ++m) {
    const int i = used_[m];
    G[m].setZero();
    for (int p = 0; p < 3; ++p)
      if (w_[p][i] != 0.0) G[m] += w_[p][i] * gl.segment<3>(3 * p);
    Q.segment<3>(3 * i) -= W_ * k * G[m];
  }
  if (!K) return;
  // The Hessian of U = W kappa^2 / 2 in x = [a, b, d] is W (g g^T + kappa H); lifted to the
  // nodal vectors, d2U/dn_i dn_j = sum_pq w_p,i w_q,j (that)_pq, over the used vectors and
  // i <= j only (symmetric).
  Hl = gl * gl.transpose() + k * Hl;
  const double cw = c * W_;
  for (int mi = 0; mi < n_used_; ++mi)
    for (int mj = mi; mj < n_used_; ++mj) {
      const int i = used_[mi], j = used_[mj];
      Mat3 B = Mat3::Zero();
      for (int p = 0; p < 3; ++p) {
        if (w_[p][i] == 0.0) continue;
        for (int q = 0; q < 3; ++q)
          if (w_[q][j] != 0.0) B += (w_[p][i] * w_[q][j]) * Hl.block<3, 3>(3 * p, 3 * q);
      }
      K->block<3, 3>(3 * i, 3 * j) += cw * B;
      if (i != j) K->block<3, 3>(3 * j, 3 * i) += cw * B.transpose();
    }
}

}  // namespace flexmbd
