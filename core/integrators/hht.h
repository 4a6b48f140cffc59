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
//
// The same Newton core integrates generalized-alpha (Arnold & Bruls 2007, Multibody Syst. Dyn.
// 18): the Newmark updates use a pseudo-acceleration x,
//   (1 - alpha_m) x1 + alpha_m x0 = (1 - alpha_f) a1 + alpha_f a0,
//   q1 = q0 + h v0 + h^2 ((1/2 - beta) x0 + beta x1),   v1 = v0 + h ((1 - gamma) x0 + gamma x1),
// and the equations of motion hold exactly at t1: M a1 + (Phi_q^T lambda - Q)_1 = 0,
// Phi(q1) / (beta h^2 kappa) = 0 with kappa = (1 - alpha_f) / (1 - alpha_m). From the spectral
// radius at infinity rho: alpha_m = (2 rho - 1) / (rho + 1), alpha_f = rho / (rho + 1),
// gamma = 1/2 + alpha_f - alpha_m, beta = (gamma + 1/2)^2 / 4 (second order, unconditionally
// stable, high frequencies damped to rho per step). rho is options.rho_infinity, else from the
// HHT alpha, rho = (1 + alpha) / (1 - alpha): the same damping of high frequencies as HHT with
// that alpha (alpha = -0.1 gives rho = 0.818).
#pragma once

#include "integrators/integrator.h"

namespace flexmbd {

class Hht final : public Integrator {
 public:
  enum class Scheme { Hht, GeneralizedAlpha };
  explicit Hht(const IntegratorOptions& o, Scheme scheme = Scheme::Hht);
  std::string name() const override {
    return scheme_ == Scheme::Hht ? "hht" : "generalized-alpha";
  }
  void initialize(Dae& dae, const State& s) override;
  void step(Dae& dae, State& s, double h) override;
  IntegratorStats stats() const override;

 private:
  // One attempt from s over h; returns false if Newton did not converge.
  bool attempt(Dae& dae, State& s, double h);

  IntegratorOptions options_;
  Scheme scheme_;
  // Newmark parameters; generalized-alpha's alpha_m and alpha_f (both 0 for HHT).
  double beta_, gamma_, alpha_m_ = 0.0, alpha_f_ = 0.0;
  Eigen::VectorXd x_, x_saved_;  // generalized-alpha's pseudo-acceleration at the step start
  Eigen::VectorXd xc_;           // its part of x1 known at the step start
  std::unique_ptr<KktSolver> solver_;
  IntegratorStats stats_;
  Eigen::VectorXd F0_, Ma_, CL_, rhs_, a_, lambda_, q_, v_, w_, da_, dl_;
  State saved_;
  std::string last_reason_;
};

}  // namespace flexmbd
