#include "linalg/kkt_solver.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include <dlfcn.h>
#include <klu.h>
#include <umfpack.h>

#include "linalg/suitesparse_memory.h"
#include <Eigen/LU>

namespace flexmbd {

namespace {

class KluSolver final : public KktSolver {
 public:
  explicit KluSolver(int dense_limit = kDenseLimit) : dense_limit_(dense_limit) {
    klu_defaults(&common_);
  }
  ~KluSolver() override {
    if (numeric_) klu_free_numeric(&numeric_, &common_);
    if (symbolic_) klu_free_symbolic(&symbolic_, &common_);
  }

  void analyzeKept(const SparseMatrix& A) override {
    if (symbolic_) klu_free_symbolic(&symbolic_, &common_);
    if (numeric_) klu_free_numeric(&numeric_, &common_);
    empty_ = A.rows() == 0;  // a model without coordinates: nothing to factor
    if (empty_) return;
    // Small systems (rigid mechanisms, modal bodies): a dense LU with partial pivoting is
    // faster than KLU's sparse bookkeeping at this size.
    dense_ = A.rows() <= dense_limit_;
    if (dense_) {
      D_ = Eigen::MatrixXd::Zero(A.rows(), A.cols());
      lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(A.rows());
      x_ = Eigen::VectorXd::Zero(A.rows());
      row_scale_ = Eigen::VectorXd::Ones(A.rows());
      col_scale_ = Eigen::VectorXd::Ones(A.cols());
      return;
    }
    symbolic_ = klu_analyze(static_cast<int>(A.rows()), const_cast<int*>(A.outerIndexPtr()),
                            const_cast<int*>(A.innerIndexPtr()), &common_);
    if (!symbolic_) throw std::runtime_error("KLU: symbolic analysis failed");
  }

  bool factorizeKept(const SparseMatrix& A) override {
    if (empty_) return true;
    if (dense_) return factorizeDense(A);
    int* Ap = const_cast<int*>(A.outerIndexPtr());
    int* Ai = const_cast<int*>(A.innerIndexPtr());
    double* Ax = const_cast<double*>(A.valuePtr());
    // Reuse the pivot sequence while it stays well conditioned (pivot growth checked on every
    // 8th refactorization: the check costs a fifth of a refactorization).
    if (numeric_ && klu_refactor(Ap, Ai, Ax, symbolic_, numeric_, &common_)) {
      if (++refactors_ % 8 != 0) return true;
      if (klu_rgrowth(Ap, Ai, Ax, symbolic_, numeric_, &common_) &&
          common_.rgrowth > 1e-3 * rgrowth_full_)
        return true;
    }
    if (numeric_) klu_free_numeric(&numeric_, &common_);
    numeric_ = klu_factor(Ap, Ai, Ax, symbolic_, &common_);
    if (!numeric_ || common_.status == KLU_SINGULAR) return false;
    klu_rgrowth(Ap, Ai, Ax, symbolic_, numeric_, &common_);
    rgrowth_full_ = common_.rgrowth;
    return true;
  }

  const char* method() const override { return dense_ ? "dense" : "klu"; }

  // Floating-point operations of the factorization per unknown, as KLU's symbolic analysis
  // estimates them (AMD's count); 0 on the dense path.
  double flopsPerUnknown() const {
    return symbolic_ ? symbolic_->est_flops / std::max(1, symbolic_->n) : 0.0;
  }

  void solveKept(Eigen::Ref<Eigen::VectorXd> b) override {
    if (empty_) return;
    if (dense_) {
      // A = R^-1 S C^-1: x = C S^-1 R b.
      b.array() *= row_scale_.array();
      x_ = lu_.solve(b);
      b.array() = x_.array() * col_scale_.array();
      return;
    }
    klu_solve(symbolic_, numeric_, static_cast<int>(b.size()), 1, b.data(), &common_);
  }

 private:
  // The dense path: S = R A C equilibrated (R scales every row to a largest magnitude of 1,
  // then C every column, as LAPACK's dgeequ), S = P^-1 L U with partial pivoting. Singular
  // when a pivot of S is at most kSingularPivot: the entries of S are at most 1 and each
  // column reaches 1, so the test does not depend on the units of the rows and columns (a
  // stiffness of 4e11 N/m next to a constraint row of 1). An exactly singular A (a free
  // direction, a redundant constraint) stays singular under any scaling; its pivot is round-off
  // of S, about 1e-16.
  bool factorizeDense(const SparseMatrix& A) {
    D_.setZero();
    for (int j = 0; j < A.outerSize(); ++j)
      for (SparseMatrix::InnerIterator it(A, j); it; ++it) D_(it.row(), j) = it.value();
    const Eigen::Index n = D_.rows();
    for (Eigen::Index i = 0; i < n; ++i) {
      const double m = D_.row(i).cwiseAbs().maxCoeff();
      if (!(m > 0) || !std::isfinite(m)) return false;  // a zero (or non-finite) row
      row_scale_[i] = 1.0 / m;
      D_.row(i) *= row_scale_[i];
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      const double m = D_.col(j).cwiseAbs().maxCoeff();
      if (!(m > 0) || !std::isfinite(m)) return false;  // a zero (or non-finite) column
      col_scale_[j] = 1.0 / m;
      D_.col(j) *= col_scale_[j];
    }
    lu_.compute(D_);
    return lu_.matrixLU().diagonal().cwiseAbs().minCoeff() > kSingularPivot;
  }

