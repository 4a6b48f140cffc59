// The seed's predictor-corrector: 4th-order Adams-Bashforth predictor, Adams-Moulton
// corrector, evaluated as P-E-C-E on y = (q, v), y_dot = (v, a) with a from Eq. (9)
// (Haug 1989, ch. 7). Fixed step; started with classical RK4 steps.
// Constraint stabilization: coordinate projection after every step (mass-orthogonal, on the
// KKT matrix already factored). Chosen over Baumgarte because it needs no tuning parameters,
// holds Phi and Phi_q v + Phi_t at the projection tolerance for arbitrarily long runs, and
// does not add artificial stiffness to the ODE the explicit predictor integrates.
#pragma once

#include <array>

#include "integrators/accelerations.h"
#include "integrators/integrator.h"

namespace flexmbd {

class AbmPece final : public Integrator {
 public:
  explicit AbmPece(const IntegratorOptions& o) : options_(o) {}
  std::string name() const override { return "abm-pece"; }
  void initialize(Dae& dae, const State& s) override;
  void step(Dae& dae, State& s, double h) override;
  IntegratorStats stats() const override;

 private:
  void rk4Step(Dae& dae, State& s, double h);
  void pushHistory(const State& s);

  IntegratorOptions options_;
  AccelerationSolver acc_;
  IntegratorStats stats_;
  // f history (v, a), newest first; count_ valid entries; h_ of the history.
  std::array<Eigen::VectorXd, 4> hv_, ha_;
  int count_ = 0;
  double h_ = 0.0;
  Eigen::VectorXd q0_, v0_, kq_[4], kv_[4], qp_, vp_, ap_, lp_;
};

}  // namespace flexmbd
