// Cubic Hermite shape functions of the 2-node ANCF elements on xi = x / L in [0, 1]
// (Shabana 1998; Gerstmayr & Shabana 2006): r(x) = S1 r1 + S2 r1_x + S3 r2 + S4 r2_x.
#pragma once

namespace flexmbd::hermite {

// S_i(xi), with the gradient shape functions scaled by the element length L.
inline void values(double xi, double L, double s[4]) {
  const double x2 = xi * xi, x3 = x2 * xi;
  s[0] = 1 - 3 * x2 + 2 * x3;
  s[1] = L * (xi - 2 * x2 + x3);
  s[2] = 3 * x2 - 2 * x3;
  s[3] = L * (x3 - x2);
}

// dS_i/dx (1/m).
inline void firstDerivatives(double xi, double L, double s[4]) {
  const double x2 = xi * xi;
  s[0] = (6 * x2 - 6 * xi) / L;
  s[1] = 1 - 4 * xi + 3 * x2;
  s[2] = (6 * xi - 6 * x2) / L;
  s[3] = 3 * x2 - 2 * xi;
}

// d2S_i/dx2 (1/m^2).
inline void secondDerivatives(double xi, double L, double s[4]) {
  s[0] = (12 * xi - 6) / (L * L);
  s[1] = (6 * xi - 4) / L;
  s[2] = (6 - 12 * xi) / (L * L);
  s[3] = (6 * xi - 2) / L;
}

}  // namespace flexmbd::hermite
