#include "integrators/abm_pece.h"

#include <cmath>

namespace flexmbd {

void AbmPece::initialize(Dae& dae, const State& s) {
  acc_.initialize(dae, options_.linear_solver);
  const int n = dae.numCoordinates();
  for (int i = 0; i < 4; ++i) {
    hv_[i] = ha_[i] = kq_[i] = kv_[i] = Eigen::VectorXd::Zero(n);
  }
  q0_ = v0_ = qp_ = vp_ = ap_ = Eigen::VectorXd::Zero(n);
  lp_ = Eigen::VectorXd::Zero(dae.numConstraints());
  count_ = 0;
  pushHistory(s);
}

void AbmPece::pushHistory(const State& s) {
  for (int i = 3; i > 0; --i) {
    hv_[i].swap(hv_[i - 1]);
    ha_[i].swap(ha_[i - 1]);
  }
  hv_[0] = s.v;
  ha_[0] = s.a;
  count_ = std::min(count_ + 1, 4);
}

// Classical RK4 on (q, v) with accelerations from Eq. (9), then projection.
void AbmPece::rk4Step(Dae& dae, State& s, double h) {
  static const double c[4] = {0.0, 0.5, 0.5, 1.0};
  q0_ = s.q;
  v0_ = s.v;
  kq_[0] = s.v;
  kv_[0] = s.a;
  for (int k = 1; k < 4; ++k) {
    qp_ = q0_ + c[k] * h * kq_[k - 1];
    vp_ = v0_ + c[k] * h * kv_[k - 1];
    acc_.solve(dae, s.t + c[k] * h, qp_, vp_, ap_, lp_);
    kq_[k] = vp_;
    kv_[k] = ap_;
  }
  s.q = q0_ + h / 6 * (kq_[0] + 2 * kq_[1] + 2 * kq_[2] + kq_[3]);
  s.v = v0_ + h / 6 * (kv_[0] + 2 * kv_[1] + 2 * kv_[2] + kv_[3]);
  s.t += h;
}

void AbmPece::step(Dae& dae, State& s, double h) {
  if (count_ > 1 && std::abs(h - h_) > 1e-12 * h) count_ = 1;  // new step size: restart
  h_ = h;
  const double t1 = s.t + h;
  if (count_ < 4) {
    rk4Step(dae, s, h);
    acc_.project(dae, t1, s.q, s.v, options_.tolerance, false);
  } else {
    // P: Adams-Bashforth 4.
    qp_ = s.q + h / 24 * (55 * hv_[0] - 59 * hv_[1] + 37 * hv_[2] - 9 * hv_[3]);
    vp_ = s.v + h / 24 * (55 * ha_[0] - 59 * ha_[1] + 37 * ha_[2] - 9 * ha_[3]);
    // E: accelerations at the prediction.
    acc_.solve(dae, t1, qp_, vp_, ap_, lp_);
    // C: Adams-Moulton 4 (3-step), then projection on the predicted factorization.
    s.q += h / 24 * (9 * vp_ + 19 * hv_[0] - 5 * hv_[1] + hv_[2]);
    s.v += h / 24 * (9 * ap_ + 19 * ha_[0] - 5 * ha_[1] + ha_[2]);
    s.t = t1;
    acc_.project(dae, t1, s.q, s.v, options_.tolerance, true);
  }
  // E: accelerations and multipliers at the corrected, projected state.
  acc_.solveFactored(dae, s.a, s.lambda);
  if (!s.q.allFinite() || !s.v.allFinite() || !s.a.allFinite())
    throw StepFailure("non-finite state (the step is too large or the model is unstable)");
  pushHistory(s);
  ++stats_.steps;
}

IntegratorStats AbmPece::stats() const {
  IntegratorStats st = stats_;
  st.factorizations = acc_.factorizations();
  st.evaluations = acc_.evaluations();
  return st;
}

}  // namespace flexmbd
