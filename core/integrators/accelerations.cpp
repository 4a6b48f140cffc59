#include "integrators/accelerations.h"

#include <limits>
#include <sstream>

#include "integrators/integrator.h"
#include "util/stop.h"

namespace flexmbd {

void AccelerationSolver::initialize(Dae& dae, const std::string& linear_solver) {
  const int n = dae.numCoordinates(), m = dae.numConstraints();
  solver_ = makeKktSolver(linear_solver);
  solver_->analyze(dae.kkt(), dae.heldKktRows());
  rhs_ = Eigen::VectorXd::Zero(n + m);
  zero_n_ = Eigen::VectorXd::Zero(n);
  zero_m_ = Eigen::VectorXd::Zero(m);
  cv_ = Eigen::VectorXd::Zero(m);
}

void AccelerationSolver::factor(Dae& dae, double t) {
  dae.assembleKkt(zero_n_, zero_m_, KktCoefficients{});
  if (!solver_->factorize(dae.kkt())) {
    std::ostringstream msg;
    msg << "singular system matrix (Eq. 9) at t = " << t
        << " s: redundant constraints, a massless body or a singular configuration";
    throw StepFailure(msg.str());
  }
}

void AccelerationSolver::evaluate(Dae& dae, double t, const Eigen::VectorXd& q,
                                  const Eigen::VectorXd& v) {
  dae.evaluate(t, q, v);
  ++evaluations_;
}

void AccelerationSolver::solveFactored(Dae& dae, Eigen::VectorXd& a, Eigen::VectorXd& lambda) {
  const int n = dae.numCoordinates(), m = dae.numConstraints();
  rhs_.head(n) = dae.Q();
  rhs_.tail(m) = dae.gamma();
  solver_->solve(rhs_);
  a = rhs_.head(n);
  lambda = rhs_.tail(m);
}

void AccelerationSolver::solve(Dae& dae, double t, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& v, Eigen::VectorXd& a,
                               Eigen::VectorXd& lambda) {
  evaluate(dae, t, q, v);
  factor(dae, t);
  solveFactored(dae, a, lambda);
}

void AccelerationSolver::project(Dae& dae, double t, Eigen::VectorXd& q, Eigen::VectorXd& v,
                                 double tol, bool reuse_factorization, int iterations) {
  const int n = dae.numCoordinates(), m = dae.numConstraints();
  // Positions: [M Phi_q^T; Phi_q 0] [dq; mu] = [0; -Phi]: quasi-Newton on one factorization,
  // refactored whenever the residual does not drop tenfold.
  bool factored = reuse_factorization;
  double last = std::numeric_limits<double>::infinity();
  for (int it = 0; it < iterations; ++it) {
    checkStop();
    evaluate(dae, t, q, v);
    const double res = m == 0 ? 0.0 : dae.phi().lpNorm<Eigen::Infinity>();
    if (res <= tol) break;
    if (!factored || res > 0.1 * last) factor(dae, t);
    factored = true;
    last = res;
    rhs_.head(n).setZero();
    rhs_.tail(m) = -dae.phi();
    solver_->solve(rhs_);
    q += rhs_.head(n);
    if (it + 1 == iterations) evaluate(dae, t, q, v);
  }
  // Velocities: the same matrix at the projected q, right-hand side -(Phi_q v + Phi_t).
  factor(dae, t);
  if (m == 0) return;
  dae.constraintJacobianTimes(v, cv_);
  cv_ += dae.phiT();
  rhs_.head(n).setZero();
  rhs_.tail(m) = -cv_;
  solver_->solve(rhs_);
  v += rhs_.head(n);
  evaluate(dae, t, q, v);
}

}  // namespace flexmbd
