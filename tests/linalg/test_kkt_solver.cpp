// The KKT solvers on saddle-point matrices of a spring chain: held by one constraint row
// (badly scaled at large or small stiffness, well-posed), and singular ones (a free
// direction, a redundant constraint); and on a plate-like mesh (tests/support/grid_kkt.h).
// References: the chain's statics by hand; singularity by construction (a null vector); the
// mesh's residual.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "linalg/kkt_solver.h"
#include "linalg/suitesparse_memory.h"
#include "support/grid_kkt.h"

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
  // entries near 4e11 N/m, ratio 9e-15 at its load step 7). N = 10 is the dense LU (at most kDenseLimit unknowns),
  // N = 60 KLU's sparse path; each block of the solution against its own size.
  for (const char* name : {"auto", "klu", "umfpack"})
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

TEST(KktSolver, AutoTakesUmfpackForAMeshAndKluForAChain) {
  // "auto" chooses by KLU's estimate of its flops per unknown: a 1D chain fills in little
  // (KLU; the dense LU up to kDenseLimit unknowns), a 2D mesh of 12-unknown nodes a lot
  // (UMFPACK with METIS). Each answer is checked by its residual, |A x - b| against |b|.
  struct Case {
    SparseMatrix A;
    const char* method;
  };
  const std::vector<Case> cases = {{chainKkt(10, 1.0, {{{0, 1.0}}}), "dense"},
                                   {chainKkt(60, 1.0, {{{0, 1.0}}}), "klu"},
                                   {test::gridKkt(16), "umfpack"}};
  for (const Case& c : cases) {
    auto solver = makeKktSolver("auto");
    solver->analyze(c.A);
    EXPECT_STREQ(solver->method(), c.method) << c.A.rows() << " unknowns";
    Eigen::VectorXd b(c.A.rows());
    for (int i = 0; i < b.size(); ++i) b[i] = std::sin(0.37 * i) + (i % 7 == 0 ? 1.0 : 0.0);
    // Twice, as an integrator refactors: the second factorization reuses the analysis (and,
    // for UMFPACK, blocks of the memory cache).
    for (int pass = 0; pass < 2; ++pass) {
      ASSERT_TRUE(solver->factorize(c.A)) << c.method;
      Eigen::VectorXd x = b;
      solver->solve(x);
      EXPECT_LT((c.A * x - b).norm(), 1e-10 * b.norm()) << c.method << " pass " << pass;
    }
  }
}

TEST(KktSolver, UmfpackFactorsTheMeshAsKluDoes) {
  // The same mesh matrix by "umfpack" (AMD), "auto" (UMFPACK, METIS) and "klu": the three
  // solutions agree to round-off of the matrix's condition (K's eigenvalues span 1 to about
  // 2e3, the constraint rows are of order 1).
  const SparseMatrix A = test::gridKkt(12);
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), -1.0, 2.0);
  std::vector<Eigen::VectorXd> x;
  for (const char* name : {"klu", "umfpack", "auto"}) {
    auto solver = makeKktSolver(name);
    solver->analyze(A);
    ASSERT_TRUE(solver->factorize(A)) << name;
    x.push_back(b);
    solver->solve(x.back());
  }
  EXPECT_LT((x[1] - x[0]).norm(), 1e-10 * x[0].norm());
  EXPECT_LT((x[2] - x[0]).norm(), 1e-10 * x[0].norm());
}

TEST(SuiteSparseMemory, FreedBlocksWaitForTheNextFactorizationAndGoWithTheSolver) {
  // A factorization's blocks return to the cache when the next one replaces them, and the
  // cache is emptied when the solver goes.
  const SparseMatrix A = test::gridKkt(12);
  {
    auto solver = makeKktSolver("umfpack");
    solver->analyze(A);
    ASSERT_TRUE(solver->factorize(A));
    ASSERT_TRUE(solver->factorize(A));  // the first factorization's blocks freed
    EXPECT_GT(suitesparse_memory::cachedBytes(), 0u);
  }
  EXPECT_EQ(suitesparse_memory::cachedBytes(), 0u);
}

}  // namespace
}  // namespace flexmbd
