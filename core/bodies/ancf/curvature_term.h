// One bending-curvature sample of the ANCF beam element (beam_element.h) with its exact
// gradient and Hessian. At a Gauss point, with r_x, r_xx of the centreline and d the
// director normal to the bending axis (d2 for bending about the width, d1 about the height),
//   kappa = r_xx . d / (|d| |r_x|):
// r_xx resolved on the unit director, per unit reference length (for r_x = lambda t,
// r_xx . n = lambda theta', so kappa = theta', the rotation rate of the tangent, independent
// of the stretch lambda). The energy is W kappa^2 / 2 (W = Gauss weight * L * EI).
//
// Why unit directors: the directors are linear along the element and shorten inside it under
// rotation (|d| = cos(phi/2) mid-element for nodal directors phi apart), so r_xx . d
// under-measures the curvature; a 16-element cantilever under M = 2 pi EI / L then closed its
// circle only to 5.6e-2 L (1.8e-5 L with kappa as above). Measured alternatives (gap at 16
// elements): the centreline's curvature vector r_x x r_xx / |r_x|^2 resolved on d / |d|,
// 5.6e-5 L; r_xx . d / |d| without the 1 / |r_x| (bending coupled to stretch), 3.0e-4 L.
#pragma once

#include <Eigen/Dense>

namespace flexmbd {

class CurvatureTerm {
 public:
  using Vec24 = Eigen::Matrix<double, 24, 1>;
  using Mat24 = Eigen::Matrix<double, 24, 24>;

  // w[0], w[1], w[2]: weights of the element's 8 nodal vectors for r_x, r_xx and d at the
  // point; W: the term's stiffness (N m^2 times m: Gauss weight * L * EI).
  CurvatureTerm(const double w[3][8], double W);

  double curvature(const Vec24& e) const;  // 1/m
  double energy(const Vec24& e) const {
    const double k = curvature(e);
    return 0.5 * W_ * k * k;
  }
  // Adds -dU/de to Q and, when K is not null, c d2U/de2 to K (both blocks of a symmetric K).
  void addForce(const Vec24& e, Vec24& Q, Mat24* K, double c) const;

 private:
  using Vec9 = Eigen::Matrix<double, 9, 1>;
  using Mat9 = Eigen::Matrix<double, 9, 9>;
  // The point's vectors [r_x, r_xx, d] from the element coordinates.
  Vec9 local(const Vec24& e) const;
  // kappa and, when asked, its gradient and Hessian in [r_x, r_xx, d].
  static double kappa(const Vec9& x, Vec9* g, Mat9* H);

  double w_[3][8];
  int used_[8], n_used_ = 0;  // nodal vectors with a nonzero weight
  double W_;
};

}  // namespace flexmbd
