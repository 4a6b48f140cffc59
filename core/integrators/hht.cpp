#include "integrators/hht.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace flexmbd {

namespace {

// Why the last attempt failed (static text: no allocation in a step).
const char* const kNotConverged = "Newton iteration did not converge";

// Newton's tolerance is never asked below this (relative to scale + |q|), and the error
// estimate, which carries that iteration error, is held no tighter than a few times it.
constexpr double kRoundoff = 16 * std::numeric_limits<double>::epsilon();
constexpr double kErrorFloor = 4 * kRoundoff;

// The residual test's margin between the estimated next correction and the tolerance.
constexpr double kResidualMargin = 1e6;
// A kept Newton matrix converges linearly: an iterate is accepted when the error the
// contraction leaves, rho / (1 - rho) times the last correction, is within this share of the
// tolerance. Adaptive steps hold the Newton tolerance at a tenth of the local error allowed,
// and a share of 1 keeps the iteration error out of the estimate. A fixed step has no such
// bound: a matrix factored at the step's own predictor leaves only a quadratic remainder, and
// with a share of 1 a kept one left up to the tolerance per step, which added up over the
// steps to the discretization error of a 2e-3 s pendulum step (tests/analysis/test_tradeoff.cpp)
// and of a converged modal beam (tests/bodies/modal/test_modal_scenes.cpp); a share of 0.01
// keeps both as with full Newton.
constexpr double kStaleMarginAdaptive = 1.0;
constexpr double kStaleMarginFixed = 0.01;
// A contraction rate measured with the kept matrix is reused, with this safety factor, to
// accept one correction, for at most kRhoReuse steps before it is measured again.
constexpr double kRhoSafety = 2.0;
constexpr int kRhoReuse = 8;
constexpr double kReuseCorrection = 10.0;

// Two steps are the same (the same Newton matrix) to this relative tolerance.
bool sameStep(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(a, b); }

}  // namespace

Hht::Hht(const IntegratorOptions& o, Scheme scheme)
    : options_(o),
      scheme_(scheme),
      newton_matrix_(NewtonMatrix::AcrossSteps) {
  if (scheme_ == Scheme::Hht) {
    alpha_m_ = 0.0;
    alpha_f_ = -options_.alpha;
  } else {
    const double alpha = options_.alpha;
    const double rho = options_.rho_infinity >= 0 ? options_.rho_infinity : (1 + alpha) / (1 - alpha);
    alpha_m_ = (2 * rho - 1) / (rho + 1);
    alpha_f_ = rho / (rho + 1);
  }
  gamma_ = 0.5 + alpha_f_ - alpha_m_;
  beta_ = (gamma_ + 0.5) * (gamma_ + 0.5) / 4;
  kappa_ = (1 - alpha_f_) / (1 - alpha_m_);
  error_constant_ = 1.0 / 12 + (gamma_ - 0.5) * (gamma_ - 0.5) / 4;
}

void Hht::initialize(Dae& dae, const State& s) {
  const int n = dae.numCoordinates(), m = dae.numConstraints();
  x_ = s.a;  // the run starts with x0 = a0
  x0_ = x1_ = xm_ = s.a;
  xc_ = Eigen::VectorXd::Zero(n);
  solver_ = makeKktSolver(options_.linear_solver);
  solver_->analyze(dae.kkt(), dae.heldKktRows());
  Ma_ = CL_ = a_ = q_ = v_ = w_ = wv_ = da_ = e_ = q0_ = a_prev_ = a_start_ = Eigen::VectorXd::Zero(n);
  lambda_ = dl_ = lambda_prev_ = lambda_start_ = Eigen::VectorXd::Zero(m);
  rhs_ = Eigen::VectorXd::Zero(n + m);
  saved_ = s;
  h_prev_ = factored_h_ = 0.0;
  rho_ = -1.0;
  rho_age_ = 0;
  stats_ = IntegratorStats{};
  if (adaptive()) {
    norm_.initialize(dae.coordinateScale(), options_);
    stepper_.initialize(s, options_.initial_step);
  }
}