  klu_common common_;
  klu_symbolic* symbolic_ = nullptr;
  klu_numeric* numeric_ = nullptr;
  double rgrowth_full_ = 1.0;
  long refactors_ = 0;
  bool empty_ = false;
  // Dense path for systems up to dense_limit_ unknowns.
  int dense_limit_;
  // Smallest pivot of the equilibrated matrix that is not singular: above the round-off of
  // an exactly singular one (measured 4e-16 at most, tests/linalg/test_kkt_solver.cpp), far
  // below the pivots of well-posed ones (measured 1e-6 at least over the test suite: a chain
  // of masses from 1e3 to 1e6 kg; 0.05 for the stubby ANCF cable).
  static constexpr double kSingularPivot = 1e-12;
  bool dense_ = false;
  Eigen::MatrixXd D_;
  Eigen::VectorXd x_, row_scale_, col_scale_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

// UMFPACK: a multifrontal LU whose frontal matrices are updated by BLAS's dense kernels. Its
// symbolic analysis is done once; every factorization is numeric. Solves do no iterative
// refinement (the Newton iteration refines), into workspace allocated at analysis; without
// refinement UMFPACK does not read A in a solve (A_ is passed as its interface asks).
class UmfpackSolver final : public KktSolver {
 public:
  explicit UmfpackSolver(int ordering) {
    umfpack_di_defaults(control_);
    control_[UMFPACK_IRSTEP] = 0;
    control_[UMFPACK_ORDERING] = ordering;
  }
  ~UmfpackSolver() override { release(); }
  const char* method() const override { return "umfpack"; }

  void analyzeKept(const SparseMatrix& A) override {
    release();
    empty_ = A.rows() == 0;
    if (empty_) return;
    const int n = static_cast<int>(A.rows());
    const int status = umfpack_di_symbolic(n, n, A.outerIndexPtr(), A.innerIndexPtr(),
                                           A.valuePtr(), &symbolic_, control_, info_);
    if (status != UMFPACK_OK) throw std::runtime_error("UMFPACK: symbolic analysis failed");
    x_ = Eigen::VectorXd::Zero(n);
    wi_.assign(n, 0);
    w_ = Eigen::VectorXd::Zero(n);
  }
  bool factorizeKept(const SparseMatrix& A) override {
    if (empty_) return true;
    if (numeric_) umfpack_di_free_numeric(&numeric_);
    const int status = umfpack_di_numeric(A.outerIndexPtr(), A.innerIndexPtr(), A.valuePtr(),
                                          symbolic_, &numeric_, control_, info_);
    A_ = &A;
    return status == UMFPACK_OK;  // UMFPACK_WARNING_singular_matrix is not OK
  }
  void solveKept(Eigen::Ref<Eigen::VectorXd> b) override {
    if (empty_) return;
    umfpack_di_wsolve(UMFPACK_A, A_->outerIndexPtr(), A_->innerIndexPtr(), A_->valuePtr(),
                      x_.data(), b.data(), numeric_, control_, info_, wi_.data(), w_.data());
    b = x_;
  }

 private:
  void release() {
    if (numeric_) umfpack_di_free_numeric(&numeric_);
    if (symbolic_) umfpack_di_free_symbolic(&symbolic_);
  }
  double control_[UMFPACK_CONTROL];
  double info_[UMFPACK_INFO];
  void* symbolic_ = nullptr;
  void* numeric_ = nullptr;
  const SparseMatrix* A_ = nullptr;
  Eigen::VectorXd x_, w_;
  std::vector<int> wi_;
  bool empty_ = false;
};

// The default: KLU (dense up to kDenseLimit unknowns), or UMFPACK with a nested-dissection
// ordering (METIS) when KLU's symbolic analysis foresees at least kMultifrontalFlops
// operations per unknown. Meshes of plates and solids fill in far more than chains of bodies
// and beams do; there a multifrontal LU, whose dense fronts run in BLAS, factors several
// times faster than KLU's left-looking kernel (docs/benchmarks.md, "Linear solver").
class AutoSolver final : public KktSolver {
 public:
  const char* method() const override { return umfpack_ ? umfpack_->method() : klu_.method(); }
  void analyzeKept(const SparseMatrix& A) override {
    umfpack_.reset();
    klu_.analyzeKept(A);
    if (klu_.flopsPerUnknown() >= kMultifrontalFlops) {
      umfpack_ = std::make_unique<UmfpackSolver>(UMFPACK_ORDERING_METIS);
      umfpack_->analyzeKept(A);
    }
  }
  bool factorizeKept(const SparseMatrix& A) override {
    return umfpack_ ? umfpack_->factorizeKept(A) : klu_.factorizeKept(A);
  }
  void solveKept(Eigen::Ref<Eigen::VectorXd> b) override {
    umfpack_ ? umfpack_->solveKept(b) : klu_.solveKept(b);
  }

