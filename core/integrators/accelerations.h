// Accelerations and multipliers from Eq. (9) at (t, q, v), and the mass-orthogonal
// projection onto the constraint manifold, both on the same KKT factorization.
#pragma once

#include "assembly/dae.h"
#include "linalg/kkt_solver.h"

namespace flexmbd {

class AccelerationSolver {
 public:
  void initialize(Dae& dae, const std::string& linear_solver);

  // Evaluates, assembles and factors Eq. (9) at (t, q, v); solves for a and lambda.
  // Throws StepFailure when the KKT matrix is singular.
  void solve(Dae& dae, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
             Eigen::VectorXd& a, Eigen::VectorXd& lambda);
  // Solves Eq. (9) with the current evaluation and factorization.
  void solveFactored(Dae& dae, Eigen::VectorXd& a, Eigen::VectorXd& lambda);
  // Projects q onto Phi = 0 and then v onto Phi_q v + Phi_t = 0 with [M Phi_q^T; Phi_q 0]
  // (mass-orthogonal; quasi-Newton on q, at most `iterations`, on the factorization left by
  // the last solve when `reuse_factorization`). Leaves dae evaluated at (t, q, v) and the KKT
  // factored at q, so solveFactored() gives the accelerations there.
  void project(Dae& dae, double t, Eigen::VectorXd& q, Eigen::VectorXd& v, double tol,
               bool reuse_factorization, int iterations = 4);

  long factorizations() const { return solver_ ? solver_->factorizations() : 0; }
  long evaluations() const { return evaluations_; }

 private:
  void factor(Dae& dae, double t);
  void evaluate(Dae& dae, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v);
  std::unique_ptr<KktSolver> solver_;
  Eigen::VectorXd rhs_, cv_, zero_n_, zero_m_;
  long evaluations_ = 0;
};

}  // namespace flexmbd
