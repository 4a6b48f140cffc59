// HHT-alpha and generalized-alpha on the index-3 DAE, one Newton core (derivations, error
// estimate and measurements: docs/design.md, "Integrators").
//   Newmark updates on a pseudo-acceleration x (Arnold & Bruls 2007, Multibody Syst. Dyn. 18):
//     q1 = q0 + h v0 + h^2 ((1/2 - beta) x0 + beta x1),   v1 = v0 + h ((1 - gamma) x0 + gamma x1),
//     (1 - alpha_m) x1 + alpha_m x0 = (1 - alpha_f) a1 + alpha_f a0,
//   with the equations of motion and the position constraints exactly at t1,
//     M(q1) a1 + Phi_q(q1)^T lambda1 = Q(t1, q1, v1),   Phi(q1, t1) / (beta h^2 kappa) = 0,
//   kappa = (1 - alpha_f) / (1 - alpha_m), gamma = 1/2 + alpha_f - alpha_m,
//   beta = (gamma + 1/2)^2 / 4: second order, unconditionally stable.
//   - generalized-alpha: alpha_m = (2 rho - 1) / (rho + 1), alpha_f = rho / (rho + 1) from the
//     spectral radius at infinity rho (options.rho_infinity, else (1 + alpha) / (1 - alpha));
//   - hht: alpha_m = 0, alpha_f = -alpha (alpha in [-1/3, 0]): beta = (1 - alpha)^2 / 4,
//     gamma = 1/2 - alpha. On a linear system with constant mass this is the HHT-alpha method
//     step for step (Hilber, Hughes & Taylor 1977; Negrut et al. 2007's HHT-I3 for constant
//     Phi_q); where M or Phi_q depend on q (Euler parameters, floating frames) it stays second
//     order, which weighting the forces (1 + alpha) at t1 and -alpha at t0 against M(q1) a1
//     was not (an O(alpha h) bias in a1: first order on rotating bodies).
// Newton on (a1, lambda1) with the Dae's KKT matrix at cM = 1, cK = beta kappa h^2,
// cC = gamma kappa h, cL = 1; a correction that raises the residual is halved (up to 6 times).
//
// Fixed step (options.rtol == 0): a step whose Newton iteration fails is retried in halves (up
// to max_halvings levels); the run's first step is taken as h/16, h/16, h/8, h/4, h/2.
// Adaptive (rtol > 0): sub-steps from the shared stepper (step_control.h), the local position
// error e = (1/12 + (gamma - 1/2)^2 / 4) h^3 da/dt (da/dt from x over the last two steps),
// error per unit step, a hold band that keeps the Newton matrix, and a Newton tolerance a
// tenth of the local error allowed.
//
// Newton matrix: WithinStep refactors at each step's first iteration and when the corrections
// shrink less than fivefold; AcrossSteps (the default) also keeps it from one step to the next
// while the step is the same, and then converges only when the velocity error left by the
// linear contraction is within the tolerance too. Besides the correction test, a residual test
// accepts an iterate whose residual fell to round-off of the last one (kResidualMargin): one
// correction solved the step, and no second solve is needed to see it.
#pragma once

#include "integrators/integrator.h"
#include "integrators/step_control.h"

namespace flexmbd {

class Hht final : public Integrator, private SubStepper {
 public:
  enum class Scheme { Hht, GeneralizedAlpha };
  // When the Newton matrix is assembled and factored again: at every iteration (full Newton),
  // at the first iteration of each step and when the contraction is slow (modified Newton
  // within a step), or only when the step changes or the contraction is slow.
  enum class NewtonMatrix { EveryIteration, WithinStep, AcrossSteps };

  static constexpr IntegratorTraits kHhtTraits{"hht", 2, true, 0.0, true};
  static constexpr IntegratorTraits kGeneralizedAlphaTraits{"generalized-alpha", 2, true, 0.0,
                                                            true};

