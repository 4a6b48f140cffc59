#include "bodies/modal/eigen_modes.h"
#include "util/stop.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SparseCholesky>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>

namespace flexmbd {
namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// y = P (K - sigma M)^-1 x, with P removing the M-components along the deflated vectors D
// (M-orthonormal eigenvectors): Spectra's shift-invert mode applies this to M x. The
// factorization of K - sigma M is the caller's (made once for all runs).
class DeflatedShiftInvert {
 public:
  using Scalar = double;
  DeflatedShiftInvert(const Eigen::SimplicialLDLT<SpMat>& solver, const SpMat& M, const MatrixXd& D)
      : solver_(solver), D_(D), MD_(M * D) {}
  Eigen::Index rows() const { return solver_.rows(); }
  Eigen::Index cols() const { return solver_.rows(); }
  void set_shift(double) {}
  void perform_op(const double* x_in, double* y_out) const {
    checkStop();  // once per Lanczos iteration: a stopping server does not wait for the modes
    Eigen::Map<const VectorXd> x(x_in, rows());
    Eigen::Map<VectorXd> y(y_out, rows());
    y = solver_.solve(x);
    if (D_.cols() > 0) y.noalias() -= D_ * (MD_.transpose() * y);
  }

 private:
  const Eigen::SimplicialLDLT<SpMat>& solver_;
  const MatrixXd& D_;
  MatrixXd MD_;
};

// One shift-invert Lanczos run: the nev eigenpairs nearest above the shift, M-orthogonal to D.
EigenModes lanczos(const Eigen::SimplicialLDLT<SpMat>& solver, const SpMat& M, const MatrixXd& D,
                   int nev, const EigenSolveOptions& o) {
  using BOp = Spectra::SparseSymMatProd<double>;
  const int room = static_cast<int>(M.rows() - D.cols());
  if (nev >= room) throw std::runtime_error("lowestModes: too many modes for the sparse solver");
  const int ncv = std::min(room, std::max(2 * nev + 1, nev + 20));
  DeflatedShiftInvert op(solver, M, D);
  BOp bop(M);
  Spectra::SymGEigsShiftSolver<DeflatedShiftInvert, BOp, Spectra::GEigsMode::ShiftInvert> eigs(
      op, bop, nev, ncv, o.shift);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, 1000, o.tolerance, Spectra::SortRule::SmallestAlge);
  if (eigs.info() != Spectra::CompInfo::Successful)
    throw std::runtime_error("lowestModes: the Lanczos iteration did not converge");
  EigenModes r;
  r.values = eigs.eigenvalues();
  r.vectors = eigs.eigenvectors();
  r.sparse = true;
  return r;
}

// Number of eigenvalues of (K, M) below mu: negative pivots of LDL^T of K - mu M
// (Sylvester's law of inertia, the Sturm sequence check).
int eigenvaluesBelow(const SpMat& K, const SpMat& M, double mu) {
  Eigen::SimplicialLDLT<SpMat> ldlt(K - mu * M);
  if (ldlt.info() != Eigen::Success)
    throw std::runtime_error("lowestModes: Sturm check failed (K - mu M singular)");
  return static_cast<int>((ldlt.vectorD().array() < 0).count());
}

// Keeps the `count` lowest of the pairs in a and b together (both ascending).
EigenModes merge(const EigenModes& a, const EigenModes& b, int count) {
  const int na = static_cast<int>(a.values.size()), nb = static_cast<int>(b.values.size());
  std::vector<int> order(na + nb);
  std::iota(order.begin(), order.end(), 0);
  auto value = [&](int i) { return i < na ? a.values[i] : b.values[i - na]; };
  std::stable_sort(order.begin(), order.end(), [&](int i, int j) { return value(i) < value(j); });
  const int keep = std::min(count, na + nb);
  EigenModes r;
  r.sparse = true;
  r.values.resize(keep);
  r.vectors.resize(a.vectors.rows(), keep);
  for (int k = 0; k < keep; ++k) {
    const int i = order[k];
    r.values[k] = value(i);
    r.vectors.col(k) = i < na ? a.vectors.col(i) : b.vectors.col(i - na);
  }
  return r;
}

