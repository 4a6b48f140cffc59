// Strain energy of the gradient-deficient ANCF cable element (2 nodes x [r, r_x]):
//   U = int_0^L ( EA eps^2 / 2 + EI kappa^2 / 2 ) dx,
//   eps = (r_x . r_x - 1) / 2 (Green-Lagrange axial strain),
//   kappa^2 = |r_x x r_xx|^2 / |r_x|^6 (exact curvature of the centreline),
// (Gerstmayr & Shabana 2006, Nonlinear Dyn. 45), with its gradient and analytic Hessian.
// Gauss quadrature: 5 points for the axial term (exact for the polynomial eps^2), 4 for
// bending. Everything constant (shape function derivatives at the points) is precomputed.
#pragma once

#include <Eigen/Dense>

namespace flexmbd {

using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;

class CableElement {
 public:
  // L: reference length (m); EA (N), EI (N m^2).
  CableElement(double L, double EA, double EI);

  // Strain energy (J) of the element coordinates e = [r1, r1_x, r2, r2_x].
  double energy(const Vec12& e) const;
  // Adds the elastic force -dU/de to Q and, when K is not null, c * d2U/de2 to K (K must
  // hold a symmetric matrix on entry: its lower blocks are rewritten from the upper ones).
  void addForce(const Vec12& e, Vec12& Q, Mat12* K, double c) const;

  double length() const { return L_; }

 private:
  static constexpr int kAxial = 5, kBending = 4;
  double L_, EA_, EI_;
  // Per Gauss point: weight * L and the shape function derivatives d/dx, d2/dx2.
  double wa_[kAxial], da_[kAxial][4];
  double wb_[kBending], db_[kBending][4], dbb_[kBending][4];
};

}  // namespace flexmbd
