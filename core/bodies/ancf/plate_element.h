// Strain energy of the 4-node ANCF plate element (4 x [r, r_x, r_y, r_z], 48 coordinates):
// Adini mid-surface (adini.h), bilinear normal director d = r_z. The same structural remedy
// as the beam (beam_element.h): membrane Green strains E_xx, E_yy, 2 E_xy of the mid-surface
// (plane stress, E t / (1 - nu^2), G t) and the Kirchhoff curvatures r_xx.d, r_yy.d, r_xy.d
// (plate stiffness D = E t^3 / (12 (1 - nu^2)) with nu) at 3 x 3 Gauss points; the transverse
// shear r_x.d, r_y.d (k G t) and the director stretch (d.d - 1)/2 (E t) at the four nodes.
#pragma once

#include "bodies/ancf/strain_kernel.h"

namespace flexmbd {

using Vec48 = Eigen::Matrix<double, 48, 1>;
using Mat48 = Eigen::Matrix<double, 48, 48>;

class PlateElement {
 public:
  // dx, dy: element sides (m); thickness t (m); E (Pa), nu.
  PlateElement(double dx, double dy, double t, double E, double nu);

  double energy(const Vec48& e) const { return kernel_.energy(e); }
  void addForce(const Vec48& e, Vec48& Q, Mat48* K, double c) const {
    kernel_.addForce(e, Q, K, c);
  }

 private:
  StrainKernel<16> kernel_;
};

}  // namespace flexmbd
