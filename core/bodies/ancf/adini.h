// Shape functions of the 4-node ANCF plate's mid-surface (Dmitrochenko & Pogorelov 2003):
// the 12-term Adini (ACM) rectangle, r(x, y) = sum_c N_c r_c + N_xc r_x,c + N_yc r_y,c, on an
// element of half-sides a (x) and b (y), xi = x / a, eta = y / b in [-1, 1], corners
// c = 0..3 at (-1, -1), (1, -1), (1, 1), (-1, 1). The normal director r_z is bilinear.
#pragma once

namespace flexmbd::adini {

// Corner signs.
inline double cornerXi(int c) { return (c == 1 || c == 2) ? 1.0 : -1.0; }
inline double cornerEta(int c) { return c >= 2 ? 1.0 : -1.0; }

// Derivatives of one interpolated field with respect to x and y.
struct Derivs {
  double v = 0, x = 0, y = 0, xx = 0, yy = 0, xy = 0;
};

// Weights of the 16 nodal vectors (corner c: 4c + 0 r, +1 r_x, +2 r_y, +3 r_z) in the
// mid-surface position and its derivatives at (xi, eta).
inline void midSurface(double xi, double eta, double a, double b, Derivs w[16]) {
  for (int i = 0; i < 16; ++i) w[i] = Derivs{};
  for (int c = 0; c < 4; ++c) {
    const double xs = cornerXi(c), es = cornerEta(c);
    const double x0 = xi * xs, e0 = eta * es;
    // N = (1 + x0)(1 + e0)(2 + x0 + e0 - x0^2 - e0^2) / 8 and its partials in (x0, e0).
    const double Q = 2 + x0 + e0 - x0 * x0 - e0 * e0;
    const double P = Q + (1 + x0) * (1 - 2 * x0), R = Q + (1 + e0) * (1 - 2 * e0);
    const double f = (1 + x0) * (1 + e0) * Q / 8;
    const double fx = (1 + e0) * P / 8, fe = (1 + x0) * R / 8;
    const double fxx = -6 * x0 * (1 + e0) / 8, fee = -6 * e0 * (1 + x0) / 8;
    const double fxe = (P + (1 + e0) * (1 - 2 * e0)) / 8;
    Derivs& n = w[4 * c];
    n.v = f;
    n.x = xs * fx / a, n.y = es * fe / b;
    n.xx = fxx / (a * a), n.yy = fee / (b * b), n.xy = xs * es * fxe / (a * b);
    // g(x0, e0) = (1 + x0)^2 (x0 - 1)(1 + e0) / 8; N_x = a xs g(x0, e0), N_y = b es g(e0, x0).
    auto g = [](double p, double q, double& v, double& gp, double& gq, double& gpp, double& gpq) {
      v = (1 + p) * (1 + p) * (p - 1) * (1 + q) / 8;
      gp = (1 + p) * (3 * p - 1) * (1 + q) / 8;
      gq = (1 + p) * (1 + p) * (p - 1) / 8;
      gpp = (6 * p + 2) * (1 + q) / 8;
      gpq = (1 + p) * (3 * p - 1) / 8;
    };
    double v, gp, gq, gpp, gpq;
    g(x0, e0, v, gp, gq, gpp, gpq);
    Derivs& nx = w[4 * c + 1];
    nx.v = a * xs * v;
    nx.x = gp, nx.y = a * xs * es * gq / b;
    nx.xx = xs * gpp / a, nx.yy = 0, nx.xy = es * gpq / b;
    g(e0, x0, v, gp, gq, gpp, gpq);
    Derivs& ny = w[4 * c + 2];
    ny.v = b * es * v;
    ny.y = gp, ny.x = b * es * xs * gq / a;
    ny.yy = es * gpp / b, ny.xx = 0, ny.xy = xs * gpq / a;
  }
}

// Bilinear weight of corner c's director r_z at (xi, eta).
inline double bilinear(int c, double xi, double eta) {
  return (1 + xi * cornerXi(c)) * (1 + eta * cornerEta(c)) / 4;
}

}  // namespace flexmbd::adini
