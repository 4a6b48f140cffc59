// Dormand-Prince 5(4) (Dormand & Prince 1980; Hairer, Norsett & Wanner, Solving ODEs I, II.5)
// on y = (q, v), y_dot = (v, a) with a from Eq. (9) at every stage, for non-stiff scenes.
// Constraint stabilization as in abm-pece: mass-orthogonal projection of q and v onto the
// constraints after every accepted step.
//   - Adaptive (rtol given): sub-steps from the shared stepper (step_control.h), the difference
//     of the 5th-order and the embedded 4th-order solutions as the local error estimate of q
//     and v (the 5th-order one is propagated: local extrapolation); step rule exponent 1/5,
//     growth at most 5x. The first sub-step is `initial_step`.
//   - Fixed (no rtol): one 5th-order step of h.
// A non-finite state fails the step.
#pragma once

#include <array>

#include "integrators/accelerations.h"
#include "integrators/integrator.h"
#include "integrators/step_control.h"

namespace flexmbd {

class Rk45 final : public Integrator, private SubStepper {
 public:
  // Stability: the Dormand-Prince 5(4) region reaches about 2.8 on the imaginary axis, where
  // undamped modes sit (Hairer & Wanner, Solving ODEs II, IV.2).
  static constexpr IntegratorTraits kTraits{"rk45", 5, false, 2.8, true};

  explicit Rk45(const IntegratorOptions& o) : options_(o) {}
  const IntegratorTraits& traits() const override { return kTraits; }
  void initialize(Dae& dae, const State& s) override;
  void step(Dae& dae, State& s, double h) override;
  IntegratorStats stats() const override;
  bool adaptive() const override { return options_.rtol > 0; }

 private:
  // One Dormand-Prince step of hs from s into (q5_, v5_); returns the error norm (0 when not
  // adaptive).
  double attempt(Dae& dae, const State& s, double hs);
  // The accepted step: (q5_, v5_) at t1, projected onto the constraints, with a and lambda.
  void finish(Dae& dae, State& s, double t1);

  // SubStepper (adaptive mode).
  double attemptSubStep(Dae& dae, State& s, double hs, double t1) override;
  double acceptSubStep(const State&, double hs, double err) override;
  double rejectSubStep(double hs, double err) override { return hs * rule_.rejected(err); }
  std::string failure() const override { return "non-finite state"; }

  IntegratorOptions options_;
  AccelerationSolver acc_;
  IntegratorStats stats_;
  ErrorNorm norm_;
  StepRule rule_{0.2, 5.0, 0.1, false};
  AdaptiveStepper stepper_;
  std::array<Eigen::VectorXd, 7> kq_, kv_;
  Eigen::VectorXd qs_, vs_, as_, ls_, q5_, v5_, eq_, ev_;
};

}  // namespace flexmbd
