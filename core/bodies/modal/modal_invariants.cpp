#include "bodies/modal/modal_invariants.h"

#include "math/euler.h"

namespace flexmbd {

ModalInvariants::ModalInvariants(const ModalBasis& basis) : n(basis.modes()) {
  S0.setZero();
  S1 = Eigen::MatrixXd::Zero(3, n);
  P0.setZero();
  Jrot.setZero();
  Ibar = Eigen::MatrixXd::Zero(3, n);
  R1 = Eigen::MatrixXd::Zero(3, n);
  Maa = Eigen::MatrixXd::Zero(n, n);
  for (auto& row : C)
    for (auto& c : row) c = Eigen::MatrixXd::Zero(n, n);
  for (auto& row : p1)
    for (auto& v : row) v = Eigen::VectorXd::Zero(n);
  // Sums over the mass points.
  for (const MassPoint& k : basis.mass_points) {
    m += k.m;
    S0 += k.m * k.u0;
    P0 += k.m * k.u0 * k.u0.transpose();
    Jrot += k.J;
    if (n == 0) continue;
    S1 += k.m * k.Phi;
    Ibar += k.m * euler::skew(k.u0) * k.Phi + k.J * k.Psi;
    R1 += k.J * k.Psi;
    Maa += k.Psi.transpose() * k.J * k.Psi;
    for (int al = 0; al < 3; ++al)
      for (int be = 0; be < 3; ++be) {
        C[al][be] += k.m * k.Phi.row(al).transpose() * k.Phi.row(be);
        p1[al][be] += k.m * k.u0[al] * k.Phi.row(be).transpose();
      }
  }
  for (int al = 0; al < 3; ++al) Maa += C[al][al];
  for (int g = 0; g < 3; ++g) {
    const int al = (g + 1) % 3, be = (g + 2) % 3;
    X[g] = C[al][be] - C[be][al];
  }
  Cs.resize(9 * n, n);
  CsT.resize(9 * n, n);
  Xs.resize(3 * n, n);
  for (int al = 0; al < 3; ++al)
    for (int be = 0; be < 3; ++be) {
      Cs.middleRows(n * (3 * al + be), n) = C[al][be];
      CsT.middleRows(n * (3 * al + be), n) = C[be][al];
    }
  for (int g = 0; g < 3; ++g) Xs.middleRows(n * g, n) = X[g];
}

ModalState::ModalState(int n)
    : I(3, n), tmp(n), a_at(n), Ys(9 * n), Zs(9 * n), Xs(3 * n), Xa(3 * n), ad_at(n) {
  for (auto* t : {&Y, &V, &dP, &Z})
    for (auto& row : *t)
      for (auto& v : row) v = Eigen::VectorXd::Zero(n);
  for (auto& v : Xad) v = Eigen::VectorXd::Zero(n);
}

void ModalState::positions(const ModalInvariants& inv, const Eigen::VectorXd& a) {
  const int n = inv.n;
  if (valid && a == a_at) return;
  a_at = a;
  valid = true;
  velocities_valid = false;  // V changes with a
  S = inv.S0;
  if (n > 0) {
    S.noalias() += inv.S1 * a;
    Ys.noalias() = inv.Cs * a;
  }
  Eigen::Matrix3d P = inv.P0;
  for (int al = 0; al < 3; ++al)
    for (int be = 0; be < 3; ++be) Y[al][be] = Ys.segment(n * (3 * al + be), n);
  for (int al = 0; al < 3; ++al)
    for (int be = 0; be < 3; ++be) {
      V[al][be] = inv.p1[be][al] + Y[al][be];
      // P = P0 + sum m u0 (Phi a)^T + its transpose + sum m (Phi a)(Phi a)^T.
      P(al, be) += inv.p1[al][be].dot(a) + inv.p1[be][al].dot(a) + a.dot(Y[al][be]);
      dP[al][be] = inv.p1[al][be] + inv.p1[be][al] + Y[al][be] + Y[be][al];
    }
  J = P.trace() * Eigen::Matrix3d::Identity() - P + inv.Jrot;
  // I(a) = Ibar + I2(a), I2 row g = -(X[g] a)^T.
  I = inv.Ibar;
  if (n == 0) return;
  Xa.noalias() = inv.Xs * a;
  for (int g = 0; g < 3; ++g) I.row(g) -= Xa.segment(n * g, n).transpose();
}

void ModalState::velocities(const ModalInvariants& inv, const Eigen::VectorXd& ad) {
  const int n = inv.n;
  if (velocities_valid && ad == ad_at) return;
  ad_at = ad;
  velocities_valid = true;
  S1ad.setZero();
  W.setZero();
  if (n == 0) return;
  S1ad.noalias() = inv.S1 * ad;
  for (int al = 0; al < 3; ++al)
    for (int be = 0; be < 3; ++be) W(al, be) = ad.dot(V[al][be]);
  Xs.noalias() = inv.Xs * ad;
  for (int g = 0; g < 3; ++g) Xad[g] = Xs.segment(n * g, n);
}

void ModalState::rates(const ModalInvariants& inv, const Eigen::VectorXd& ad) {
  const int n = inv.n;
  if (n == 0) return;
  Zs.noalias() = inv.CsT * ad;
  for (int al = 0; al < 3; ++al)
    for (int be = 0; be < 3; ++be) Z[al][be] = Zs.segment(n * (3 * al + be), n);
}

}  // namespace flexmbd
