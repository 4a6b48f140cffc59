#include "bodies/ancf/plate_element.h"

#include "bodies/ancf/adini.h"
#include "math/gauss_legendre.h"

namespace flexmbd {

namespace {

// Original nodal-vector index (4 c + 0 r, +1 r_x, +2 r_y, +3 r_z) of mid-surface vector m
// (corner m / 3) and of director c.
constexpr int midNode(int m) { return 4 * (m / 3) + m % 3; }
constexpr int dirNode(int c) { return 4 * c + 3; }

}  // namespace

// Everything addForce works on, on the stack. Coordinates 3 m + i of mid-surface vector m,
// 3 c + i of director c.
struct PlateElement::Scratch {
  Eigen::Matrix<double, 3, 12> X_mid, g_mid;  // nodal vectors and dU/dX
  Eigen::Matrix<double, 3, 4> X_dir, g_dir;
  // Tangent only. Coefficients of the weight matrices (columns: the 3 x 3 entries 00, 01, 02,
  // 11, 12, 22; antisymmetric: 01, 02, 12) and of the isotropic s d2s part times I3.
  Eigen::Matrix<double, kSymBasis, 6, Eigen::RowMajor> c_sym;
  Eigen::Matrix<double, kGauss, 3> c_anti;
  Eigen::Matrix<double, kMembraneBasis, 1> c_iso;
  // Mid-surface / director block: sum_p vec(v_p) vec(d_p delta_p^T)^T, and its s d2s part.
  Eigen::Matrix<double, 36, kDirPoints> v;
  Eigen::Matrix<double, 12, kDirPoints> d_delta;
  Eigen::Matrix<double, 12, 4> M_mid_dir;
  Eigen::Matrix<double, 12, 12> K_dir;  // director / director blocks (upper)
};

namespace {

// Upper-triangle entries 00, 01, 02, 11, 12, 22 of u u^T and of u v^T + v u^T.
Eigen::Matrix<double, 1, 6> self6(const Eigen::Vector3d& u) {
  Eigen::Matrix<double, 1, 6> r;
  r << u[0] * u[0], u[0] * u[1], u[0] * u[2], u[1] * u[1], u[1] * u[2], u[2] * u[2];
  return r;
}
Eigen::Matrix<double, 1, 6> sym6(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  Eigen::Matrix<double, 1, 6> r;
  r << 2 * u[0] * v[0], u[0] * v[1] + v[0] * u[1], u[0] * v[2] + v[0] * u[2], 2 * u[1] * v[1],
      u[1] * v[2] + v[1] * u[2], 2 * u[2] * v[2];
  return r;
}

}  // namespace

PlateElement::PlateElement(double dx, double dy, double t, double E, double nu) {
  const double a = dx / 2, b = dy / 2, G = E / (2 * (1 + nu));
  const double C = E * t / (1 - nu * nu), D = E * t * t * t / (12 * (1 - nu * nu));
  const auto& gp = gauss::kPoints[3];
  const auto& gw = gauss::kWeights[3];
  // Gauss points: area element dA = a b dxi deta. Membrane: (E_xx + E_yy) and (E_xx - E_yy)
  // carry plane stress with nu, 2 E_xy carries G; bending (k_xx + k_yy), (k_xx - k_yy), k_xy.
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const int g = 3 * i + j;
      adini::Derivs w[16];
      adini::midSurface(gp[i], gp[j], a, b, w);
      const double dA = gw[i] * gw[j] * a * b;
      DirectorPoint& p = dir_points_[g];
      for (int m = 0; m < 12; ++m) {
        const adini::Derivs& n = w[midNode(m)];
        wxy_[g](m, 0) = n.x, wxy_[g](m, 1) = n.y;
        p.a(m, 0) = n.xx + n.yy, p.a(m, 1) = n.xx - n.yy, p.a(m, 2) = n.xy;
      }
      w_membrane_[g] = dA * Eigen::Vector3d(C * (1 + nu) / 2, C * (1 - nu) / 2, G * t);
      p.w = dA * Eigen::Vector3d(D * (1 + nu) / 2, D * (1 - nu) / 2, 2 * (1 - nu) * D);
      for (int c = 0; c < 4; ++c) p.delta(c) = adini::bilinear(c, gp[i], gp[j]);
    }
  // Corners: transverse shear r_x.d, r_y.d and director stretch, each a quarter of the area.
  const double nodal = a * b;  // 4 a b / 4
  for (int c = 0; c < 4; ++c) {
    adini::Derivs w[16];
    adini::midSurface(adini::cornerXi(c), adini::cornerEta(c), a, b, w);
    DirectorPoint& p = dir_points_[kGauss + c];
    for (int m = 0; m < 12; ++m)
      p.a(m, 0) = w[midNode(m)].x, p.a(m, 1) = w[midNode(m)].y, p.a(m, 2) = 0.0;
    p.w = Eigen::Vector3d(nodal * 5.0 / 6.0 * G * t, nodal * 5.0 / 6.0 * G * t, 0.0);
    p.delta = Eigen::Vector4d::Unit(c);
  }
  w_stretch_ = nodal * E * t;
  // The weight matrices, packed.
  Eigen::Matrix<double, 78, kSymBasis> sym;
  auto packSym = [&](int col, const Eigen::Matrix<double, 12, 12>& A) {
    for (int j = 0, k = 0; j < 12; ++j)
      for (int i = 0; i <= j; ++i) sym(k++, col) = A(i, j);
  };
  for (int g = 0; g < kGauss; ++g) {
    const auto wx = wxy_[g].col(0), wy = wxy_[g].col(1);
    packSym(3 * g, wx * wx.transpose());
    packSym(3 * g + 1, wy * wy.transpose());
    packSym(3 * g + 2, wx * wy.transpose() + wy * wx.transpose());
    for (int j = 0, k = 0; j < 12; ++j)
      for (int i = 0; i < j; ++i) anti_basis_(k++, g) = wx[i] * wy[j] - wy[i] * wx[j];
  }
  for (int c1 = 0, col = kMembraneBasis; c1 < 4; ++c1)
    for (int c0 = 0; c0 <= c1; ++c0, ++col) {
      Eigen::Matrix<double, 12, 12> A = Eigen::Matrix<double, 12, 12>::Zero();
      for (const DirectorPoint& d : dir_points_)
        A += d.delta[c0] * d.delta[c1] * d.a * d.w.asDiagonal() * d.a.transpose();
      packSym(col, A);
    }
  for (int p = 0; p < 13; ++p) sym_panels_[p] = sym.middleRows<6>(6 * p);
}

