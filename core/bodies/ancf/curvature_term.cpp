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

// kappa = T alpha beta with T = b . d, alpha = 1 / |a|, beta = 1 / |d| (a = r_x, b = r_xx);
// the Hessian by the product rule over the three factors.
double CurvatureTerm::kappa(const Vec9& x, Vec9* g, Mat9* H) {
  const Vec3 a = x.segment<3>(0), b = x.segment<3>(3), d = x.segment<3>(6);
  const double alpha = 1 / a.norm(), beta = 1 / d.norm(), T = b.dot(d);
  if (!g) return T * alpha * beta;
  Vec9 gT = Vec9::Zero(), ga = Vec9::Zero(), gb = Vec9::Zero();
  gT.segment<3>(3) = d, gT.segment<3>(6) = b;
  ga.segment<3>(0) = -alpha * alpha * alpha * a;  // d|a|^-1/da
  gb.segment<3>(6) = -beta * beta * beta * d;
  *g = alpha * beta * gT + T * beta * ga + T * alpha * gb;
  if (!H) return T * alpha * beta;
  H->setZero();
  H->block<3, 3>(3, 6) = H->block<3, 3>(6, 3) = alpha * beta * Mat3::Identity();
  const double a3 = alpha * alpha * alpha, b3 = beta * beta * beta;
  H->block<3, 3>(0, 0) =
      T * beta * (-a3 * Mat3::Identity() + 3 * a3 * alpha * alpha * a * a.transpose());
  H->block<3, 3>(6, 6) =
      T * alpha * (-b3 * Mat3::Identity() + 3 * b3 * beta * beta * d * d.transpose());
  const Mat9 mixed = beta * gT * ga.transpose() + alpha * gT * gb.transpose() +
                     T * ga * gb.transpose();
  *H += mixed + mixed.transpose();
  return T * alpha * beta;
}

double CurvatureTerm::curvature(const Vec24& e) const { return kappa(local(e), nullptr, nullptr); }

void CurvatureTerm::addForce(const Vec24& e, Vec24& Q, Mat24* K, double c) const {
  Vec9 gl;
  Mat9 Hl;
  const double k = kappa(local(e), &gl, K ? &Hl : nullptr);
  // Gradient in the nodal vectors: dkappa/dn_i = sum_p w_p,i g_p.
  Vec24 G = Vec24::Zero();
  for (int m = 0; m < n_used_; ++m) {
    const int i = used_[m];
    for (int p = 0; p < 3; ++p) G.segment<3>(3 * i) += w_[p][i] * gl.segment<3>(3 * p);
  }
  Q -= W_ * k * G;
  if (!K) return;
  // d2U/dn_i dn_j = W (G_i G_j^T + kappa sum_pq w_p,i w_q,j H_pq).
  const double cw = c * W_;
  K->noalias() += cw * G * G.transpose();
  for (int mi = 0; mi < n_used_; ++mi)
    for (int mj = 0; mj < n_used_; ++mj) {
      const int i = used_[mi], j = used_[mj];
      Mat3 B = Mat3::Zero();
      for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q)
          if (w_[p][i] != 0.0 && w_[q][j] != 0.0)
            B += w_[p][i] * w_[q][j] * Hl.block<3, 3>(3 * p, 3 * q);
      K->block<3, 3>(3 * i, 3 * j) += cw * k * B;
    }
}

}  // namespace flexmbd