void Hht::newtonWeights(const Dae& dae, const State& s, double h) {
  // Newton tolerance on the corrections of q (and, with a reused matrix, of v): tolerance
  // (scale + |y|); adaptive: at most a tenth of the local error allowed in the step, the
  // error weight times h / span (error per unit step), but not below what round-off resolves.
  const Eigen::VectorXd& scale = dae.coordinateScale();
  const bool adaptive = options_.rtol > 0;
  const double share = adaptive ? 0.1 / norm_.perUnitStep(h, call_) : 0.0;
  for (long i = 0; i < s.q.size(); ++i) {
    double tq = options_.tolerance * (scale[i] + std::abs(s.q[i]));
    double tv = options_.tolerance * (scale[i] + std::abs(s.v[i]));
    if (adaptive) {
      tq = std::max(std::min(tq, share * norm_.weight(i, s.q[i])),
                    kRoundoff * (scale[i] + std::abs(s.q[i])));
      tv = std::max(std::min(tv, share * norm_.weight(i, s.v[i])),
                    kRoundoff * (scale[i] + std::abs(s.v[i])));
    }
    w_[i] = 1.0 / tq;
    wv_[i] = 1.0 / tv;
  }
}

void Hht::prepare(Dae& dae, const State& s, double h) {
  // The pseudo-acceleration at the step start (kept as is when the step changes: see
  // docs/design.md) and the part of x1 known there: x1 = x_c + kappa a1.
  x0_ = x_;
  xc_ = (alpha_f_ * s.a - alpha_m_ * x0_) / (1 - alpha_m_);
  a_ = s.a;
  lambda_ = s.lambda;
  // The Newton start: a and lambda extrapolated linearly from the last two accepted steps
  // (at a small step the predictor's velocity error is then O(h^3) instead of O(h^2), and a
  // kept matrix converges in fewer corrections).
  if (h_prev_ > 0) {
    a_ += (h / h_prev_) * (s.a - a_prev_);
    lambda_ += (h / h_prev_) * (s.lambda - lambda_prev_);
  }
  newtonWeights(dae, s, h);
}

double Hht::residual(Dae& dae, const State& s, double h) {
  const int n = dae.numCoordinates(), m = dae.numConstraints();
  q_ = s.q + h * s.v + h * h * ((0.5 - beta_) * x0_ + beta_ * (xc_ + kappa_ * a_));
  v_ = s.v + h * ((1 - gamma_) * x0_ + gamma_ * (xc_ + kappa_ * a_));
  dae.evaluate(s.t + h, q_, v_);
  ++stats_.evaluations;
  dae.massTimes(a_, Ma_);
  dae.constraintForces(lambda_, CL_);
  rhs_.head(n) = -(Ma_ + CL_ - dae.Q());
  rhs_.tail(m) = -dae.phi() / (beta_ * kappa_ * h * h);
  return rhs_.allFinite() ? rhs_.norm() : std::numeric_limits<double>::infinity();
}

