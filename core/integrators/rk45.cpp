#include "integrators/rk45.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace flexmbd {

namespace {

// Dormand-Prince tableau: nodes c, stages a (lower triangle), 5th-order weights b (= the
// last stage row: first same as last) and the error weights e = b5 - b4.
constexpr double kC[7] = {0.0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1.0, 1.0};
constexpr double kA[7][6] = {
    {},
    {1.0 / 5},
    {3.0 / 40, 9.0 / 40},
    {44.0 / 45, -56.0 / 15, 32.0 / 9},
    {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
    {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
    {35.0 / 384, 0.0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
constexpr double kE[7] = {71.0 / 57600,      0.0,          -71.0 / 16695, 71.0 / 1920,
                          -17253.0 / 339200, 22.0 / 525,   -1.0 / 40};

}  // namespace

void Rk45::initialize(Dae& dae, const State& s) {
  acc_.initialize(dae, options_.linear_solver);
  const int n = dae.numCoordinates();
  for (int k = 0; k < 7; ++k) kq_[k] = kv_[k] = Eigen::VectorXd::Zero(n);
  qs_ = vs_ = as_ = q5_ = v5_ = eq_ = ev_ = Eigen::VectorXd::Zero(n);
  ls_ = Eigen::VectorXd::Zero(dae.numConstraints());
  if (adaptive()) {
    norm_.initialize(dae.coordinateScale(), options_);
    stepper_.initialize(s, options_.initial_step);
  }
}

double Rk45::attempt(Dae& dae, const State& s, double hs) {
  kq_[0] = s.v;
  kv_[0] = s.a;
  for (int k = 1; k < 7; ++k) {
    qs_ = s.q;
    vs_ = s.v;
    for (int j = 0; j < k; ++j) {
      if (kA[k][j] == 0.0) continue;
      qs_ += hs * kA[k][j] * kq_[j];
      vs_ += hs * kA[k][j] * kv_[j];
    }
    acc_.solve(dae, s.t + kC[k] * hs, qs_, vs_, as_, ls_);
    ++stats_.evaluations;
    kq_[k] = vs_;
    kv_[k] = as_;
  }
  q5_ = qs_;  // stage 7 sits at the 5th-order solution
  v5_ = vs_;
  if (options_.rtol <= 0) return 0.0;
  eq_.setZero();
  ev_.setZero();
  for (int k = 0; k < 7; ++k) {
    if (kE[k] == 0.0) continue;
    eq_ += hs * kE[k] * kq_[k];
    ev_ += hs * kE[k] * kv_[k];
  }
  // The larger of the position and the velocity errors (step_control.h's norm; velocities
  // against the same atol per second).
  return std::max(norm_(eq_, s.q, q5_), norm_(ev_, s.v, v5_));
}

void Rk45::finish(Dae& dae, State& s, double t1) {
  s.q = q5_;
  s.v = v5_;
  s.t = t1;
  acc_.project(dae, s.t, s.q, s.v, options_.tolerance, false);
  acc_.solveFactored(dae, s.a, s.lambda);
  if (!s.q.allFinite() || !s.v.allFinite() || !s.a.allFinite())
    throw StepFailure("non-finite state (the step is too large or the model is unstable)");
}

double Rk45::attemptSubStep(Dae& dae, State& s, double hs, double t1) {
  const double err = attempt(dae, s, hs);
  if (err <= 1.0) finish(dae, s, t1);
  return err;
}

double Rk45::acceptSubStep(const State&, double hs, double err) {
  return hs * rule_.accepted(err);
}

void Rk45::step(Dae& dae, State& s, double h) {
  if (adaptive()) return stepper_.advance(*this, dae, s, h, stats_, kTraits.name);
  attempt(dae, s, h);
  finish(dae, s, s.t + h);
  ++stats_.steps;
}

IntegratorStats Rk45::stats() const {
  IntegratorStats st = stats_;
  st.factorizations = acc_.factorizations();
  st.evaluations = acc_.evaluations();
  return st;
}

}  // namespace flexmbd
