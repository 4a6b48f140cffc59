#include "integrators/step_control.h"
#include "util/stop.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace flexmbd {

void ErrorNorm::initialize(const Eigen::VectorXd& scale, const IntegratorOptions& o) {
  rtol_ = o.rtol;
  span_ = o.time_span;
  scale_ = scale;
  atol_.resize(scale.size());
  for (long i = 0; i < scale.size(); ++i) atol_[i] = o.atol > 0 ? o.atol : o.rtol * scale[i];
}

double ErrorNorm::operator()(const Eigen::VectorXd& e, const Eigen::VectorXd& y0,
                             const Eigen::VectorXd& y1) const {
  double err = 0.0;
  for (long i = 0; i < e.size(); ++i) {
    const double w = atol_[i] + rtol_ * std::max(std::abs(y0[i]), std::abs(y1[i]));
    err = std::max(err, std::abs(e[i]) / w);
  }
  return std::isfinite(err) && e.allFinite() ? err : std::numeric_limits<double>::infinity();
}

double ErrorNorm::perUnitStep(const Eigen::VectorXd& e, const Eigen::VectorXd& y0,
                              const Eigen::VectorXd& y1, double hs, double call,
                              double floor) const {
  const double f = hs / (span_ > 0 ? span_ : call);
  double err = 0.0;
  for (long i = 0; i < e.size(); ++i) {
    const double y = std::max(std::abs(y0[i]), std::abs(y1[i]));
    const double w = std::max((atol_[i] + rtol_ * y) * f, floor * (scale_[i] + y));
    err = std::max(err, std::abs(e[i]) / w);
  }
  return std::isfinite(err) && e.allFinite() ? err : std::numeric_limits<double>::infinity();
}

double StepRule::accepted(double err) const {
  const double r = err > 0 ? std::clamp(0.9 * std::pow(err, -exponent), shrink, grow) : grow;
  return hold && r >= 1.0 && r < 1.2 ? 1.0 : r;
}

double StepRule::rejected(double err) const {
  return std::isfinite(err) ? std::clamp(0.9 * std::pow(err, -exponent), shrink, 0.9) : 0.5;
}

void AdaptiveStepper::initialize(const State& s, double initial_step) {
  h_next_ = initial_step;
  saved_ = s;
}

void AdaptiveStepper::advance(SubStepper& m, Dae& dae, State& s, double h,
                              IntegratorStats& stats, const char* who) {
  const double t_end = s.t + h;
  const double floor = 1e-12 * std::max(std::abs(t_end), h);
  if (!(h_next_ > 0)) h_next_ = h;
  double t_plan = s.t, hs = h;
  long k = 1, done = 0;
  bool plan = true;
  for (;;) {
    checkStop();  // a cancelled run stops between two sub-steps
    if (plan) {
      t_plan = s.t;
      const double rest = t_end - s.t;
      k = std::max(1L, static_cast<long>(std::ceil(rest / h_next_ * (1 - 1e-12))));
      hs = rest / static_cast<double>(k);
      done = 0;
      plan = false;
    }
    const double t1 = done + 1 == k ? t_end : t_plan + static_cast<double>(done + 1) * hs;
    saved_ = s;
    const double err = m.attemptSubStep(dae, s, hs, t1);
    if (!(err <= 1.0)) {
      s = saved_;
      ++stats.rejected;
      h_next_ = m.rejectSubStep(hs, err);
      if (!(h_next_ >= floor)) {
        std::ostringstream msg;
        msg.precision(12);
        msg << who << " step from t = " << s.t << " s: needs a sub-step below " << floor
            << " s (last tried " << hs << " s: ";
        if (std::isfinite(err)) msg << "local error " << err << " times the tolerance";
        else msg << m.failure();
        msg << "): the tolerance cannot be met (stiff, discontinuous, singular, or rtol near "
               "round-off; try a looser rtol or an implicit integrator)";
        throw StepFailure(msg.str());
      }
      plan = true;
      continue;
    }
    s.t = t1;
    ++stats.steps;
    ++done;
    const double next = m.acceptSubStep(s, hs, err);
    if (next > 0) {
      h_next_ = next;
      plan = true;
    }
    if (done == k) return;
  }
}

}  // namespace flexmbd