// One subspace iteration step on the vectors found and Rayleigh-Ritz on K and M: the Lanczos
// values of the shift-inverted problem lose digits to the conditioning of K - sigma M on
// fine meshes; Ritz values on K and M do not.
void refine(const Eigen::SimplicialLDLT<SpMat>& solver, const SpMat& K, const SpMat& M,
            EigenModes& found) {
  const MatrixXd MV = M * found.vectors;
  found = rayleighRitz(K, M, solver.solve(MV));
  found.sparse = true;
}

// Lanczos, then Sturm checks: whatever was missed below the highest value found (a copy of a
// multiple eigenvalue) is found by a further run deflated by everything found so far.
EigenModes sparseModes(const SpMat& K, const SpMat& M, int count, const EigenSolveOptions& o) {
  Eigen::SimplicialLDLT<SpMat> solver(K - o.shift * M);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error("lowestModes: K - sigma M is singular for sigma = " +
                             std::to_string(o.shift) + " (a free body needs a negative shift)");
  EigenModes found = lanczos(solver, M, MatrixXd(K.rows(), 0), count, o);
  for (int round = 0; round < 8; ++round) {
    refine(solver, K, M, found);
    // Just below the highest cluster found: a missed copy there would only tie.
    const double top = found.values[count - 1];
    const double mu = top - 1e-5 * std::max(std::abs(top), std::abs(o.shift));
    const int have = static_cast<int>((found.values.array() < mu).count());
    const int missing = eigenvaluesBelow(K, M, mu) - have;
    if (missing <= 0) return found;
    found = merge(found, lanczos(solver, M, found.vectors, missing, o), count);
  }
  throw std::runtime_error("lowestModes: the Sturm check still finds missed eigenvalues");
}

// The pivot row of a cluster block: the largest row norm (the first one within 1e-6 of it).
int pivotRow(const MatrixXd& W) {
  const VectorXd norms = W.rowwise().norm();
  const double top = norms.maxCoeff();
  for (int i = 0; i < norms.size(); ++i)
    if (norms[i] >= (1 - 1e-6) * top) return i;
  return 0;
}

// Rotates an orthonormal cluster basis so that vector j vanishes at the pivot rows of the
// vectors before it (a canonical basis, like a reduced row echelon form).
void unmixCluster(Eigen::Ref<MatrixXd> C) {
  const int k = static_cast<int>(C.cols());
  for (int j = 0; j + 1 < k; ++j) {
    const MatrixXd W = C.rightCols(k - j);
    const int r = pivotRow(W);
    const VectorXd q = W.row(r).transpose().normalized();
    // An orthogonal H with first column q: the rest of W then vanishes at row r.
    const MatrixXd qm = q;
    Eigen::HouseholderQR<MatrixXd> qr(qm);
    MatrixXd H = qr.householderQ();
    if (H.col(0).dot(q) < 0) H.col(0) *= -1;
    C.rightCols(k - j) = W * H;
  }
}

void checkSizes(Eigen::Index nK, Eigen::Index mK, Eigen::Index nM, Eigen::Index mM, int count) {
  if (nK != mK || nM != mM || nK != nM)
    throw std::invalid_argument("lowestModes: K and M must be square and of the same size");
  if (count < 1 || count > nK)
    throw std::invalid_argument("lowestModes: count = " + std::to_string(count) +
                                " is outside [1, " + std::to_string(nK) + "]");
}

}  // namespace