// Membrane strains at the Gauss points: E_xx + E_yy = (r_x.r_x + r_y.r_y) / 2 - 1,
// E_xx - E_yy = (r_x.r_x - r_y.r_y) / 2, 2 E_xy = r_x.r_y. With wA = w0 + w1 (E t dA / (1 -
// nu^2)), wN = w0 - w1 (its nu part) and wG = w2 (G t dA), the Gauss-Newton tangent between
// mid-surface vectors is
//   (wx wx^T) x (wA r_x r_x^T + wG r_y r_y^T) + (wy wy^T) x (wA r_y r_y^T + wG r_x r_x^T)
//   + (wx wy^T) x (wN r_x r_y^T + wG r_y r_x^T) + (wy wx^T) x (its transpose),
// split below into the symmetric and antisymmetric weight matrices.
double PlateElement::membrane(Scratch& s, bool tangent) const {
  double U = 0;
  for (int g = 0; g < kGauss; ++g) {
    const Eigen::Matrix<double, 3, 2> R = s.X_mid * wxy_[g];
    const Eigen::Vector3d rx = R.col(0), ry = R.col(1);
    const double xx = rx.squaredNorm(), yy = ry.squaredNorm();
    const Eigen::Vector3d e(0.5 * (xx + yy) - 1, 0.5 * (xx - yy), rx.dot(ry));
    const Eigen::Vector3d& w = w_membrane_[g];
    const Eigen::Vector3d f = w.cwiseProduct(e);
    U += 0.5 * e.dot(f);
    // dU/dr_x, dU/dr_y, then through the weights to the nodal vectors.
    Eigen::Matrix<double, 3, 2> dU;
    dU.col(0) = (f[0] + f[1]) * rx + f[2] * ry;
    dU.col(1) = (f[0] - f[1]) * ry + f[2] * rx;
    s.g_mid.noalias() += dU * wxy_[g].transpose();
    if (!tangent) continue;
    const double wA = w[0] + w[1], wN = w[0] - w[1], wG = w[2];
    const Eigen::Matrix<double, 1, 6> xx6 = self6(rx), yy6 = self6(ry), xy6 = sym6(rx, ry);
    s.c_sym.block<1, 6>(3 * g, 0) = wA * xx6 + wG * yy6;
    s.c_sym.block<1, 6>(3 * g + 1, 0) = wA * yy6 + wG * xx6;
    s.c_sym.block<1, 6>(3 * g + 2, 0) = 0.5 * (wN + wG) * xy6;
    const Eigen::Vector3d n = 0.5 * (wN - wG) * rx.cross(ry);  // (r_x r_y^T - r_y r_x^T) / 2
    s.c_anti.row(g) << n[2], -n[1], n[0];
    // s d2s: the (r_x, r_y) Hessians of the three strains, weighted by w s.
    s.c_iso.segment<3>(3 * g) << f[0] + f[1], f[0] - f[1], f[2];
  }
  return U;
}

