// Natural frequencies of a compiled system, linearized at its consistent initial state: the
// eigenvalues of (N^T K N, N^T M N), N a basis of the null space of Phi_q (test helper).
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "analysis/initial_conditions.h"
#include "assembly/system.h"

namespace flexmbd::test {

// Frequencies (rad/s) above `floor` (1/s^2 on the eigenvalue), ascending.
inline std::vector<double> naturalFrequencies(SystemDae& sys, double floor = 1e-3) {
  State s;
  consistentInitialConditions(sys, s, "klu");
  const int n = sys.numCoordinates(), m = sys.numConstraints();
  sys.evaluate(0, s.q, VecX::Zero(n));
  sys.assembleKkt(VecX::Zero(n), s.lambda, {0, 1, 0, 1});
  const MatX K = MatX(sys.kkt()).topLeftCorner(n, n);
  sys.assembleKkt(VecX::Zero(n), s.lambda, {1, 0, 0, 1});
  const MatX A = MatX(sys.kkt());
  Eigen::ColPivHouseholderQR<MatX> qr(MatX(A.bottomLeftCorner(m, n)).transpose());
  const MatX N = MatX(qr.householderQ()).rightCols(n - qr.rank());
  const MatX Kr = N.transpose() * K * N, Mr = N.transpose() * A.topLeftCorner(n, n) * N;
  Eigen::GeneralizedSelfAdjointEigenSolver<MatX> es(0.5 * (Kr + Kr.transpose()),
                                                    0.5 * (Mr + Mr.transpose()));
  std::vector<double> w;
  for (int i = 0; i < es.eigenvalues().size(); ++i)
    if (es.eigenvalues()[i] > floor) w.push_back(std::sqrt(es.eigenvalues()[i]));
  return w;
}

}  // namespace flexmbd::test
