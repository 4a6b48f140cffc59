// Strain energy of the fully parameterized ANCF beam element: 2 nodes x [r, r_x, r_y, r_z]
// (24 coordinates; Shabana & Yakoub 2001). The centreline r(x) is cubic Hermite in (r, r_x);
// the cross-section directors d1 = r_y (width) and d2 = r_z (height) are linear in x.
//
// An Euler-Bernoulli beam: bending is measured on the centreline, and the shear strains only
// hold the directors normal to the tangent at the nodes (a tip-loaded cantilever deflects
// P L^3 / (3 EI) even at L/h = 2, where Timoshenko adds 19.5 %).
//
// Locking remedies: the elastic line approach (Gerstmayr & Shabana 2006) against Poisson
// locking, and nodal (Lobatto) integration of the shear and cross-section strains against
// shear and thickness locking. Axial strain and the two bending curvatures come from the
// centreline,
//   eps = (r_x.r_x - 1) / 2,  kappa_1 = r_xx.d1 / (|d1| |r_x|),  kappa_2 = r_xx.d2 / (|d2| |r_x|),
// with stiffnesses EA, E Iz, E Iy (the curvatures on unit directors: curvature_term.h says
// why); the remaining Green-Lagrange components are evaluated on the centreline, where the
// deformation gradient is exactly [r_x, r_y, r_z]:
//   shear 2 E_xy = r_x.d1, 2 E_xz = r_x.d2 (k G A),
//   cross-section E_yy = (d1.d1 - 1)/2, E_zz = (d2.d2 - 1)/2 (E A), 2 E_yz = d1.d2 (G A),
// these at the two nodes only,
// and torsion tau = (d2_x.d1 - d1_x.d2) / 2 (G J). The Poisson coupling between E_xx and the
// cross-section strains, which a linear cross-section cannot represent and which makes the
// naive continuum element too stiff in bending by (1 - nu) / ((1 + nu)(1 - 2 nu)), is dropped.
// Every strain but the curvatures is a sum of dot products of vectors linear in the
// coordinates, so forces and the analytic tangent follow from one generic kernel
// (strain_kernel.h); the curvatures have their own exact gradient and Hessian.
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "bodies/ancf/curvature_term.h"
#include "bodies/ancf/strain_kernel.h"

namespace flexmbd {

using Vec24 = Eigen::Matrix<double, 24, 1>;
using Mat24 = Eigen::Matrix<double, 24, 24>;

struct BeamSection {
  double EA = 1, EIy = 1, EIz = 1, GJ = 1, kGA = 1, GA = 1;
};

class BeamElement {
 public:
  BeamElement(double L, const BeamSection& s);

  double energy(const Vec24& e) const {
    double U = kernel_.energy(e);
    for (const CurvatureTerm& t : bending_) U += t.energy(e);
    return U;
  }
  // Adds -dU/de to Q and, when K is not null, c * d2U/de2 to K (K symmetric on entry).
  void addForce(const Vec24& e, Vec24& Q, Mat24* K, double c) const {
    kernel_.addForce(e, Q, K, c);
    for (const CurvatureTerm& t : bending_) t.addForce(e, Q, K, c);
  }
  double length() const { return L_; }

 private:
  using Term = StrainKernel<8>::Term;
  double L_;
  StrainKernel<8> kernel_;
  std::vector<CurvatureTerm> bending_;
};

}  // namespace flexmbd