bool Hht::attempt(Dae& dae, State& s, double h) {
  const int n = dae.numCoordinates(), m = dae.numConstraints();
  const double bk = beta_ * kappa_;
  const KktCoefficients c{1.0, bk * h * h, gamma_ * kappa_ * h, 1.0};
  prepare(dae, s, h);
  double merit = std::numeric_limits<double>::infinity(), theta = 1.0;
  double last_err = std::numeric_limits<double>::infinity();
  // The factorization of an earlier step is reused when the policy allows it and h is the same
  // (stale until the matrix is factored again in this step).
  bool stale = newton_matrix_ == NewtonMatrix::AcrossSteps && sameStep(factored_h_, h);
  bool refactor = !stale;
  int backtracks = 0;
  double last_ev = std::numeric_limits<double>::infinity();
  for (int it = 0; it < options_.max_iterations + backtracks; ++it) {
    const double norm = residual(dae, s, h);
    // Backtracking: a Newton step that increased the residual is halved (at most 6 times).
    if (norm > merit && backtracks < 6) {
      theta *= 0.5;
      ++backtracks;
      a_ -= theta * da_;
      lambda_ -= theta * dl_;
      continue;
    }
    if (!std::isfinite(norm)) {
      last_reason_ = "non-finite residual";
      return false;
    }
    // Residual test, beside the correction test below: after a correction, the next one is
    // about last_err * norm / merit (its share of the residual that remains). Residual and
    // correction norms weigh the rows differently (a stiff direction's large force error is a
    // small correction), so the estimate is trusted only with a margin of kResidualMargin: it
    // recognises the step that one correction solved to round-off (a system linear in its
    // unknowns, as a modal body's elastic coordinates are, with the matrix at the iterate),
    // without a second solve.
    if (it > 0 && backtracks == 0 && std::isfinite(merit) && merit > 0 &&
        kResidualMargin * (norm / merit) * std::max(last_err, stale ? last_ev : 0.0) <= 1.0) {
      finish(s, h);
      return true;
    }
    merit = norm;
    theta = 1.0;
    // Newton matrix at the iterate, kept for the next iteration while the corrections shrink
    // at least fivefold (modified Newton); a backtracked step always refactors.
    ++stats_.newton_iterations;
    const bool factor_now =
        refactor || backtracks > 0 || newton_matrix_ == NewtonMatrix::EveryIteration;
    if (factor_now) {
      dae.assembleKkt(a_, lambda_, c);
      factored_h_ = 0.0;
      rho_ = -1.0;
      stale = false;
      if (!solver_->factorize(dae.kkt())) {
        last_reason_ = "singular Newton matrix (redundant constraints or a singular configuration)";
        return false;
      }
      factored_h_ = h;
    }
    solver_->solve(rhs_);
    da_ = rhs_.head(n);
    dl_ = rhs_.tail(m);
    a_ += da_;
    lambda_ += dl_;
    const double err = (bk * h * h * da_.cwiseProduct(w_)).lpNorm<Eigen::Infinity>();
    // A matrix from an earlier step converges only linearly, at a rate rho measured from two
    // corrections with it in this step (or, for the step's first correction, the rate last
    // measured with it, times kRhoSafety): then the error left, rho / (1 - rho) times the
    // larger of the position and the velocity correction gamma kappa h da (1/h larger than
    // the position's), must be within kStaleMargin* of the tolerance too.
    bool converged = err <= 1.0;
    if (stale) {
      const double ev = (gamma_ * kappa_ * h * da_.cwiseProduct(wv_)).lpNorm<Eigen::Infinity>();
      const bool measured = std::isfinite(last_err) && last_err > 0;
      double rho = 1.0;
      if (measured) {
        rho = rho_ = err / last_err;
        rho_age_ = 0;
      } else if (rho_ >= 0 && rho_age_ < kRhoReuse) {
        rho = kRhoSafety * rho_;
      }
      // With the rate known, the test is on the error this correction leaves, not on the
      // correction: a nearly exact kept matrix (a modal body's linear elastic coordinates,
      // rho ~ 1e-11) converges in one correction larger than the tolerance. A rate carried
      // over from an earlier step is trusted only for a first correction within
      // kReuseCorrection tolerances (the step stayed near its prediction).
      const double margin = adaptive() ? kStaleMarginAdaptive : kStaleMarginFixed;
      if (ev != 0.0)
        converged = rho < 1 && std::max(ev, err) * rho / (1 - rho) <= margin &&
                    (measured || err <= kReuseCorrection);
      if (converged && !measured) ++rho_age_;
      last_ev = ev;
    }
    refactor = err > 0.2 * last_err;
    last_err = err;
    if (converged) {
      finish(s, h);
      return true;
    }
  }
  last_reason_ = kNotConverged;
  return false;
}

