// Strain energy of the 4-node ANCF plate element (4 x [r, r_x, r_y, r_z], 48 coordinates):
// Adini mid-surface (adini.h), bilinear normal director d = r_z. The same structural remedy
// as the beam (beam_element.h): membrane Green strains E_xx, E_yy, 2 E_xy of the mid-surface
// (plane stress, E t / (1 - nu^2), G t) and the Kirchhoff curvatures r_xx.d, r_yy.d, r_xy.d
// (plate stiffness D = E t^3 / (12 (1 - nu^2)) with nu) at 3 x 3 Gauss points; the transverse
// shear r_x.d, r_y.d (k G t) and the director stretch (d.d - 1)/2 (E t) at the four nodes.
//
// Every strain is a dot product of two vectors that are fixed combinations of the nodal
// vectors, the same weights for the three components. Between the 12 mid-surface nodal
// vectors (r, r_x, r_y of each corner), the tangent is therefore a sum of constant 12 x 12
// weight matrices (one set per integration point, built at construction) times 3 x 3
// coefficients of the configuration; the mid-surface fields never touch a director.
#pragma once

#include <Eigen/Dense>

namespace flexmbd {

using Vec48 = Eigen::Matrix<double, 48, 1>;
using Mat48 = Eigen::Matrix<double, 48, 48>;

class PlateElement {
 public:
  // dx, dy: element sides (m); thickness t (m); E (Pa), nu.
  PlateElement(double dx, double dy, double t, double E, double nu);

  // Strain energy (J) at the element coordinates e.
  double energy(const Vec48& e) const;
  // Adds -dU/de to Q and, when K is not null, c * d2U/de2 to K (K symmetric on entry).
  // Allocates nothing.
  void addForce(const Vec48& e, Vec48& Q, Mat48* K, double c) const;

 private:
  static constexpr int kGauss = 9;                 // 3 x 3 membrane and bending points
  static constexpr int kDirPoints = kGauss + 4;    // ... and the four corners (shear)
  using MidWeights = Eigen::Matrix<double, 12, 1>;  // weights of the 12 mid-surface vectors

  // Membrane at Gauss point g: r_x, r_y = X_mid wxy_[g]; weights (dA E t / (1 - nu^2) and
  // G t) of (E_xx + E_yy), (E_xx - E_yy) and 2 E_xy.
  Eigen::Matrix<double, 12, 2> wxy_[kGauss];
  Eigen::Vector3d w_membrane_[kGauss];

  // Director-coupled strains s_k = (X_mid a_k) . (X_dir delta) at point p (k = 0..2):
  // the curvatures at the Gauss points, the transverse shear at the corners (k = 2 unused).
  struct DirectorPoint {
    Eigen::Matrix<double, 12, 3> a;
    Eigen::Vector3d w;
    Eigen::Vector4d delta;
  };
  DirectorPoint dir_points_[kDirPoints];
  // Weight matrices between mid-surface vectors, upper triangles packed by columns (78
  // entries): per Gauss point wx wx^T, wy wy^T, wx wy^T + wy wx^T, then per pair of corners
  // c <= c' the director-coupled sum_p delta_pc delta_pc' sum_k w_k a_k a_k^T; stored in
  // panels of 6 packed entries. And (strict upper, 66 entries) wx wy^T - wy wx^T per Gauss point.
  static constexpr int kMembraneBasis = 3 * kGauss, kSymBasis = kMembraneBasis + 10;
  Eigen::Matrix<double, 6, kSymBasis> sym_panels_[13];
  Eigen::Matrix<double, 66, kGauss> anti_basis_;
  double w_stretch_;  // director stretch weight at each corner

  struct Scratch;
  double membrane(Scratch& s, bool tangent) const;
  double directorCoupled(Scratch& s, bool tangent) const;
  double directorStretch(Scratch& s, bool tangent) const;
  double evaluate(const Vec48& e, Scratch& s, bool tangent) const;
};

}  // namespace flexmbd
