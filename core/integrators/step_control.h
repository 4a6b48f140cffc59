// The one adaptive stepper of the integrators: error weights and norm, the sub-steps that land
// on the end of each call, the step-size rule and the smallest sub-step. Each adaptive
// integrator supplies only its attempt, its error estimate and its history (SubStepper).
//
// Error norm: component i of an estimate e (positions, and velocities where the integrator
// estimates them) against w_i = atol_i + rtol max(|y0_i|, |y1_i|), atol_i = atol or, when atol
// is not given, rtol times the coordinate's scale (Dae::coordinateScale: m, or 1 for Euler
// parameters and slopes); the norm is the largest |e_i| / w_i. A max norm, so that the few
// coordinates that move among many still ones control the step (an RMS over 204 ANCF
// coordinates of which most stay still never rejected a step on the seed's 6.1 scene).
// A sub-step passes when its norm is at most 1.
//
// Error per unit step (ErrorNorm::perUnitStep): an integrator whose estimate is the local error
// of the solution it propagates (no local extrapolation: hht, generalized-alpha) scales its
// norm by span / h, span = IntegratorOptions::time_span (the run's length; else the call's
// interval). The local errors then add up to at most rtol w over the run, and the global
// error is proportional to rtol; controlling each step's error to rtol w instead leaves a
// global error proportional to rtol^(p / (p + 1)). rk45 and abm-pece propagate the higher-
// order solution and control the lower one's error, which makes them proportional already.
#pragma once

#include <string>

#include <Eigen/Dense>

#include "assembly/dae.h"
#include "integrators/integrator.h"
#include "state/state.h"

namespace flexmbd {

class ErrorNorm {
 public:
  // Weights from the options (rtol > 0; atol <= 0: rtol times each coordinate's scale).
  void initialize(const Eigen::VectorXd& scale, const IntegratorOptions& o);
  double rtol() const { return rtol_; }
  // atol_i + rtol |y| for coordinate i (its position or its velocity).
  double weight(long i, double y) const { return atol_[i] + rtol_ * std::abs(y); }
  // max_i |e_i| / (atol_i + rtol max(|y0_i|, |y1_i|)); +inf when not finite.
  double operator()(const Eigen::VectorXd& e, const Eigen::VectorXd& y0,
                    const Eigen::VectorXd& y1) const;
  // The factor span / h of error per unit step for a sub-step hs of a call of length h.
  double perUnitStep(double hs, double call) const { return (span_ > 0 ? span_ : call) / hs; }
  // The norm per unit step: max_i |e_i| / max(w_i hs / span, floor (scale_i + |y_i|)), the
  // weights w_i as above. The floor (relative, of the order of the round-off the step's
  // arithmetic leaves in y) keeps a tolerance that asks for local errors below round-off from
  // rejecting every step: the local errors are then held at the floor instead.
  double perUnitStep(const Eigen::VectorXd& e, const Eigen::VectorXd& y0,
                     const Eigen::VectorXd& y1, double hs, double call, double floor) const;

 private:
  Eigen::VectorXd atol_, scale_;
  double rtol_ = 0.0, span_ = 0.0;
};

// The next sub-step from the error of the last attempt: 0.9 err^(-exponent), clamped.
struct StepRule {
  double exponent;            // 1 / (order of the error estimate in h)
  double grow = 2.0;          // largest growth after an accepted sub-step
  double shrink = 0.2;        // smallest factor
  bool hold = false;          // keep the step for a gain in [1, 1.2): an implicit integrator
                              // keeps its Newton matrix (RADAU5's habit, Hairer & Wanner)
  // Factor for the next sub-step after an accepted one; 1 when held.
  double accepted(double err) const;
  // Factor for the retry of a rejected one (at most 0.9).
  double rejected(double err) const;
};

// What an adaptive integrator does in one sub-step; the stepper does the rest.
class SubStepper {
 public:
  virtual ~SubStepper() = default;
  // Attempts a sub-step of hs from s that ends at t1 (= s.t + hs up to round-off). Returns its
  // error norm (<= 1 accepts: s then holds the state at t1), or +inf when it could not be
  // taken (failure() says why). s may be left changed either way; the stepper restores it.
  virtual double attemptSubStep(Dae& dae, State& s, double hs, double t1) = 0;
  // After an accepted sub-step of hs with error err: keeps its history and returns the next
  // sub-step (s), or 0 to keep the current plan.
  virtual double acceptSubStep(const State& s, double hs, double err) = 0;
  // After a rejected one: the sub-step to retry with (s).
  virtual double rejectSubStep(double hs, double err) = 0;
  // Why the last attempt returned +inf.
  virtual std::string failure() const = 0;
};

class AdaptiveStepper {
 public:
  // Before the first call: the first sub-step (s; <= 0: the first call's interval).
  void initialize(const State& s, double initial_step);
  // Advances s by h in sub-steps: the interval left is split into the fewest equal sub-steps
  // of at most next(), planned again when next() changes, the last ending exactly at t + h.
  // Counts accepted and rejected sub-steps in stats. Throws StepFailure (naming `who`, the
  // time, the last sub-step and its error or failure) when a sub-step falls below 1e-12 of
  // the run's time scale.
  void advance(SubStepper& m, Dae& dae, State& s, double h, IntegratorStats& stats,
               const char* who);
  double next() const { return h_next_; }

 private:
  double h_next_ = 0.0;
  State saved_;
};

}  // namespace flexmbd
