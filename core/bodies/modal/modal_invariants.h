// Inertia shape invariants of a modal body (Shabana, Dynamics of Multibody Systems, ch. 5),
// summed once at compile time over the mass points of a ModalBasis, so that a time step costs
// O(nm^2) whatever the size of the FE model behind the modes. Body axes, from the frame origin.
//
// With u = u0 + Phi a the position of a mass point and w = Phi a_dot its elastic velocity:
//   S(a)  = sum m u                    = S0 + S1 a          first moment
//   P(a)  = sum m u u^T                                     second moment
//   J(a)  = tr(P) 1 - P + Jrot                              inertia tensor
//   I(a)  = sum m skew(u) Phi + sum J_k Psi_k = Ibar + I2(a)  rotation-deformation coupling
//   Maa   = sum m Phi^T Phi + sum Psi^T J Psi               modal mass
// and the tensors they are made of: C[al][be] = sum m Phi(al,:)^T Phi(be,:) (nm x nm),
// p1[al][be] = sum m u0_al Phi(be,:) (nm), X[g] = C[al][be] - C[be][al] for (g, al, be) cyclic.
#pragma once

#include <array>

#include "bodies/modal/modal_basis.h"

namespace flexmbd {

struct ModalInvariants {
  explicit ModalInvariants(const ModalBasis& basis);

  int n = 0;                 // modes
  double m = 0.0;            // kg
  Eigen::Vector3d S0;        // kg m
  Eigen::MatrixXd S1;        // 3 x n
  Eigen::Matrix3d P0;        // kg m^2
  Eigen::Matrix3d Jrot;      // rotary inertia of the mass points themselves
  Eigen::MatrixXd Ibar;      // 3 x n: sum m skew(u0) Phi + sum J Psi
  Eigen::MatrixXd R1;        // 3 x n: sum J Psi
  Eigen::MatrixXd Maa;       // n x n
  std::array<std::array<Eigen::MatrixXd, 3>, 3> C;   // n x n
  std::array<std::array<Eigen::VectorXd, 3>, 3> p1;  // n
  std::array<Eigen::MatrixXd, 3> X;                  // n x n, antisymmetric
  // The same stacked for one matrix-vector product each: Cs block 3 al + be = C[al][be],
  // CsT block 3 al + be = C[be][al] (9n x n), Xs block g = X[g] (3n x n).
  Eigen::MatrixXd Cs, CsT, Xs;
};

// The invariants evaluated at (a, a_dot), with the derivative tensors the tangent needs.
// Sized once; refilled without allocation. positions(a) fills S, J, I, Y, V at a_dot = 0
// parts and dP (skipped when a is unchanged); velocities(a_dot) fills S1ad, W, Xad and V
// (skipped when neither a nor a_dot changed);
// rates(a_dot) fills Z (the tangent only).
struct ModalState {
  explicit ModalState(int n);
  void positions(const ModalInvariants& inv, const Eigen::VectorXd& a);
  void velocities(const ModalInvariants& inv, const Eigen::VectorXd& ad);
  void rates(const ModalInvariants& inv, const Eigen::VectorXd& ad);

  Eigen::Vector3d S;          // S(a)
  Eigen::Matrix3d J;          // J(a)
  Eigen::MatrixXd I;          // 3 x n, I(a)
  Eigen::Vector3d S1ad;       // S1 a_dot
  Eigen::Matrix3d W;          // sum m w u^T
  std::array<std::array<Eigen::VectorXd, 3>, 3> Y;   // C[al][be] a
  std::array<std::array<Eigen::VectorXd, 3>, 3> V;   // p1[be][al] + Y[al][be] = d W[al][be] / d a_dot
  std::array<std::array<Eigen::VectorXd, 3>, 3> dP;  // d P[al][be] / d a
  std::array<std::array<Eigen::VectorXd, 3>, 3> Z;   // C[be][al] a_dot = d W[al][be] / d a
  std::array<Eigen::VectorXd, 3> Xad;                // X[g] a_dot
  Eigen::VectorXd tmp;                               // scratch
  Eigen::VectorXd a_at, Ys, Zs, Xs, Xa;              // a of the last positions(); stacked products
  Eigen::VectorXd ad_at;                             // a_dot of the last velocities()
  bool valid = false, velocities_valid = false;
};

}  // namespace flexmbd
