// HHT-alpha on the index-3 DAE (Negrut, Rampalli, Ottarsson, Sajdak 2007, J. Comput. Nonlinear
// Dynam. 2(1)): Newmark updates
//   q1 = q0 + h v0 + h^2/2 ((1 - 2 beta) a0 + 2 beta a1),   v1 = v0 + h ((1 - gamma) a0 + gamma a1)
// with beta = (1 - alpha)^2 / 4, gamma = (1 - 2 alpha) / 2, alpha in [-1/3, 0], and Newton on
//   M a1 + (1 + alpha) (Phi_q^T lambda - Q)_1 - alpha (Phi_q^T lambda - Q)_0 = 0,
//   Phi(q1, t1) / (beta h^2) = 0                  (position constraints, scaled)
// whose Jacobian is the Dae's KKT matrix with cM = 1, cK = (1 + alpha) beta h^2,
// cC = (1 + alpha) gamma h, cL = 1 + alpha. A Newton correction that increases the residual
// norm is halved (backtracking, up to 6 times per step: the first iterations on very stiff
// meshes overshoot otherwise). A step whose Newton iteration does not converge is retried with
// half the step (up to max_halvings times), then fails. The run's first step is taken in
// pieces h/16, h/16, h/8, h/4, h/2 (soft start).
#pragma once

#include "integrators/integrator.h"

namespace flexmbd {

class Hht final : public Integrator {
 public:
  explicit Hht(const IntegratorOptions& o) : options_(o) {}
  std::string name() const override { return "hht"; }
  void initialize(Dae& dae, const State& s) override;
  void step(Dae& dae, State& s, double h) override;
  IntegratorStats stats() const override;

 private:
  // One attempt from s over h; returns false if Newton did not converge.
  bool attempt(Dae& dae, State& s, double h);

  IntegratorOptions options_;
  std::unique_ptr<KktSolver> solver_;
  IntegratorStats stats_;
  Eigen::VectorXd F0_, Ma_, CL_, rhs_, a_, lambda_, q_, v_, w_, da_, dl_;
  State saved_;
  std::string last_reason_;
};

}  // namespace flexmbd