EigenModes lowestModes(const MatrixXd& K, const MatrixXd& M, int count,
                       const EigenSolveOptions& o) {
  using Solver = Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd>;
  checkSizes(K.rows(), K.cols(), M.rows(), M.cols(), count);
  const MatrixXd Ks = 0.5 * (K + K.transpose()), Ms = 0.5 * (M + M.transpose());
  if (Eigen::LLT<MatrixXd>(Ms).info() != Eigen::Success)
    throw std::runtime_error("lowestModes: M is not positive definite");
  EigenModes r;
  // Shift-inverted, M x = mu (K - sigma M) x with lambda = sigma + 1 / mu, when K - sigma M
  // is positive definite: the lowest modes then come out accurate relative to themselves.
  const MatrixXd B = Ks - o.shift * Ms;
  if (o.shift < 0 && Eigen::LLT<MatrixXd>(B).info() == Eigen::Success) {
    const Solver es(Ms, B, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
    if (es.info() != Eigen::Success) throw std::runtime_error("lowestModes: dense solve failed");
    const VectorXd mu = es.eigenvalues().tail(count).reverse();
    r.values = o.shift + mu.cwiseInverse().array();
    r.vectors = es.eigenvectors().rightCols(count).rowwise().reverse();
    r.vectors *= mu.cwiseSqrt().cwiseInverse().asDiagonal();
  } else {
    const Solver es(Ks, Ms, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
    if (es.info() != Eigen::Success) throw std::runtime_error("lowestModes: dense solve failed");
    r.values = es.eigenvalues().head(count);
    r.vectors = es.eigenvectors().leftCols(count);
  }
  canonicalizeModes(r.values, r.vectors);
  return r;
}

EigenModes lowestModes(const SpMat& K, const SpMat& M, int count, const EigenSolveOptions& o) {
  checkSizes(K.rows(), K.cols(), M.rows(), M.cols(), count);
  const int n = static_cast<int>(K.rows());
  // The sparse path pays off for a large model and few modes.
  const bool small = n <= o.dense_limit || 2 * count + 20 >= n;
  if (o.method == EigenSolveOptions::Method::Dense ||
      (o.method == EigenSolveOptions::Method::Auto && small))
    return lowestModes(MatrixXd(K), MatrixXd(M), count, o);
  SpMat Kc = K, Mc = M;
  Kc.makeCompressed();
  Mc.makeCompressed();
  return sparseModes(Kc, Mc, count, o);
}

EigenModes rayleighRitz(const SpMat& K, const SpMat& M, const MatrixXd& X) {
  const MatrixXd KX = K * X, MX = M * X;
  const MatrixXd Kr = X.transpose() * KX, Mr = X.transpose() * MX;
  const MatrixXd Ms = 0.5 * (Mr + Mr.transpose());
  if (Eigen::LLT<MatrixXd>(Ms).info() != Eigen::Success)
    throw std::runtime_error("rayleighRitz: the trial vectors are not independent");
  Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> es(
      0.5 * (Kr + Kr.transpose()), Ms, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  if (es.info() != Eigen::Success) throw std::runtime_error("rayleighRitz: dense solve failed");
  EigenModes r;
  r.values = es.eigenvalues();
  r.vectors = X * es.eigenvectors();
  canonicalizeModes(r.values, r.vectors);
  return r;
}

void canonicalizeModes(const VectorXd& values, MatrixXd& V) {
  const int nm = static_cast<int>(V.cols());
  if (values.size() != nm) throw std::invalid_argument("canonicalizeModes: sizes differ");
  const double scale = nm > 0 ? values.cwiseAbs().maxCoeff() : 0.0;
  auto same = [&](double a, double b) {
    return std::abs(a - b) <= 1e-7 * std::max(std::abs(a), std::abs(b)) + 1e-12 * scale;
  };
  // Degenerate clusters: a canonical basis.
  for (int a = 0; a < nm;) {
    int b = a + 1;
    while (b < nm && same(values[b - 1], values[b])) ++b;
    if (b - a > 1) unmixCluster(V.middleCols(a, b - a));
    a = b;
  }
  // Signs: the first component of largest magnitude positive.
  for (int j = 0; j < nm; ++j) {
    const double top = V.col(j).cwiseAbs().maxCoeff();
    for (int i = 0; i < V.rows(); ++i) {
      if (std::abs(V(i, j)) >= (1 - 1e-6) * top) {
        if (V(i, j) < 0) V.col(j) *= -1;
        break;
      }
    }
  }
}

}  // namespace flexmbd
