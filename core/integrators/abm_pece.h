// The seed's predictor-corrector: Adams-Bashforth predictor, Adams-Moulton corrector,
// evaluated as P-E-C-E on y = (q, v), y_dot = (v, a) with a from Eq. (9) (Haug 1989, ch. 7).
//   - Fixed (no rtol): 4th-order Adams-Bashforth predictor, 4th-order (3-step) Adams-Moulton
//     corrector, on the step h of every call; started with classical RK4 steps.
//   - Adaptive (rtol > 0): variable step, variable order, after Shampine & Gordon (1975,
//     "Computer solution of ODEs", ch. 5-7: DE/STEP, the code DADS uses). At order k the
//     predictor is the k-step Adams-Bashforth formula (order k) and the corrector the k-step
//     Adams-Moulton formula (order k + 1: local extrapolation), both with variable-step
//     coefficients from modified divided differences phi_i of y_dot (Krogh's form).
//     Orders k in {1, 2, 3, 6, 7} only: these PECE pairs (AB k - AM k+1) have a stability
//     interval on the imaginary axis (stability ordinate about 1.2, 1.2, 0.5, 0.4 at k = 2, 3,
//     6, 7; none at k = 1, 4, 5, 8, 9, 12: Ghrist, Fornberg & Reeger, BIT 55, 2015). Undamped
//     stiff modes of flexible bodies sit near that axis; at k = 4, 5 they grow by ~1e-3 per
//     step, too slowly for the error estimate to see (measured: flexible-slider-crank.json
//     blew up at rtol 1e-4 with k <= 5). Order 1 (Heun, also without) only starts.
//     Local error estimate: the difference between the order k and order k + 1 correctors,
//     hs |g_k - g_k+1| |d|, d = f(y_p) - (predicted y_dot) = phi_k+1 of the prediction;
//     in the shared error norm over q and v (step_control.h), weighted from the step's start.
//     A sub-step is accepted when the estimate is <= 1.
//     Order control: constant-step errors hs sigma_j+1 |gamma*_j| |phi_j+1| (S&G's ERK) at
//     this level and the neighbouring ones; down a level when the lower ones would have done no
//     worse (S&G), else to the level whose error allows the longest next step. Start: order
//     1 from `initial_step`, doubling the step and moving up a level on every success until
//     the first failure, order decrease or the top (S&G's phase 1).
//     Step control: double when the error at the chosen order is below 0.5 / 2^(k+1), keep
//     when below 0.5, else shrink by (0.5 / err)^(1/(k+1)) in [0.5, 0.9]; a rejected sub-step
//     (counted) shrinks by 0.9 err^(-1/(k+1)) in [0.1, 0.5], at order 1 from the third
//     failure in a row. The shared stepper covers each call with equal sub-steps that land on
//     its end. Step and history carry over between calls (a state changed from outside
//     between calls restarts at order 1).
//     A tolerance below double precision, and the stepper's smallest sub-step (non-finite
//     accelerations that no step reduction cures among the reasons), fail the step.
// Constraint stabilization (both modes): coordinate projection after every accepted step
// (mass-orthogonal, on the KKT matrix already factored at the prediction). Chosen over
// Baumgarte because it needs no tuning parameters, holds Phi and Phi_q v + Phi_t at the
// projection tolerance for arbitrarily long runs, and does not add artificial stiffness to the
// ODE the explicit predictor integrates.
#pragma once

#include <array>

#include "integrators/accelerations.h"
#include "integrators/integrator.h"
#include "integrators/step_control.h"

namespace flexmbd {

class AbmPece final : public Integrator, private SubStepper {
 public:
  // Fixed step: AB4-AM4, order 4; stable on the imaginary axis only for small omega h (the
  // limit warned about is about 1).
  static constexpr IntegratorTraits kTraits{"abm-pece", 4, false, 1.0, true};
  // Orders of the adaptive mode (levels), see above; S&G's DE/STEP uses 1..12.
  static constexpr std::array<int, 5> kOrders{1, 2, 3, 6, 7};
  static constexpr int kMaxOrder = 7;

