// The KKT solvers on saddle-point matrices of a spring chain: held by one constraint row
// (badly scaled at large or small stiffness, well-posed), and singular ones (a free
// direction, a redundant constraint). References: the chain's statics by hand; singularity
// by construction (a null vector).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "linalg/kkt_solver.h"

namespace flexmbd {
namespace {

// Stiffness of spring i of the chain: k times an uneven factor in [0.5, 1.5] (uneven, so that
// elimination leaves round-off, not exact zeros).
double springStiffness(double k, int i) { return k * (1 + 0.5 * std::sin(1.3 * i + 0.2)); }

// [K, B^T; B, 0]: N coordinates joined by N - 1 springs (K: null vector all ones) and the
// constraint rows B, each given as (column, coefficient) pairs.
SparseMatrix chainKkt(int N, double k, const std::vector<std::vector<std::pair<int, double>>>& B) {
  const int m = static_cast<int>(B.size());
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i + 1 < N; ++i) {
    const double ki = springStiffness(k, i);
    t.emplace_back(i, i, ki);
    t.emplace_back(i + 1, i + 1, ki);
    t.emplace_back(i, i + 1, -ki);
    t.emplace_back(i + 1, i, -ki);
  }
  for (int r = 0; r < m; ++r)
    for (const auto& [c, v] : B[r]) {
      t.emplace_back(N + r, c, v);
      t.emplace_back(c, N + r, v);
    }
  SparseMatrix A(N + m, N + m);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

TEST(KktSolver, StiffChainHeldByOneConstraintRowIsNotSingular) {
  // The chain held by x_0 = 0 with a force F = 1 N on its last node is well-posed at any k.
  // Reference: every spring carries F, x_i = sum_{j < i} F / k_j, lambda = F. The pivots
  // of the unscaled matrix span about a factor k (the springs next to the constraint's 1):
  // the dense LU's former test (smallest pivot under 1e-14 of the largest) called it singular
  // at k = 1e16 (ratio 1e-16), as it did the stubby ANCF cable of tests/extremes (stiffness
  // entries near 4e11 N/m, ratio 9e-15 at its load step 7). N = 10 is the dense LU (at most 40 unknowns),
  // N = 60 KLU's sparse path; each block of the solution against its own size.
  for (const char* name : {"klu", "umfpack"})
    for (int N : {10, 60})
      for (double k : {1e-6, 1.0, 4e11, 1e16}) {
        const SparseMatrix A = chainKkt(N, k, {{{0, 1.0}}});
        auto solver = makeKktSolver(name);
        solver->analyze(A);
        ASSERT_TRUE(solver->factorize(A)) << name << " N = " << N << " k = " << k;
        Eigen::VectorXd b = Eigen::VectorXd::Zero(N + 1);
        b[N - 1] = 1.0;
        solver->solve(b);
        Eigen::VectorXd x = Eigen::VectorXd::Zero(N);
        for (int i = 1; i < N; ++i) x[i] = x[i - 1] + 1.0 / springStiffness(k, i - 1);
        EXPECT_LT((b.head(N) - x).norm(), 1e-12 * x.norm()) << name << " N = " << N << " k = " << k;
        EXPECT_NEAR(b[N], 1.0, 1e-12) << name << " N = " << N << " k = " << k;
      }
}

TEST(KktSolver, DenseLuStillFindsExactlySingularMatricesWhateverTheirScale) {
  // Singular by construction, at k = 1e-6, 1, 4e11 and 1e16: the chain with no constraint
  // (free translation, null vector [1, ..., 1]); a constraint row given twice, the second a
  // multiple of the first (redundant, null vector [0, ..., 0, 2, -1]); the chain held at both
  // ends by one row, x_0 - x_{N-1} = 0, which the translation satisfies.
  const int N = 10;
  for (double k : {1e-6, 1.0, 4e11, 1e16}) {
    const std::vector<std::pair<const char*, SparseMatrix>> cases = {
        {"free", chainKkt(N, k, {})},
        {"redundant", chainKkt(N, k, {{{0, 0.3}, {1, 0.7}}, {{0, 0.6}, {1, 1.4}}})},
        {"translation left free", chainKkt(N, k, {{{0, 0.3}, {N - 1, -0.3}}})}};
    for (const auto& [what, A] : cases) {
      auto solver = makeKktSolver("klu");
      solver->analyze(A);
      EXPECT_FALSE(solver->factorize(A)) << what << ", k = " << k;
    }
  }
}

}  // namespace
}  // namespace flexmbd
