// A saddle-point matrix with a plate mesh's fill: nodes on a k x k grid, 12 unknowns each (as
// an ANCF plate node), every node coupled to its 8 neighbours by a dense 12 x 12 block, and
// 12 constraint rows holding node 0. K = L (x) S + I, L the grid's 9-point graph Laplacian
// (positive semi-definite) and S a fixed symmetric positive definite 12 x 12 block, so K is
// positive definite and [K, B^T; B, 0] non-singular.
#pragma once

#include <cmath>
#include <vector>

#include "linalg/sparse_pattern.h"

namespace flexmbd::test {

inline SparseMatrix gridKkt(int k) {
  constexpr int d = 12;
  Eigen::MatrixXd S(d, d);
  for (int i = 0; i < d; ++i)
    for (int j = 0; j < d; ++j) S(i, j) = std::cos(0.7 * i + 1.1 * j) + std::cos(0.7 * j + 1.1 * i);
  S = S * S.transpose() + d * Eigen::MatrixXd::Identity(d, d);  // symmetric positive definite
  const int nodes = k * k, n = nodes * d;
  std::vector<Eigen::Triplet<double>> t;
  auto block = [&](int a, int b, double w) {
    for (int i = 0; i < d; ++i)
      for (int j = 0; j < d; ++j) t.emplace_back(a * d + i, b * d + j, w * S(i, j));
  };
  for (int x = 0; x < k; ++x)
    for (int y = 0; y < k; ++y) {
      const int a = x * k + y;
      int degree = 0;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy) {
          if ((dx == 0 && dy == 0) || x + dx < 0 || x + dx >= k || y + dy < 0 || y + dy >= k) continue;
          block(a, (x + dx) * k + y + dy, -1.0);
          ++degree;
        }
      block(a, a, degree);
    }
  for (int i = 0; i < n; ++i) t.emplace_back(i, i, 1.0);
  for (int i = 0; i < d; ++i) {  // node 0 held: rows n + i, columns i
    t.emplace_back(n + i, i, 1.0);
    t.emplace_back(i, n + i, 1.0);
  }
  SparseMatrix A(n + d, n + d);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

}  // namespace flexmbd::test
