#include "integrators/hht.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace flexmbd {

Hht::Hht(const IntegratorOptions& o, Scheme scheme) : options_(o), scheme_(scheme) {
  const double alpha = options_.alpha;
  if (scheme_ == Scheme::Hht) {
    beta_ = (1 - alpha) * (1 - alpha) / 4;
    gamma_ = 0.5 - alpha;
  } else {
    const double rho = options_.rho_infinity >= 0 ? options_.rho_infinity : (1 + alpha) / (1 - alpha);
    alpha_m_ = (2 * rho - 1) / (rho + 1);
    alpha_f_ = rho / (rho + 1);
    gamma_ = 0.5 + alpha_f_ - alpha_m_;
    beta_ = (gamma_ + 0.5) * (gamma_ + 0.5) / 4;
  }
}

void Hht::initialize(Dae& dae, const State& s) {
  const int n = dae.numCoordinates(), m = dae.numConstraints();
  x_ = x_saved_ = s.a;  // generalized-alpha starts with x0 = a0
  xc_ = Eigen::VectorXd::Zero(n);
  solver_ = makeKktSolver(options_.linear_solver);
  solver_->analyze(dae.kkt());
  F0_ = Ma_ = CL_ = a_ = q_ = v_ = w_ = da_ = Eigen::VectorXd::Zero(n);
  lambda_ = dl_ = Eigen::VectorXd::Zero(m);
  rhs_ = Eigen::VectorXd::Zero(n + m);
}

bool Hht::attempt(Dae& dae, State& s, double h) {
  const int n = dae.numCoordinates(), m = dae.numConstraints();
  const bool hht = scheme_ == Scheme::Hht;
  // HHT weights the forces (1 + alpha) at t1 and -alpha at t0; generalized-alpha takes them
  // at t1 only.
  const double alpha = hht ? options_.alpha : 0.0;
  const double beta = beta_, gamma = gamma_;
  // The Newmark acceleration x1 = x_c + kappa a1 (HHT: x = a, x_c = 0, kappa = 1).
  const double kappa = (1 - alpha_f_) / (1 - alpha_m_);
  const Eigen::VectorXd& x0 = hht ? s.a : x_;
  if (hht) xc_.setZero();
  else xc_ = (alpha_f_ * s.a - alpha_m_ * x_) / (1 - alpha_m_);
  const Eigen::VectorXd& xc = xc_;
  const double t1 = s.t + h;
  // (Phi_q^T lambda - Q) at the start of the step (HHT only).
  if (hht) {
    dae.evaluate(s.t, s.q, s.v);
    ++stats_.evaluations;
    dae.constraintForces(s.lambda, F0_);
    F0_ -= dae.Q();
  } else {
    F0_.setZero();
  }
  const double bk = beta * kappa;
  const KktCoefficients c{1.0, (1 + alpha) * bk * h * h, (1 + alpha) * gamma * kappa * h, 1 + alpha};
  a_ = s.a;
  lambda_ = s.lambda;
  // Convergence weights on the position correction dq = beta kappa h^2 da.
  w_ = (options_.tolerance * (dae.coordinateScale().array() + s.q.array().abs())).inverse();
  double merit = std::numeric_limits<double>::infinity(), theta = 1.0;
  double last_err = std::numeric_limits<double>::infinity();
  bool refactor = true;
  int backtracks = 0;
  for (int it = 0; it < options_.max_iterations + backtracks; ++it) {
    q_ = s.q + h * s.v + h * h * ((0.5 - beta) * x0 + beta * (xc + kappa * a_));
    v_ = s.v + h * ((1 - gamma) * x0 + gamma * (xc + kappa * a_));
    dae.evaluate(t1, q_, v_);
    ++stats_.evaluations;
    // Residual [r1; r2] at the iterate.
    dae.massTimes(a_, Ma_);
    dae.constraintForces(lambda_, CL_);
    rhs_.head(n) = -(Ma_ + (1 + alpha) * (CL_ - dae.Q()) - alpha * F0_);
    rhs_.tail(m) = -dae.phi() / (bk * h * h);
    const double norm = rhs_.allFinite() ? rhs_.norm() : std::numeric_limits<double>::infinity();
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
    merit = norm;
    theta = 1.0;
    // Newton matrix at the iterate, kept for the next iteration while the corrections shrink
    // at least fivefold (modified Newton); a backtracked step always refactors.
    ++stats_.newton_iterations;
    if (refactor || backtracks > 0) {
      dae.assembleKkt(a_, lambda_, c);
      ++stats_.factorizations;
      if (!solver_->factorize(dae.kkt())) {
        last_reason_ = "singular Newton matrix (redundant constraints or a singular configuration)";
        return false;
      }
    }
    solver_->solve(rhs_);
    da_ = rhs_.head(n);
    dl_ = rhs_.tail(m);
    a_ += da_;
    lambda_ += dl_;
    const double err = (bk * h * h * da_.cwiseProduct(w_)).lpNorm<Eigen::Infinity>();
    refactor = err > 0.2 * last_err;
    last_err = err;
    if (err <= 1.0) {
      s.q = s.q + h * s.v + h * h * ((0.5 - beta) * x0 + beta * (xc + kappa * a_));
      s.v = s.v + h * ((1 - gamma) * x0 + gamma * (xc + kappa * a_));
      if (!hht) x_ = xc + kappa * a_;  // x0 of the next step (x0 is x_: used above first)
      s.a = a_;
      s.lambda = lambda_;
      s.t = t1;
      return true;
    }
  }
  last_reason_ = "Newton iteration did not converge in " + std::to_string(options_.max_iterations) +
                 " iterations";
  return false;
}

void Hht::step(Dae& dae, State& s, double h) {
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
    x_saved_ = x_;
    if (attempt(dae, s, p.h)) {
      ++stats_.steps;
      continue;
    }
    s = saved_;
    x_ = x_saved_;
    ++stats_.rejected;
    if (p.level >= options_.max_halvings) {
      std::ostringstream msg;
      msg << (scheme_ == Scheme::Hht ? "HHT" : "generalized-alpha") << " step from t = " << s.t
          << " s failed with h = " << p.h << " s: " << last_reason_;
      throw StepFailure(msg.str());
    }
    stack[top++] = {p.h / 2, p.level + 1};
    stack[top++] = {p.h / 2, p.level + 1};
  }
}

IntegratorStats Hht::stats() const {
  IntegratorStats st = stats_;
  st.factorizations = solver_ ? solver_->factorizations() : 0;
  return st;
}

}  // namespace flexmbd
