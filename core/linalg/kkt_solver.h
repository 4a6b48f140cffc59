// Sparse LU of the saddle-point (KKT) matrix of Eq. (9) and of the implicit integrators'
// Newton matrix, over SuiteSparse. The pattern is analysed once (ordering: KLU's
// BTF + AMD, or UMFPACK's symbolic step with AMD or METIS); each call factors numerically.
// With KLU, later factorizations reuse the pivot sequence (klu_refactor, no allocation) and
// fall back to a pivoting klu_factor when the reciprocal pivot growth degrades. Systems of at most 40
// unknowns (rigid mechanisms, modal bodies) are factored by a dense LU with partial pivoting
// instead, which is faster than the sparse bookkeeping at that size; it equilibrates rows and
// columns first, so that its singularity test does not depend on their units. Rows held at
// zero (joint rows turned off) are taken out of the matrix before it is factored.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "linalg/sparse_pattern.h"

namespace flexmbd {

class KktSolver {
 public:
  virtual ~KktSolver();
  // Symbolic analysis of the pattern (once). The rows and columns `held` (ascending; their
  // unknowns held at zero, as joint rows turned off are) are left out of the factorization:
  // A's other rows and columns are factored, and x is 0 there.
  void analyze(const SparseMatrix& A, const std::vector<int>& held = {});
  // Numeric factorization of A (same pattern). Returns false when A is singular.
  bool factorize(const SparseMatrix& A);
  // Solves A x = b in place (b becomes x).
  void solve(Eigen::Ref<Eigen::VectorXd> b);

  long factorizations() const { return factorizations_; }
  // The method in use after analyze: "dense", "klu" or "umfpack".
  virtual const char* method() const = 0;

 protected:
  virtual void analyzeKept(const SparseMatrix& A) = 0;
  virtual bool factorizeKept(const SparseMatrix& A) = 0;
  virtual void solveKept(Eigen::Ref<Eigen::VectorXd> b) = 0;
  long factorizations_ = 0;

 private:
  // The kept part of A when rows are held (empty held_: A itself).
  std::vector<int> held_;
  std::vector<int> kept_;    // kept row -> row of A
  std::vector<int> source_;  // value of kept_A_ -> value of A
  SparseMatrix kept_A_;
  Eigen::VectorXd kept_b_;
};

// Systems of at most this many unknowns are factored by the dense LU. On a revolute chain's
// matrix KLU is already faster from 26 unknowns (3.7 against 4.2 us; 39 unknowns: 7.0
// against 9.7 us; docs/benchmarks.md, "Linear solver"), but KLU reports only exactly zero
// pivots: with a limit of 24 it factored the free stubby cable of tests/extremes (30
// unknowns, singular) without complaint. The dense LU's scaled pivot test is kept for them.
constexpr int kDenseLimit = 40;

// Above this many floating-point operations per unknown in KLU's estimate of its
// factorization, "auto" factors with UMFPACK and a METIS ordering instead of KLU (measured:
// a 1D chain of bodies or beam elements needs 150 to 450 and is faster with KLU; an 8 x 8
// ANCF plate needs 2e4 and is 25 % faster with UMFPACK, a 32 x 32 plate 3.5x).
constexpr double kMultifrontalFlops = 5000;

// name: "auto" (the default: KLU or UMFPACK by the fill, see kMultifrontalFlops), "klu"
// (KLU, and the dense LU up to dense_limit unknowns) or "umfpack" (UMFPACK, AMD ordering).
// Throws std::invalid_argument for another name.
std::unique_ptr<KktSolver> makeKktSolver(const std::string& name, int dense_limit = kDenseLimit);

}  // namespace flexmbd
