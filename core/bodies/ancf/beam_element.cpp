#include "bodies/ancf/beam_element.h"

#include <algorithm>

#include "bodies/ancf/hermite.h"
#include "math/gauss_legendre.h"

namespace flexmbd {

namespace {

using Vec3 = Eigen::Vector3d;

// Quadrature on [0, 1]: the n-point Gauss-Legendre rule, or for n = 0 the two end points
// (Lobatto / trapezoid), where the directors are nodal values.
void quadrature(int n, double* x, double* w) {
  if (n == 0) {
    x[0] = 0, x[1] = 1, w[0] = w[1] = 0.5;
    return;
  }
  gauss::onUnit(n, x, w);
}

// Nodal vector indices: node 1 = r 0, r_x 1, r_y 2, r_z 3; node 2 = 4..7.
struct Interp {
  double rx[8] = {}, rxx[8] = {}, d1[8] = {}, d2[8] = {}, d1x[8] = {}, d2x[8] = {};
};

Interp interpolation(double xi, double L) {
  Interp f;
  double s1[4], s2[4];
  hermite::firstDerivatives(xi, L, s1);
  hermite::secondDerivatives(xi, L, s2);
  const int centre[4] = {0, 1, 4, 5};
  for (int i = 0; i < 4; ++i) f.rx[centre[i]] = s1[i], f.rxx[centre[i]] = s2[i];
  f.d1[2] = 1 - xi, f.d1[6] = xi;
  f.d2[3] = 1 - xi, f.d2[7] = xi;
  f.d1x[2] = -1 / L, f.d1x[6] = 1 / L;
  f.d2x[3] = -1 / L, f.d2x[7] = 1 / L;
  return f;
}

}  // namespace

BeamElement::BeamElement(double L, const BeamSection& sec) : L_(L) {
  double x[5], w[5];
  // Adds the term c_0 u_0.v_0 (+ c_1 u_1.v_1) + s0 at each of n Gauss points.
  auto add = [&](int n, double k, double s0, auto&& fill) {
    quadrature(n, x, w);
    for (int g = 0; g < (n == 0 ? 2 : n); ++g) {
      const Interp f = interpolation(x[g], L);
      Term t;
      t.s0 = s0;
      t.weight = w[g] * L * k;
      fill(f, t);
      kernel_.add(t);
    }
  };
  auto copy = [](const double* from, double* to, double c = 1.0) {
    for (int i = 0; i < 8; ++i) to[i] = c * from[i];
  };
  // Elastic line: axial strain (5 points, exact).
  add(5, sec.EA, -0.5, [&](const Interp& f, Term& t) { copy(f.rx, t.a[0], 0.5), copy(f.rx, t.b[0]); });
  // Curvatures r_xx . d / (|d| |r_x|) (curvature_term.h) at 4 Gauss points: towards the
  // width d1 (E Iz) and towards d2 (E Iy).
  quadrature(4, x, w);
  for (int g = 0; g < 4; ++g) {
    const Interp f = interpolation(x[g], L);
    for (int c = 0; c < 2; ++c) {
      double wk[3][8];
      copy(f.rx, wk[0]), copy(f.rxx, wk[1]), copy(c == 0 ? f.d1 : f.d2, wk[2]);
      bending_.emplace_back(wk, w[g] * L * (c == 0 ? sec.EIz : sec.EIy));
    }
  }
  // Torsion (d2_x . d1 - d1_x . d2) / 2.
  add(2, sec.GJ, 0.0, [&](const Interp& f, Term& t) {
    t.products = 2;
    copy(f.d2x, t.a[0], 0.5), copy(f.d1, t.b[0]);
    copy(f.d1x, t.a[1], -0.5), copy(f.d2, t.b[1]);
  });
  // Shear and cross-section strains at the two nodes only (Lobatto), where the directors are
  // nodal values: inside an element the linearly interpolated directors shrink and lag the
  // cubic centreline under large rotations, and penalizing that locks (shear and thickness
  // locking: a 3-element seed cantilever came out 20 % too stiff with 3 Gauss points). The
  // shear terms hold the nodal directors normal to the tangent; bending never sees them, so
  // the beam bends as Euler-Bernoulli.
  add(0, sec.kGA, 0.0, [&](const Interp& f, Term& t) { copy(f.rx, t.a[0]), copy(f.d1, t.b[0]); });
  add(0, sec.kGA, 0.0, [&](const Interp& f, Term& t) { copy(f.rx, t.a[0]), copy(f.d2, t.b[0]); });
  add(0, sec.EA, -0.5, [&](const Interp& f, Term& t) { copy(f.d1, t.a[0], 0.5), copy(f.d1, t.b[0]); });
  add(0, sec.EA, -0.5, [&](const Interp& f, Term& t) { copy(f.d2, t.a[0], 0.5), copy(f.d2, t.b[0]); });
  add(0, sec.GA, 0.0, [&](const Interp& f, Term& t) { copy(f.d1, t.a[0]), copy(f.d2, t.b[0]); });
}

}  // namespace flexmbd