 private:
  KluSolver klu_;
  std::unique_ptr<UmfpackSolver> umfpack_;
};

}  // namespace

// SuiteSparse's cached blocks go back to the system with the solver that used them.
KktSolver::~KktSolver() { suitesparse_memory::trim(); }

void KktSolver::analyze(const SparseMatrix& A, const std::vector<int>& held) {
  held_ = held;
  if (held_.empty()) return analyzeKept(A);
  // The kept rows and columns, renumbered; the kept values, with where each is in A.
  std::vector<int> index(A.rows(), -1);
  kept_.clear();
  for (int i = 0, h = 0; i < A.rows(); ++i) {
    if (h < static_cast<int>(held_.size()) && held_[h] == i) {
      ++h;
      continue;
    }
    index[i] = static_cast<int>(kept_.size());
    kept_.push_back(i);
  }
  const int nk = static_cast<int>(kept_.size());
  source_.clear();
  std::vector<std::vector<std::pair<int, int>>> columns(nk);  // (kept row, value of A)
  for (int j = 0; j < A.outerSize(); ++j) {
    if (index[j] < 0) continue;
    for (SparseMatrix::InnerIterator it(A, j); it; ++it)
      if (index[it.row()] >= 0)
        columns[index[j]].push_back({index[it.row()], static_cast<int>(&it.value() - A.valuePtr())});
  }
  kept_A_.resize(nk, nk);
  std::vector<int> sizes(nk);
  for (int j = 0; j < nk; ++j) sizes[j] = static_cast<int>(columns[j].size());
  kept_A_.reserve(sizes);
  for (int j = 0; j < nk; ++j)
    for (const auto& [row, value] : columns[j]) kept_A_.insert(row, j) = 0.0;
  kept_A_.makeCompressed();
  // Column by column, the kept entries in A's order (rows ascending in both).
  for (int j = 0; j < nk; ++j)
    for (const auto& [row, value] : columns[j]) source_.push_back(value);
  kept_b_ = Eigen::VectorXd::Zero(nk);
  analyzeKept(kept_A_);
}

bool KktSolver::factorize(const SparseMatrix& A) {
  ++factorizations_;
  if (held_.empty()) return factorizeKept(A);
  double* x = kept_A_.valuePtr();
  const double* a = A.valuePtr();
  for (size_t k = 0; k < source_.size(); ++k) x[k] = a[source_[k]];
  return factorizeKept(kept_A_);
}

void KktSolver::solve(Eigen::Ref<Eigen::VectorXd> b) {
  if (held_.empty()) return solveKept(b);
  for (size_t i = 0; i < kept_.size(); ++i) kept_b_[i] = b[kept_[i]];
  solveKept(kept_b_);
  for (int h : held_) b[h] = 0.0;
  for (size_t i = 0; i < kept_.size(); ++i) b[kept_[i]] = kept_b_[i];
}

namespace {

// OpenBLAS (Debian's libopenblas0-pthread, when it provides libblas.so.3) runs on one thread:
// the cores belong to the thread pool (solver.threads), BLAS threads spinning beside its
// workers slowed a 2-thread 32 x 32 plate down by 10 %, and one thread keeps the factors
// independent of the machine's core count. With the reference BLAS there is nothing to set.
void singleThreadedBlas() {
  static std::once_flag once;
  std::call_once(once, [] {
    using SetThreads = void (*)(int);
    if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
      set(1);
  });
}

}  // namespace

std::unique_ptr<KktSolver> makeKktSolver(const std::string& name, int dense_limit) {
  suitesparse_memory::install();
  singleThreadedBlas();
  if (name == "auto") return std::make_unique<AutoSolver>();
  if (name == "klu") return std::make_unique<KluSolver>(dense_limit);
  if (name == "umfpack") return std::make_unique<UmfpackSolver>(UMFPACK_ORDERING_AMD);
  throw std::invalid_argument("unknown linear solver '" + name + "' (auto, klu, umfpack)");
}

}  // namespace flexmbd