  explicit AbmPece(const IntegratorOptions& o) : options_(o) {}
  const IntegratorTraits& traits() const override { return kTraits; }
  void initialize(Dae& dae, const State& s) override;
  void step(Dae& dae, State& s, double h) override;
  IntegratorStats stats() const override;
  bool adaptive() const override { return options_.rtol > 0; }

  // Adaptive mode: the order of the next sub-step, its size (s), and how many accepted
  // sub-steps were taken at each order (index 1..kMaxOrder).
  int order() const { return kOrders[level_]; }
  double nextStep() const { return stepper_.next(); }
  const std::array<long, kMaxOrder + 1>& orderCounts() const { return order_counts_; }

 private:
  // Fixed mode.
  void rk4Step(Dae& dae, State& s, double h);
  void pushHistory(const State& s);
  void stepFixed(Dae& dae, State& s, double h);

  // Adaptive mode: error estimates of one attempted sub-step.
  struct Estimates {
    double err = 0;                        // local error of the sub-step (accept if <= 1)
    double erk = 0, erkm1 = 0, erkm2 = 0;  // errors at this level and the next two lower ones
  };
  void stepAdaptive(Dae& dae, State& s, double h);
  void restartAdaptive(const State& s);
  void coefficients(double hs);
  Estimates predictAndEstimate(Dae& dae, const State& s, double t1, double hs);
  double orderError(int j, double hs, const Eigen::VectorXd& phi_next) const;
  bool lowerOrder(const Estimates& e) const;
  void correctAndProject(Dae& dae, State& s, double t1, double hs);
  // Returns the next sub-step (s).
  double updateHistory(const State& s, const Estimates& e, double hs);
  double norm(const Eigen::VectorXd& x) const;
  void checkTolerance(const State& s, double t);

  // SubStepper (adaptive mode).
  double attemptSubStep(Dae& dae, State& s, double hs, double t1) override;
  double acceptSubStep(const State& s, double hs, double err) override;
  double rejectSubStep(double hs, double err) override;
  std::string failure() const override {
    return "non-finite accelerations (the model is unstable or singular there)";
  }

  IntegratorOptions options_;
  AccelerationSolver acc_;
  IntegratorStats stats_;

  // Fixed mode: f history (v, a), newest first; count_ valid entries; h_ of the history.
  std::array<Eigen::VectorXd, 4> hv_, ha_;
  int count_ = 0;
  double h_ = 0.0;
  Eigen::VectorXd q0_, v0_, kq_[4], kv_[4], qp_, vp_, ap_, lp_;

  // Adaptive mode. Arrays are 1-based as in S&G (element 0 unused).
  static constexpr int kCols = kMaxOrder + 3;
  int level_ = 0;                  // kOrders[level_]: the order of the next sub-step
  int valid_ = 1;                  // phi_1 .. phi_valid_ hold the history at t_n
  bool phase1_ = true;             // start-up: raise order, double step
  int failures_ = 0;               // rejections in a row
  Eigen::MatrixXd phi_;            // 2n x kCols: modified divided differences of y_dot at t_n
  Eigen::MatrixXd phis_;           // 2n x kCols: phi*_i = beta_i phi_i for the attempt
  std::array<double, kCols> psi_{};                  // psi_j(n) = t_n - t_{n-j}
  std::array<double, kCols> psin_{}, alpha_{}, beta_{}, sigma_{}, g_{};  // of the attempt
  Eigen::VectorXd y_, yp_, fp_, fpred_, d_, tmp_;  // 2n: y, prediction, work
  ErrorNorm norm_;                 // over (q, v)
  AdaptiveStepper stepper_;
  Estimates est_;                  // of the last attempt
  Eigen::VectorXd qn_, vn_;        // (q, v) left by the last call: detects outside changes
  std::array<long, kMaxOrder + 1> order_counts_{};
};

}  // namespace flexmbd
