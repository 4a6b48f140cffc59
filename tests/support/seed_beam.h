// The seed's 6.1 scene (Yoon et al. 2009, models/seed-modal-beam.json): its analytic
// reference (test helper).
#pragma once

#include <cmath>

namespace flexmbd::test {

// Mid-span deflection of a simply supported Euler-Bernoulli beam under P sin(W t) at
// mid-span, from rest: modal superposition over the odd modes (the even ones have a node
// there), q_n = F_n / (w_n^2 - W^2) (sin W t - W / w_n sin w_n t), F_n = 2 P sin(n pi / 2) / (rho A L).
inline double simplySupportedMidspan(double t) {
  const double P = 100, W = 20, L = 2, EI = 207e9 * 0.1 * std::pow(0.01, 3) / 12, rhoA = 7.7;
  double w = 0;
  for (int n = 1; n < 200; n += 2) {
    const double wn = std::pow(n * M_PI / L, 2) * std::sqrt(EI / rhoA);
    const double Fn = 2 * P * std::sin(n * M_PI / 2) / (rhoA * L);
    w += std::sin(n * M_PI / 2) * Fn / (wn * wn - W * W) * (std::sin(W * t) - W / wn * std::sin(wn * t));
  }
  return w;
}

}  // namespace flexmbd::test
