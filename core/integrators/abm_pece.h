// The seed's predictor-corrector: Adams-Bashforth predictor, Adams-Moulton corrector,
// evaluated as P-E-C-E on y = (q, v), y_dot = (v, a) with a from Eq. (9) (Haug 1989, ch. 7).
// The methods, their stability and why these choices: docs/design.md, "Integrators".
//   - Fixed (no rtol): AB4 predictor, 3-step AM4 corrector on the step h of every call; the
//     first three steps are classical RK4.
//   - Adaptive (rtol > 0): variable step and order after Shampine & Gordon (1975, DE/STEP):
//     k-step AB predictor, k-step AM corrector (local extrapolation), orders kOrders only
//     (the PECE pairs with a stability interval on the imaginary axis). A sub-step is
//     accepted when its estimate (the difference of the order k and k + 1 correctors, in the
//     shared norm of step_control.h) is at most 1; the shared stepper lands on each call's end.
//     Step and history carry over between calls; a state changed from outside restarts.
//     A tolerance below double precision fails the step (StepFailure).
// Both modes project q and then v onto the constraints after every accepted step
// (mass-orthogonal, on the KKT matrix): no Baumgarte parameters, no drift.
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