  explicit Hht(const IntegratorOptions& o, Scheme scheme = Scheme::Hht);
  const IntegratorTraits& traits() const override {
    return scheme_ == Scheme::Hht ? kHhtTraits : kGeneralizedAlphaTraits;
  }
  void initialize(Dae& dae, const State& s) override;
  // Advances s by h (s); adaptive: exactly to s.t + h in sub-steps. Throws StepFailure.
  void step(Dae& dae, State& s, double h) override;
  IntegratorStats stats() const override;
  bool adaptive() const override { return options_.rtol > 0; }

  // The Newton matrix policy (default: AcrossSteps). Call before initialize.
  void setNewtonMatrix(NewtonMatrix p) { newton_matrix_ = p; }
  // Adaptive: the sub-step the controller will try next (s); the last accepted one (s).
  double nextSubStep() const { return stepper_.next(); }
  double lastSubStep() const { return h_prev_; }

 private:
  // Newmark history, Newton start and weights for a step of h from s.
  void prepare(Dae& dae, const State& s, double h);
  // q_, v_ at the iterate a_ and the Newton residual into rhs_; returns its norm (inf if not
  // finite).
  double residual(Dae& dae, const State& s, double h);
  // One attempt from s over h: on success s holds the state at t + h and x1_ the Newmark
  // acceleration there; returns false if Newton did not converge (s is then undefined).
  bool attempt(Dae& dae, State& s, double h);
  // Newton convergence weights w_ (positions) and wv_ (velocities) for a step of h from s.
  void newtonWeights(const Dae& dae, const State& s, double h);
  // The converged iterate a_, lambda_ as the state at s.t + h (x1_ the Newmark acceleration).
  void finish(State& s, double h);
  // Keeps the history of an accepted step of h.
  void accept(double h);
  void stepFixed(Dae& dae, State& s, double h);

  // SubStepper (adaptive mode).
  double attemptSubStep(Dae& dae, State& s, double hs, double t1) override;
  double acceptSubStep(const State& s, double hs, double err) override;
  double rejectSubStep(double hs, double err) override;
  std::string failure() const override { return reason(); }

  IntegratorOptions options_;
  Scheme scheme_;
  NewtonMatrix newton_matrix_;
  // Newmark parameters, alpha_m, alpha_f, kappa_ = (1 - alpha_f) / (1 - alpha_m), and the
  // error constant 1/12 + (gamma - 1/2)^2 / 4.
  double beta_, gamma_, alpha_m_, alpha_f_, kappa_, error_constant_;
  Eigen::VectorXd x_;       // the pseudo-acceleration at the end of the last accepted step
  Eigen::VectorXd x0_;      // the pseudo-acceleration at the step start
  Eigen::VectorXd x1_;      // the pseudo-acceleration at the end of the attempted step
  Eigen::VectorXd xc_;      // the part of x1 known at the step start: x1 = xc + kappa a1
  Eigen::VectorXd xm_;      // the pseudo-acceleration at the start of the previous step
  double h_prev_ = 0.0;     // the last accepted step (0: none yet)
  double call_ = 0.0;       // adaptive: the interval of the current call (s)
  double factored_h_ = 0.0; // the step of the factored Newton matrix (0: none usable)
  double rho_ = -1.0;       // the contraction rate last measured with it (< 0: none yet)
  int rho_age_ = 0;         // steps accepted on rho_ since it was measured
  std::unique_ptr<KktSolver> solver_;
  IntegratorStats stats_;
  ErrorNorm norm_;
  StepRule rule_{0.5, 2.0, 0.2, true};
  AdaptiveStepper stepper_;
  Eigen::VectorXd Ma_, CL_, rhs_, a_, lambda_, q_, v_, w_, wv_, da_, dl_, e_, q0_;
  Eigen::VectorXd a_prev_, lambda_prev_, a_start_, lambda_start_;
  State saved_;
  const char* last_reason_ = "";  // why the last attempt failed
  // The failure message of the last attempt.
  std::string reason() const;
};

}  // namespace flexmbd
