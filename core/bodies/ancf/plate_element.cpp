#include "bodies/ancf/plate_element.h"

#include "bodies/ancf/adini.h"
#include "math/gauss_legendre.h"

namespace flexmbd {

PlateElement::PlateElement(double dx, double dy, double t, double E, double nu) {
  using Term = StrainKernel<16>::Term;
  const double a = dx / 2, b = dy / 2, G = E / (2 * (1 + nu));
  const double C = E * t / (1 - nu * nu), D = E * t * t * t / (12 * (1 - nu * nu));
  const auto& gp = gauss::kPoints[3];
  const auto& gw = gauss::kWeights[3];
  // Area element dA = a b dxi deta.
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      adini::Derivs w[16];
      adini::midSurface(gp[i], gp[j], a, b, w);
      double dir[16] = {};
      for (int c = 0; c < 4; ++c) dir[4 * c + 3] = adini::bilinear(c, gp[i], gp[j]);
      const double dA = gw[i] * gw[j] * a * b;
      // Membrane: (E_xx + E_yy) and (E_xx - E_yy) carry plane stress with nu; 2 E_xy with G.
      for (int sign : {1, -1}) {
        Term t2;
        t2.products = 2;
        for (int k = 0; k < 16; ++k) {
          t2.a[0][k] = 0.5 * w[k].x, t2.b[0][k] = w[k].x;
          t2.a[1][k] = 0.5 * sign * w[k].y, t2.b[1][k] = w[k].y;
        }
        t2.s0 = sign == 1 ? -1.0 : 0.0;
        t2.weight = dA * C * (sign == 1 ? (1 + nu) / 2 : (1 - nu) / 2);
        kernel_.add(t2);
      }
      Term sh;
      for (int k = 0; k < 16; ++k) sh.a[0][k] = w[k].x, sh.b[0][k] = w[k].y;
      sh.weight = dA * G * t;
      kernel_.add(sh);
      // Bending: (k_xx + k_yy), (k_xx - k_yy) and k_xy, with k_ab = r_ab . d.
      for (int sign : {1, -1}) {
        Term kb;
        kb.products = 2;
        for (int k = 0; k < 16; ++k) {
          kb.a[0][k] = w[k].xx, kb.b[0][k] = dir[k];
          kb.a[1][k] = sign * w[k].yy, kb.b[1][k] = dir[k];
        }
        kb.weight = dA * D * (sign == 1 ? (1 + nu) / 2 : (1 - nu) / 2);
        kernel_.add(kb);
      }
      Term kxy;
      for (int k = 0; k < 16; ++k) kxy.a[0][k] = w[k].xy, kxy.b[0][k] = dir[k];
      kxy.weight = dA * 2 * (1 - nu) * D;
      kernel_.add(kxy);
    }
  // Nodal terms: transverse shear and director stretch, each corner a quarter of the area.
  const double nodal = a * b;  // 4 a b / 4
  for (int c = 0; c < 4; ++c) {
    adini::Derivs w[16];
    adini::midSurface(adini::cornerXi(c), adini::cornerEta(c), a, b, w);
    for (int axis = 0; axis < 2; ++axis) {
      Term s;
      for (int k = 0; k < 16; ++k) s.a[0][k] = axis == 0 ? w[k].x : w[k].y;
      s.b[0][4 * c + 3] = 1.0;
      s.weight = nodal * 5.0 / 6.0 * G * t;
      kernel_.add(s);
    }
    Term st;
    st.a[0][4 * c + 3] = 0.5, st.b[0][4 * c + 3] = 1.0;
    st.s0 = -0.5;
    st.weight = nodal * E * t;
    kernel_.add(st);
  }
}

}  // namespace flexmbd
