#include "analysis/initial_conditions.h"

#include <algorithm>

#include <Eigen/CholmodSupport>

#include "integrators/accelerations.h"
#include "integrators/integrator.h"

namespace flexmbd {

namespace {

// Phi_q (m x n) from the KKT pattern assembled at the last evaluation.
SparseMatrix constraintJacobian(SystemDae& sys) {
  const int n = sys.numCoordinates(), m = sys.numConstraints();
  const VecX zn = VecX::Zero(n), zm = VecX::Zero(m);
  sys.assembleKkt(zn, zm, KktCoefficients{});
  return sys.kkt().block(n, 0, m, n);
}

// The rows of Phi_q that depend on others: Gram-Schmidt over the rows, the bodies' intrinsic
// rows first, then the joints in model order, each row kept when it adds a direction (residual
// above 1e-9 of its norm); rows already turned off are left out. So the dependent rows are
// the later joints' when the joints alone are redundant, and include an intrinsic row when a
// body is degenerate.
std::vector<int> dependentRows(SystemDae& sys, const SparseMatrix& J, int joint_rows) {
  const std::vector<int>& off = sys.data().inactive_rows;
  const MatX D(J);
  std::vector<int> order;
  for (int r = joint_rows; r < D.rows(); ++r) order.push_back(r);
  for (int r = 0; r < joint_rows; ++r)
    if (std::find(off.begin(), off.end(), r) == off.end()) order.push_back(r);
  std::vector<VecX> basis;
  std::vector<int> dependent;
  for (int r : order) {
    VecX x = D.row(r).transpose();
    const double norm = x.norm();
    for (int pass = 0; pass < 2; ++pass)
      for (const VecX& e : basis) x -= e.dot(x) * e;
    if (norm > 0 && x.norm() > 1e-9 * norm)
      basis.push_back(x / x.norm());
    else
      dependent.push_back(r);
  }
  return dependent;
}

std::string rowNames(const Model& model, const std::vector<int>& rows) {
  std::string out;
  for (size_t k = 0; k < rows.size(); ++k) out += (k ? "; " : "") + rowOwner(model, rows[k]);
  return out;
}

// Factors Phi_q Phi_q^T with CHOLMOD; throws when singular.
void factorGram(const SparseMatrix& J, Eigen::CholmodSupernodalLLT<SparseMatrix>& llt) {
  const SparseMatrix JJt = J * SparseMatrix(J.transpose());
  llt.compute(JJt);
  if (llt.info() != Eigen::Success)
    throw std::runtime_error(
        "redundant or degenerate constraints at t = 0 (remove them or use joints with fewer "
        "equations)");
}

}  // namespace

InitialConditionsReport consistentInitialConditions(SystemDae& sys, State& s,
                                                    const std::string& linear_solver,
                                                    double tolerance) {
  InitialConditionsReport report;
  const int m = sys.numConstraints();
  initialState(sys.model(), s.q, s.v);
  s.a = VecX::Zero(sys.numCoordinates());
  s.lambda = VecX::Zero(m);
  const VecX q0 = s.q, v0 = s.v;
  if (m > 0) {
    // Redundancy first (exact rank deficiency can slip through a Cholesky factorization);
    // large systems use CHOLMOD on Phi_q Phi_q^T. Redundant joint equations are turned off
    // (as ADAMS removes them) and reported; a dependent normalization row means a degenerate
    // body and stays an error.
    sys.evaluate(s.t, s.q, s.v);
    const SparseMatrix J = constraintJacobian(sys);
    if (m <= 3000) {
      const int joint_rows = sys.model().joint_rows;
      const std::vector<int> drop = dependentRows(sys, J, joint_rows);
      if (std::any_of(drop.begin(), drop.end(), [&](int r) { return r >= joint_rows; }))
        throw std::runtime_error("redundant constraints at t = 0: " +
                                 rowNames(sys.model(), drop) +
                                 " (remove them or use joints with fewer equations)");
      if (!drop.empty()) {
        deactivateRows(sys.model(), sys.data(), drop);
        report.removed_rows = rowNames(sys.model(), drop);
        sys.evaluate(s.t, s.q, s.v);
      }
    } else {
      Eigen::CholmodSupernodalLLT<SparseMatrix> llt;
      factorGram(J, llt);
    }
  }
  // Positions onto Phi = 0 and velocities onto Phi_q v = -Phi_t, closest in the kinetic
  // energy metric (mass-orthogonal projection on the KKT matrix), then Eq. (9).
  AccelerationSolver acc;
  acc.initialize(sys, linear_solver);
  try {
    acc.project(sys, s.t, s.q, s.v, tolerance, false, 50);
    if (m > 0 && sys.phi().lpNorm<Eigen::Infinity>() > 1e3 * tolerance)
      throw std::runtime_error("the joints cannot be assembled at t = 0 (|Phi| = " +
                               std::to_string(sys.phi().lpNorm<Eigen::Infinity>()) +
                               " after 50 Newton iterations): check joint points and axes");
    acc.solveFactored(sys, s.a, s.lambda);
  } catch (const StepFailure& e) {
    throw std::runtime_error(e.what());
  }
  report.position_correction = (s.q - q0).lpNorm<Eigen::Infinity>();
  report.velocity_correction = (s.v - v0).lpNorm<Eigen::Infinity>();
  return report;
}

}  // namespace flexmbd
