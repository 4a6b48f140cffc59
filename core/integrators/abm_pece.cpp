#include "integrators/abm_pece.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace flexmbd {

namespace {

constexpr int kConstants = AbmPece::kMaxOrder + 3;

// |gamma*_j|, the error constants of the order-j Adams-Moulton formula at constant step:
// gamma*_0 = 1, sum_{i=0..m} gamma*_i / (m + 1 - i) = 0 (Hairer, Norsett & Wanner I, III.1;
// S&G's GSTR): 1/2, 1/12, 1/24, 19/720, 3/160, ...
constexpr std::array<double, kConstants> adamsMoultonErrorConstants() {
  std::array<double, kConstants> c{};
  c[0] = 1.0;
  for (int m = 1; m < kConstants; ++m) {
    double sum = 0.0;
    for (int i = 0; i < m; ++i) sum += c[i] / (m + 1 - i);
    c[m] = -sum;
  }
  for (double& x : c) x = x < 0 ? -x : x;
  return c;
}
constexpr std::array<double, kConstants> kGammaStar = adamsMoultonErrorConstants();

constexpr double kUnitRoundoff = std::numeric_limits<double>::epsilon() / 2;

// The arrays (differences, coefficients, error constants) are sized from kMaxOrder.
static_assert(AbmPece::kOrders.back() == AbmPece::kMaxOrder, "top level is kMaxOrder");

}  // namespace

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
  if (!adaptive()) return;

  // Adaptive mode: every work array at its final size; atol per component of (q, v).
  phi_ = phis_ = Eigen::MatrixXd::Zero(2 * n, kCols);
  y_ = yp_ = fp_ = fpred_ = d_ = tmp_ = Eigen::VectorXd::Zero(2 * n);
  // The norm's weights for (q, v): each velocity against its coordinate's atol per second.
  Eigen::VectorXd scale2(2 * n);
  scale2 << dae.coordinateScale(), dae.coordinateScale();
  norm_.initialize(scale2, options_);
  order_counts_.fill(0);
  stepper_.initialize(s, options_.initial_step);
  restartAdaptive(s);
}

void AbmPece::step(Dae& dae, State& s, double h) {
  if (adaptive())
    stepAdaptive(dae, s, h);
  else
    stepFixed(dae, s, h);
}

IntegratorStats AbmPece::stats() const {
  IntegratorStats st = stats_;
  st.factorizations = acc_.factorizations();
  st.evaluations = acc_.evaluations();
  return st;
}

// ---------------------------------------------------------------------------------------
// Fixed step: AB4 / AM4 on the history of the last four steps, RK4 to start.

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

