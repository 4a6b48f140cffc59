// The equations integrators see (house style: "integrators see equations, not bodies"):
//   M(q) a + Phi_q^T lambda = Q(t, q, v),   Phi(q, t) = 0,
//   Phi_q v = -Phi_t,   Phi_q a = gamma(t, q, v)                         (the seed's Eq. (9))
// and one sparse matrix in a fixed pattern,
//   [ cM M + cK K + cC C   cL Phi_q^T ]   K = d(M a + Phi_q^T lambda - Q)/dq
//   [ Phi_q                 0         ]   C = -dQ/dv
// which is Eq. (9)'s coefficient matrix for (1, 0, 0, 1) and an implicit integrator's Newton
// matrix otherwise.
// The multibody implementation is SystemDae (assembly/system.h), a view of a frozen Model and
// the Data of one run; an evaluation changes only that Data.
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "linalg/sparse_pattern.h"

namespace flexmbd {

struct KktCoefficients {
  double cM = 1.0, cK = 0.0, cC = 0.0, cL = 1.0;
};

class Dae {
 public:
  virtual ~Dae() = default;

  virtual int numCoordinates() const = 0;  // n
  virtual int numConstraints() const = 0;  // m

  // Evaluates forces and constraint terms at (t, q, v); the accessors below and
  // constraintForces / assembleKkt refer to this point until the next call.
  virtual void evaluate(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) = 0;
  virtual const Eigen::VectorXd& Q() const = 0;      // n
  virtual const Eigen::VectorXd& phi() const = 0;    // m
  virtual const Eigen::VectorXd& phiT() const = 0;   // m
  virtual const Eigen::VectorXd& gamma() const = 0;  // m

  // out = M(q) a at the evaluated q.
  virtual void massTimes(const Eigen::VectorXd& a, Eigen::VectorXd& out) = 0;
  // out = Phi_q v at the evaluated q (m).
  virtual void constraintJacobianTimes(const Eigen::VectorXd& v, Eigen::VectorXd& out) = 0;
  // out = Phi_q^T lambda at the evaluated q.
  virtual void constraintForces(const Eigen::VectorXd& lambda, Eigen::VectorXd& out) = 0;
  // Fills kkt() at the evaluated point; K uses a and lambda.
  virtual void assembleKkt(const Eigen::VectorXd& a, const Eigen::VectorXd& lambda,
                           const KktCoefficients& c) = 0;
  virtual const SparseMatrix& kkt() const = 0;
  // Rows (and columns) of kkt() whose unknown is held at zero (joint rows turned off): a
  // solver may leave them out of the factorization (KktSolver::analyze).
  virtual const std::vector<int>& heldKktRows() const {
    static const std::vector<int> none;
    return none;
  }

  // Per-coordinate scale (m or 1) for error norms and convergence tests.
  virtual const Eigen::VectorXd& coordinateScale() const = 0;
};

}  // namespace flexmbd