// Strains s_k = q_k . d, q_k = X_mid a_k, d = X_dir delta (curvatures and transverse shear).
// Their gradient is d a_k^T on the mid-surface vectors and q_k delta^T on the directors, so
// the Gauss-Newton tangent is (sum w a a^T) x (d d^T) between mid-surface vectors (with
// d = sum_c delta_c d_c, gathered per pair of corners in addForce),
// delta_j d v_i^T (v = q diag(w) a^T) between them and the directors, and
// (delta delta^T) x (q diag(w) q^T) between directors.
double PlateElement::directorCoupled(Scratch& s, bool tangent) const {
  double U = 0;
  for (int p = 0; p < kDirPoints; ++p) {
    const DirectorPoint& pt = dir_points_[p];
    const Eigen::Vector3d d = s.X_dir * pt.delta;
    const Eigen::Matrix3d q = s.X_mid * pt.a;
    const Eigen::Vector3d e = q.transpose() * d;
    const Eigen::Vector3d f = pt.w.cwiseProduct(e);
    U += 0.5 * e.dot(f);
    const MidWeights af = pt.a * f;
    s.g_mid.noalias() += d * af.transpose();
    s.g_dir.noalias() += (q * f) * pt.delta.transpose();
    if (!tangent) continue;
    s.M_mid_dir.noalias() += af * pt.delta.transpose();
    const Eigen::Matrix3d qw = q * pt.w.asDiagonal();
    Eigen::Map<Eigen::Matrix<double, 3, 12>>(s.v.col(p).data()).noalias() = qw * pt.a.transpose();
    Eigen::Map<Eigen::Matrix<double, 3, 4>>(s.d_delta.col(p).data()).noalias() = d * pt.delta.transpose();
    const Eigen::Matrix3d Hq = qw * q.transpose();
    for (int l = 0; l < 4; ++l)
      for (int j = 0; j <= l; ++j)
        if (pt.delta[j] != 0.0 && pt.delta[l] != 0.0)
          s.K_dir.block<3, 3>(3 * j, 3 * l) += (pt.delta[j] * pt.delta[l]) * Hq;
  }
  return U;
}

// Director stretch (d.d - 1) / 2 at each corner.
double PlateElement::directorStretch(Scratch& s, bool tangent) const {
  double U = 0;
  for (int c = 0; c < 4; ++c) {
    const Eigen::Vector3d d = s.X_dir.col(c);
    const double e = 0.5 * d.squaredNorm() - 0.5, f = w_stretch_ * e;
    U += 0.5 * f * e;
    s.g_dir.col(c) += f * d;
    if (!tangent) continue;
    auto B = s.K_dir.block<3, 3>(3 * c, 3 * c);
    B.noalias() += w_stretch_ * d * d.transpose();
    B.diagonal().array() += f;
  }
  return U;
}

// Gathers e into mid-surface vectors and directors and accumulates energy, gradient and
// (with tangent) the pieces of the tangent.
double PlateElement::evaluate(const Vec48& e, Scratch& s, bool tangent) const {
  const Eigen::Map<const Eigen::Matrix<double, 3, 16>> X(e.data());
  for (int m = 0; m < 12; ++m) s.X_mid.col(m) = X.col(midNode(m));
  for (int c = 0; c < 4; ++c) s.X_dir.col(c) = X.col(dirNode(c));
  s.g_mid.setZero();
  s.g_dir.setZero();
  if (tangent) {
    s.M_mid_dir.setZero();
    s.K_dir.setZero();
  }
  return membrane(s, tangent) + directorCoupled(s, tangent) + directorStretch(s, tangent);
}

