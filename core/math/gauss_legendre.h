// The one Gauss-Legendre table: n-point rules, n = 1..5, exact for polynomials of degree
// 2n - 1 (Abramowitz & Stegun, Table 25.4: abscissae and weights to 16 digits).
#pragma once

#include <stdexcept>

namespace flexmbd::gauss {

// Abscissae on [-1, 1] (ascending) and weights (summing to 2) of the n-point rule.
inline constexpr double kPoints[6][5] = {
    {},
    {0.0},
    {-0.5773502691896258, 0.5773502691896258},
    {-0.7745966692414834, 0.0, 0.7745966692414834},
    {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526},
    {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640}};
inline constexpr double kWeights[6][5] = {
    {},
    {2.0},
    {1.0, 1.0},
    {0.5555555555555556, 0.8888888888888888, 0.5555555555555556},
    {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538},
    {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
     0.2369268850561891}};

// The n-point rule on [-1, 1]: x[i], w[i] for i < n. Throws std::invalid_argument unless
// 1 <= n <= 5.
inline void onSymmetric(int n, double* x, double* w) {
  if (n < 1 || n > 5) throw std::invalid_argument("Gauss-Legendre rule with 1 to 5 points");
  for (int i = 0; i < n; ++i) x[i] = kPoints[n][i], w[i] = kWeights[n][i];
}

// The n-point rule mapped to [0, 1]: x -> (x + 1) / 2, weights summing to 1.
inline void onUnit(int n, double* x, double* w) {
  onSymmetric(n, x, w);
  for (int i = 0; i < n; ++i) x[i] = 0.5 * (x[i] + 1), w[i] *= 0.5;
}

}  // namespace flexmbd::gauss
