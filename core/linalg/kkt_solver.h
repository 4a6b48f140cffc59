// Sparse LU of the saddle-point (KKT) matrix of Eq. (9) and of the implicit integrators'
// Newton matrix, over SuiteSparse. The pattern is analysed once (ordering: KLU's
// BTF + AMD, or UMFPACK's symbolic step); each call factors numerically. With KLU, later
// factorizations reuse the pivot sequence (klu_refactor, no allocation) and fall back to a
// pivoting klu_factor when the reciprocal pivot growth degrades. Systems of at most 40
// unknowns (rigid mechanisms, modal bodies) are factored by a dense LU with partial pivoting
// instead, which is faster than the sparse bookkeeping at that size; it equilibrates rows and
// columns first, so that its singularity test does not depend on their units.
#pragma once

#include <memory>
#include <string>

#include "linalg/sparse_pattern.h"

namespace flexmbd {

class KktSolver {
 public:
  virtual ~KktSolver() = default;
  // Symbolic analysis of the pattern (once).
  virtual void analyze(const SparseMatrix& A) = 0;
  // Numeric factorization of A (same pattern). Returns false when A is singular.
  virtual bool factorize(const SparseMatrix& A) = 0;
  // Solves A x = b in place (b becomes x).
  virtual void solve(Eigen::Ref<Eigen::VectorXd> b) = 0;

  long factorizations() const { return factorizations_; }

 protected:
  long factorizations_ = 0;
};

// name: "klu" or "umfpack". Throws std::invalid_argument for another name.
std::unique_ptr<KktSolver> makeKktSolver(const std::string& name);

}  // namespace flexmbd