void Hht::finish(State& s, double h) {
  a_start_ = s.a;
  lambda_start_ = s.lambda;
  x1_ = xc_ + kappa_ * a_;
  s.q = s.q + h * s.v + h * h * ((0.5 - beta_) * x0_ + beta_ * x1_);
  s.v = s.v + h * ((1 - gamma_) * x0_ + gamma_ * x1_);
  s.a = a_;
  s.lambda = lambda_;
  s.t += h;
}

void Hht::accept(double h) {
  x_ = x1_;
  xm_ = x0_;
  a_prev_ = a_start_;
  lambda_prev_ = lambda_start_;
  h_prev_ = h;
}

void Hht::step(Dae& dae, State& s, double h) {
  if (!adaptive()) return stepFixed(dae, s, h);
  call_ = h;
  stepper_.advance(*this, dae, s, h, stats_, traits().name);
}

double Hht::attemptSubStep(Dae& dae, State& s, double hs, double t1) {
  q0_ = s.q;
  if (!attempt(dae, s, hs)) return std::numeric_limits<double>::infinity();
  s.t = t1;
  // e_i = C h^2 h a_dot_i, a_dot from the pseudo-accelerations over the last two steps,
  // (x1 - x_-1) / (h + h_prev): over one step, x1 - x0 also carries the alternating modes that
  // the schemes damp only by rho per step (unresolved stiff modes, the index-3 multipliers'
  // parasitic mode, excited by every change of step); the two-step difference cancels them.
  // The run's first step uses x1 - x0. Error per unit step (step_control.h).
  const bool two = h_prev_ > 0;
  const double f = two ? hs / (hs + h_prev_) : 1.0;
  e_ = (error_constant_ * hs * hs * f) * (x1_ - (two ? xm_ : x0_));
  return norm_.perUnitStep(e_, q0_, s.q, hs, call_, kErrorFloor);
}

double Hht::acceptSubStep(const State&, double hs, double err) {
  accept(hs);
  const double r = rule_.accepted(err);
  return r == 1.0 ? 0.0 : hs * r;
}

double Hht::rejectSubStep(double hs, double err) { return hs * rule_.rejected(err); }

void Hht::stepFixed(Dae& dae, State& s, double h) {
  // Try the step; on failure split it in halves, recursively, up to max_halvings levels
  // (the soft-start pieces count as levels already used).
  struct Pending {
    double h;
    int level;
  };
  Pending stack[64];
  int top = 0;
  if (stats_.steps == 0) {
    // Soft start: the run's first step as h/16, h/16, h/8, h/4, h/2 (pushed last-first). From
    // rest, the free-fall prediction of the first step is far from the stiff response near
    // supports, and full steps there overshoot on fine ANCF meshes.
    stack[top++] = {h / 2, 1};
    stack[top++] = {h / 4, 2};
    stack[top++] = {h / 8, 3};
    stack[top++] = {h / 16, 4};
    stack[top++] = {h / 16, 4};
  } else {
    stack[top++] = {h, 0};
  }
  while (top > 0) {
    const Pending p = stack[--top];
    saved_ = s;
    if (attempt(dae, s, p.h)) {
      accept(p.h);
      ++stats_.steps;
      continue;
    }
    s = saved_;
    ++stats_.rejected;
    if (p.level >= options_.max_halvings) {
      std::ostringstream msg;
      msg << traits().name << " step from t = " << s.t
          << " s failed with h = " << p.h << " s: " << reason();
      throw StepFailure(msg.str());
    }
    stack[top++] = {p.h / 2, p.level + 1};
    stack[top++] = {p.h / 2, p.level + 1};
  }
}

std::string Hht::reason() const {
  std::string r = last_reason_;
  if (last_reason_ == kNotConverged)
    r += " in " + std::to_string(options_.max_iterations) + " iterations";
  return r;
}

IntegratorStats Hht::stats() const {
  IntegratorStats st = stats_;
  st.factorizations = solver_ ? solver_->factorizations() : 0;
  return st;
}

}  // namespace flexmbd