double PlateElement::energy(const Vec48& e) const {
  Scratch s;
  return evaluate(e, s, false);
}

void PlateElement::addForce(const Vec48& e, Vec48& Q, Mat48* K, double c) const {
  Scratch s;
  evaluate(e, s, K != nullptr);
  for (int m = 0; m < 12; ++m) Q.segment<3>(3 * midNode(m)) -= s.g_mid.col(m);
  for (int j = 0; j < 4; ++j) Q.segment<3>(3 * dirNode(j)) -= s.g_dir.col(j);
  if (!K) return;
  // Between mid-surface vectors: the weight matrices times their coefficients.
  for (int c1 = 0, row = kMembraneBasis; c1 < 4; ++c1)
    for (int c0 = 0; c0 <= c1; ++c0, ++row)
      s.c_sym.row(row) = c0 == c1 ? self6(s.X_dir.col(c0)) : sym6(s.X_dir.col(c0), s.X_dir.col(c1));
  const Eigen::Matrix<double, 66, 3> A = anti_basis_.lazyProduct(s.c_anti);
  for (int p = 0, i = 0, j = 0, ka = 0; p < 13; ++p) {
    const Eigen::Matrix<double, 6, kSymBasis>& S = sym_panels_[p];
    Eigen::Matrix<double, 6, 6> B = Eigen::Matrix<double, 6, 6>::Zero();
    for (int k = 0; k < kSymBasis; ++k) B.noalias() += S.col(k) * s.c_sym.row(k);
    Eigen::Matrix<double, 6, 1> iso = Eigen::Matrix<double, 6, 1>::Zero();
    for (int k = 0; k < kMembraneBasis; ++k) iso += s.c_iso[k] * S.col(k);
    // Packed entry (i, j), i <= j, by columns.
    for (int r = 0; r < 6; ++r) {
      Eigen::Matrix3d b;
      b << B(r, 0), B(r, 1), B(r, 2), B(r, 1), B(r, 3), B(r, 4), B(r, 2), B(r, 4), B(r, 5);
      b.diagonal().array() += iso[r];
      b *= c;
      if (i == j) {
        K->block<3, 3>(3 * midNode(i), 3 * midNode(i)) += b;
        i = 0, ++j;
        continue;
      }
      const Eigen::Vector3d n = c * A.row(ka++).transpose();
      b(0, 1) += n[0], b(1, 0) -= n[0], b(0, 2) += n[1], b(2, 0) -= n[1], b(1, 2) += n[2], b(2, 1) -= n[2];
      K->block<3, 3>(3 * midNode(i), 3 * midNode(j)) += b;
      K->block<3, 3>(3 * midNode(j), 3 * midNode(i)) += b.transpose();
      ++i;
    }
  }
  // Between mid-surface vectors and directors: Z(3 i + b, 3 j + a) = K(3 i + a, 3 j + b).
  const Eigen::Matrix<double, 36, 12> Z = s.v.lazyProduct(s.d_delta.transpose());
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 12; ++i) {
      Eigen::Matrix3d b = Z.block<3, 3>(3 * i, 3 * j).transpose();
      b.diagonal().array() += s.M_mid_dir(i, j);
      b *= c;
      K->block<3, 3>(3 * midNode(i), 3 * dirNode(j)) += b;
      K->block<3, 3>(3 * dirNode(j), 3 * midNode(i)) += b.transpose();
    }
  // Between directors: the upper blocks (upper triangles on the diagonal) and their mirror.
  for (int l = 0; l < 4; ++l) {
    const Eigen::Matrix3d diag = s.K_dir.block<3, 3>(3 * l, 3 * l).selfadjointView<Eigen::Upper>();
    K->block<3, 3>(3 * dirNode(l), 3 * dirNode(l)) += c * diag;
    for (int j = 0; j < l; ++j) {
      const Eigen::Matrix3d b = c * s.K_dir.block<3, 3>(3 * j, 3 * l);
      K->block<3, 3>(3 * dirNode(j), 3 * dirNode(l)) += b;
      K->block<3, 3>(3 * dirNode(l), 3 * dirNode(j)) += b.transpose();
    }
  }
}

}  // namespace flexmbd