void AbmPece::stepFixed(Dae& dae, State& s, double h) {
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

// ---------------------------------------------------------------------------------------
// Adaptive: variable-step variable-order Adams PECE in modified divided differences
// (Shampine & Gordon 1975, ch. 5-7). Notation of S&G: at t_n, psi_j = t_n - t_{n-j};
// phi_i(n) = psi_1 ... psi_{i-1} f[t_n, ..., t_{n-i+1}] with f = y_dot = (v, a).

void AbmPece::restartAdaptive(const State& s) {
  const long n = s.q.size();
  phi_.col(1).head(n) = s.v;
  phi_.col(1).tail(n) = s.a;
  valid_ = 1;
  level_ = 0;
  phase1_ = true;
  failures_ = 0;
  qn_ = s.q;
  vn_ = s.v;
}

// Variable-step coefficients of a step hs from t_n (S&G 5.3), for the differences held and
// order k: psi_j(n+1) = hs + psi_{j-1}(n), alpha_j = hs / psi_j(n+1),
// beta_j = prod_{i<j} psi_i(n+1) / psi_i(n), sigma_j = hs^{j-1} (j-1)! / prod_{i<j} psi_i(n+1),
// g_i = integral over the step of the i-th Newton basis polynomial, by the recursion
// g_{i,q} = g_{i-1,q} - alpha_{i-1} g_{i-1,q+1}, g_{1,q} = 1/q.
void AbmPece::coefficients(double hs) {
  const int k = order();
  psin_[1] = hs;
  for (int j = 2; j < kCols; ++j) psin_[j] = hs + psi_[j - 1];
  for (int j = 1; j < kCols; ++j) alpha_[j] = hs / psin_[j];
  beta_[1] = 1.0;
  for (int j = 2; j <= valid_; ++j) beta_[j] = beta_[j - 1] * psin_[j - 1] / psi_[j - 1];
  sigma_[1] = 1.0;
  for (int j = 1; j + 1 < kCols; ++j) sigma_[j + 1] = sigma_[j] * j * alpha_[j];
  std::array<double, kCols + 1> w{};
  for (int q = 1; q <= k + 1; ++q) w[q] = 1.0 / q;
  g_[1] = w[1];
  for (int i = 2; i <= k + 1; ++i) {
    for (int q = 1; q <= k + 2 - i; ++q) w[q] -= alpha_[i - 1] * w[q + 1];
    g_[i] = w[1];
  }
}

// The shared error norm over the 2n components of (q, v), weighted from the start of the step
// only, so that a wild prediction cannot widen its own tolerance.
double AbmPece::norm(const Eigen::VectorXd& x) const { return norm_(x, y_, y_); }

// Constant-step error of order j from phi_{j+1}(n+1): hs sigma_{j+1} |gamma*_j| |phi_{j+1}|.
double AbmPece::orderError(int j, double hs, const Eigen::VectorXd& phi_next) const {
  return hs * sigma_[j + 1] * kGammaStar[j] * norm(phi_next);
}

// P-E of one sub-step of hs from (t_n, y_n) to t1, and the error estimates (S&G 6.2).
AbmPece::Estimates AbmPece::predictAndEstimate(Dae& dae, const State& s, double t1, double hs) {
  const long n = s.q.size();
  const int k = order();
  coefficients(hs);
  y_.head(n) = s.q;
  y_.tail(n) = s.v;
  // P: y_p = y_n + hs sum_{i<=k} g_i phi*_i; the predicted y_dot(t1) is sum_{i<=k} phi*_i.
  for (int i = 1; i <= valid_; ++i) phis_.col(i) = beta_[i] * phi_.col(i);
  yp_ = y_;
  fpred_.setZero();
  for (int i = k; i >= 1; --i) {
    yp_ += (hs * g_[i]) * phis_.col(i);
    fpred_ += phis_.col(i);
  }
  Estimates e;
  e.err = e.erk = std::numeric_limits<double>::infinity();
  if (!yp_.allFinite()) return e;
  // E: y_dot at the prediction; d = f(y_p) - predicted = phi_{k+1}(n+1) of the prediction.
  qp_ = yp_.head(n);
  vp_ = yp_.tail(n);
  acc_.solve(dae, t1, qp_, vp_, ap_, lp_);
  fp_.head(n) = vp_;
  fp_.tail(n) = ap_;
  d_ = fp_ - fpred_;
  if (!d_.allFinite()) return e;
  // Local error of the order-k formula (the order-k and order-(k+1) correctors differ by
  // hs (g_k - g_{k+1}) d), and the constant-step errors at order k and at the next two
  // lower levels j, from phi_{j+1}(n+1) = d + sum_{i=j+1..k} phi*_i.
  e.err = hs * std::abs(g_[k] - g_[k + 1]) * norm(d_);
  e.erk = orderError(k, hs, d_);
  tmp_ = d_;
  int i = k;
  for (int down = 1; down <= 2 && level_ - down >= 0; ++down) {
    const int j = kOrders[level_ - down];
    for (; i > j; --i) tmp_ += phis_.col(i);
    (down == 1 ? e.erkm1 : e.erkm2) = orderError(j, hs, tmp_);
  }
  return e;
}

// Lower the level when the next lower one (or the one below it) would have done no worse
// (S&G 6.2); never down to order 1, which is kept for starts.
bool AbmPece::lowerOrder(const Estimates& e) const {
  return level_ >= 2 && std::max(e.erkm1, e.erkm2) <= e.erk;
}

// C: y = y_p + hs g_{k+1} d (order k + 1), then projection on the predicted factorization and
// E: accelerations and multipliers at the corrected, projected state.
void AbmPece::correctAndProject(Dae& dae, State& s, double t1, double hs) {
  const long n = s.q.size();
  const double c = hs * g_[order() + 1];
  s.q = yp_.head(n) + c * d_.head(n);
  s.v = yp_.tail(n) + c * d_.tail(n);
  s.t = t1;
  acc_.project(dae, t1, s.q, s.v, options_.tolerance, true);
  acc_.solveFactored(dae, s.a, s.lambda);
  if (!s.q.allFinite() || !s.v.allFinite() || !s.a.allFinite())
    throw StepFailure("non-finite state (the model is unstable)");
}

// After an accepted sub-step: the differences at t_{n+1}, the order of the next sub-step
// and its size (S&G 6.3, with levels for orders).
double AbmPece::updateHistory(const State& s, const Estimates& e, double hs) {
  const long n = s.q.size();
  // phi_1(n+1) = f_{n+1}, phi_{i+1}(n+1) = phi_i(n+1) - phi*_i(n), for every difference held.
  phi_.col(1).head(n) = s.v;
  phi_.col(1).tail(n) = s.a;
  for (int i = 1; i <= valid_ && i + 1 < kCols; ++i)
    phi_.col(i + 1) = phi_.col(i) - phis_.col(i);
  valid_ = std::min(valid_ + 1, kCols - 1);
  psi_ = psin_;

  // Order: in phase 1 up a level as soon as the differences allow; otherwise the level among
  // the next lower, this one and the next higher whose error allows the longest step.
  const int k = order();
  const int top = static_cast<int>(kOrders.size()) - 1;
  const bool lower = lowerOrder(e);
  if (lower || level_ == top) phase1_ = false;
  auto ratio = [](double err, int j) {
    return err > 0 ? std::pow(0.5 / err, 1.0 / (j + 1)) : std::numeric_limits<double>::infinity();
  };
  double erk = e.erk;
  if (phase1_) {
    if (valid_ >= kOrders[level_ + 1]) ++level_;
  } else if (lower) {
    --level_;
    erk = e.erkm1;
  } else {
    double best = ratio(erk, k);
    int pick = level_;
    if (level_ >= 2 && ratio(e.erkm1, kOrders[level_ - 1]) >= best) {
      pick = level_ - 1;
      best = ratio(e.erkm1, kOrders[level_ - 1]);
    }
    if (level_ < top && valid_ >= kOrders[level_ + 1] + 1) {
      const int up = kOrders[level_ + 1];
      tmp_ = phi_.col(up + 1);
      const double erkp = orderError(up, hs, tmp_);
      if (ratio(erkp, up) > best) pick = level_ + 1, erk = erkp;
    }
    if (pick == level_ - 1) erk = e.erkm1;
    level_ = pick;
  }

  // Step: double, keep, or shrink to the size aimed at half the tolerance.
  const int j = order();
  double r = 2.0;
  if (!phase1_ && erk * std::ldexp(1.0, j + 1) > 0.5)
    r = erk <= 0.5 ? 1.0 : std::clamp(std::pow(0.5 / erk, 1.0 / (j + 1)), 0.5, 0.9);
  return r * hs;
}

// A tolerance the arithmetic cannot meet: round-off of y alone above half of it (S&G's test,
// in the shared norm).
void AbmPece::checkTolerance(const State& s, double t) {
  const long n = s.q.size();
  y_.head(n) = s.q;
  y_.tail(n) = s.v;
  if (2 * kUnitRoundoff * norm(y_) > 0.5) {
    std::ostringstream msg;
    msg << "abm-pece at t = " << t << " s: rtol = " << options_.rtol
        << " is below what double precision resolves for this state; raise rtol (or atol)";
    throw StepFailure(msg.str());
  }
}

void AbmPece::stepAdaptive(Dae& dae, State& s, double h) {
  if (s.q != qn_ || s.v != vn_) restartAdaptive(s);  // changed from outside: start again
  checkTolerance(s, s.t);
  stepper_.advance(*this, dae, s, h, stats_, kTraits.name);
  qn_ = s.q;
  vn_ = s.v;
}

double AbmPece::attemptSubStep(Dae& dae, State& s, double hs, double t1) {
  est_ = predictAndEstimate(dae, s, t1, hs);
  if (est_.err <= 1.0) {
    failures_ = 0;
    correctAndProject(dae, s, t1, hs);
  }
  return est_.err;
}

double AbmPece::acceptSubStep(const State& s, double hs, double) {
  ++order_counts_[order()];
  return updateHistory(s, est_, hs);
}

// A rejected sub-step: retry shorter (at most half), a level lower when lower levels did
// better, at order 1 from the third failure in a row.
double AbmPece::rejectSubStep(double hs, double err) {
  ++failures_;
  phase1_ = false;
  const int k = order();
  if (lowerOrder(est_)) --level_;
  if (failures_ >= 3) level_ = 0;
  return hs * (std::isfinite(err) ? std::clamp(0.9 * std::pow(err, -1.0 / (k + 1)), 0.1, 0.5)
                                  : 0.1);
}

}  // namespace flexmbd
