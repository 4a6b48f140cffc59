#include "simulation.h"

#include <chrono>

#include <cmath>
#include <ctime>
#include <sstream>

#include "analysis/initial_conditions.h"
#include "analysis/stiffest_mode.h"
#include "analysis/static_equilibrium.h"
#include "bodies/registry.h"
#include "model/compile.h"
#include "util/cpu_clock.h"

namespace flexmbd {

namespace {

// No applied forces or torques, no prescribed motion, no dampers or friction: the total energy
// (kinetic, gravity, springs, bushings, contact, strain) is a constant of the exact motion.
bool isConservative(const spec::Model& m) {
  using F = spec::ForceType;
  for (const auto& f : m.forces) {
    const bool spring = f.type == F::SpringDamper || f.type == F::RotationalSpringDamper;
    const bool bushing = f.type == F::Bushing;
    const bool contact = f.type == F::Contact;
    if (!spring && !bushing && !contact) return false;  // applied loads
    if ((spring || contact) && f.damping != 0.0) return false;
    if (contact && f.friction != 0.0) return false;
    if (bushing)
      for (double c : f.damping6)
        if (c != 0.0) return false;
  }
  for (const auto& j : m.joints)
    if (j.type == spec::JointType::Motion) return false;
  for (const auto& b : m.bodies)
    if (b.material.damping.stiffness_proportional != 0.0 || b.material.damping.mass_proportional != 0.0)
      return false;
  return true;
}

// An unknown integrator name is reported before the model's own problems.
void checkIntegrator(const spec::Model& model, std::vector<spec::Issue>& errors, size_t at) {
  try {
    makeIntegrator(model.solver.integrator, IntegratorOptions{});
  } catch (const std::invalid_argument& e) {
    errors.insert(errors.begin() + static_cast<long>(at),
                  spec::Issue{"solver.integrator", e.what()});
  }
}

std::string at(double t) {
  std::ostringstream s;
  s << "at t = " << t << " s: ";
  return s.str();
}

// A run stopped from outside: cancelled (by its client or a server stopping) or over a limit
// (failed, with the limit and the time as its error).
void stopped(RunResult& r, StopReason reason, const std::string& why, double t) {
  if (reason == StopReason::cancelled) {
    r.status = "cancelled";
  } else if (reason == StopReason::shutdown) {
    r.status = "cancelled";
    r.error = at(t) + why;
  } else {
    r.status = "failed";
    r.error = at(t) + why;
  }
}

}  // namespace

std::unique_ptr<Simulation> Simulation::create(const spec::Model& model,
                                               std::vector<spec::Issue>& errors) {
  const size_t before = errors.size();
  std::shared_ptr<const Model> compiled = compileSystem(model, errors);
  if (!compiled) {
    checkIntegrator(model, errors, before);
    return nullptr;
  }
  return create(std::move(compiled), model, errors);
}

std::unique_ptr<Simulation> Simulation::create(std::shared_ptr<const Model> compiled,
                                               const spec::Model& model,
                                               std::vector<spec::Issue>& errors) {
  const size_t before = errors.size();
  if (!compiled) {
    errors.push_back({"", "no compiled model"});
    return nullptr;
  }
  checkIntegrator(model, errors, before);
  std::unique_ptr<Simulation> sim(new Simulation());
  sim->model_ = model;
  sim->compiled_ = std::move(compiled);
  sim->data_ = std::make_unique<Data>(*sim->compiled_, model.solver.threads);
  sim->system_ = std::make_unique<SystemDae>(*sim->compiled_, *sim->data_);
  sim->sensors_ = std::make_unique<SensorSet>(model, *sim->compiled_, errors);
  if (errors.size() > before) return nullptr;
  return sim;
}

std::string Simulation::divergence(double energy) const {
  if (!state_.q.allFinite() || !state_.v.allFinite() || !state_.a.allFinite())
    return "the state became non-finite (NaN or Inf)";
  const double phi = system_->phi().size() ? system_->phi().lpNorm<Eigen::Infinity>() : 0.0;
  if (phi > model_.solver.max_constraint_violation) {
    std::ostringstream s;
    s << "constraint violation " << phi << " exceeds solver.max_constraint_violation = "
      << model_.solver.max_constraint_violation;
    return s.str();
  }
  if (conservative_ && energy - energy0_ > 0.1 * peak_exchange_ + 1e-4 * energy_scale_) {
    std::ostringstream s;
    s << "the total energy of this conservative model rose by " << energy - energy0_
      << " J (more than a tenth of its largest kinetic + strain energy, " << peak_exchange_
      << " J): a numerical instability, or a step too large for the stiffest mode";
    return s.str();
  }
  if (std::abs(energy) > 1e8 * energy_scale_) {
    std::ostringstream s;
    s << "mechanical energy blew up (" << energy << " J against a scale of " << energy_scale_
      << " J)";
    return s.str();
  }
  return "";
}

RunResult Simulation::run(const RowCallback& onRow, const ProgressCallback& progress,
                          const std::atomic<bool>* cancel, const StopLimits& limits) {
  ThreadPool* pool = data_->pool.get();
  const auto cpu = [pool] { return threadCpuSeconds() + (pool ? pool->workerCpuSeconds() : 0.0); };
  const double cpu0 = cpu();
  const auto wall0 = std::chrono::steady_clock::now();
  StopScope stop(cancel, limits);
  RunResult r = model_.solver.analysis == "static" ? runStatic(onRow)
                                                   : runDynamic(onRow, progress, stop);
  r.cpu_s = cpu() - cpu0;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.threads = pool ? pool->size() : 1;
  return r;
}

RunResult Simulation::runStatic(const RowCallback& onRow) {
  RunResult r;
  const spec::Solver& so = model_.solver;
  state_.t = 0.0;
  std::vector<double> row(columns().size());
  StaticOptions o;
  o.load_steps = so.load_steps;
  o.max_iterations = so.max_iterations;
  o.tolerance = so.tolerance;
  o.linear_solver = so.linear_solver;
  try {
    consistentInitialConditions(*system_, state_, so.linear_solver);
    // One row per load step; the t column holds the load factor.
    const StaticReport rep = solveStatic(*system_, state_, o, [&](double f) {
      sensors_->sample(*system_, state_, row.data());
      onRow(f, row);
      r.t = f;
      ++r.stats.steps;
    });
    r.stats.newton_iterations = rep.iterations;
    r.stats.factorizations = rep.factorizations;
  } catch (const Stopped& e) {
    stopped(r, e.reason, e.what(), r.t);
  } catch (const std::exception& e) {
    r.status = "failed";
    r.error = std::string("static analysis: ") + e.what();
  }
  return r;
}

// A fixed step against the stiffest mode at t = 0: beyond an explicit integrator's stability
// limit (its traits: omega h on the imaginary axis) the run will diverge; an implicit
// integrator stays stable but damps the unresolved mode (omega h > 1).
void Simulation::checkStep(const IntegratorTraits& traits, double h, RunResult& r) {
  StiffestMode mode;
  try {
    mode = stiffestMode(*system_, state_, model_.solver.linear_solver);
  } catch (const std::exception&) {
    return;  // the integrator reports a singular system itself
  }
  r.stiffest_hz = mode.omega / (2 * M_PI);
  const std::string name = traits.name;
  const double wh = mode.omega * h;
  const bool explicit_ = !traits.implicit;
  const double limit = traits.stability_limit;
  std::ostringstream msg;
  msg.precision(3);
  if (explicit_ && wh > limit) {
    msg << "the step h = " << h << " s is beyond " << name << "'s stability limit for the stiffest "
        << "mode (" << r.stiffest_hz << " Hz, omega h = " << wh << " > " << limit
        << "): expect divergence; take h < " << limit / mode.omega
        << " s or an implicit integrator (hht, generalized-alpha)";
    r.warnings.push_back(msg.str());
  } else if (!explicit_ && wh > 1.0) {
    msg << "the stiffest mode (" << r.stiffest_hz << " Hz) is not resolved by h = " << h
        << " s (omega h = " << wh << "): " << name << " damps it numerically; take h < "
        << 1.0 / mode.omega << " s if it matters";
    r.warnings.push_back(msg.str());
  }
}

RunResult Simulation::runDynamic(const RowCallback& onRow, const ProgressCallback& progress,
                                 StopScope& stop) {
  RunResult r;
  const spec::Solver& so = model_.solver;
  IntegratorOptions io;
  io.alpha = so.alpha;
  io.rho_infinity = so.rho_infinity.value_or(-1.0);
  io.max_iterations = so.max_iterations;
  io.tolerance = so.tolerance;
  io.linear_solver = so.linear_solver;
  if (so.rtol) {
    io.rtol = *so.rtol;
    io.atol = so.atol.value_or(0.0);
    io.initial_step = so.step;
    io.time_span = so.t_end;
  }
  std::unique_ptr<Integrator> integrator = makeIntegrator(so.integrator, io);
  // With rtol (every registered integrator controls its error) the integrator is called once
  // per output step and chooses its own sub-steps, starting from `step`; without, it takes
  // the fixed step, adjusted so that an integer number of steps ends at t_end.
  const bool adaptive = integrator->adaptive();
  const double out_step = so.output_step.value_or(so.step);
  const double outer = adaptive ? std::max(out_step, so.step) : so.step;
  const long steps = std::max(1L, static_cast<long>(std::ceil(so.t_end / outer - 1e-9)));
  const double h = so.t_end / steps;
  const long every = std::max(1L, std::lround(out_step / h));
  r.step = h;
  r.output_step = every * h;
  if (std::abs(r.output_step - out_step) > 1e-9 * out_step)
    r.warnings.push_back("output_step rounded to a multiple of the step: " +
                         std::to_string(r.output_step) + " s");

  if (so.atol && !so.rtol)
    r.warnings.push_back("solver.atol ignored without solver.rtol: the step is fixed");
  for (const spec::Body& b : model_.bodies)
    if (const FormulationDescriptor* f = formulationOf(b); f && f->warnings)
      f->warnings(b, r.warnings);

  // Consistent initial conditions and the first row.
  state_.t = 0.0;
  std::vector<double> row(columns().size());
  try {
    const InitialConditionsReport ic =
        consistentInitialConditions(*system_, state_, so.linear_solver);
    if (!ic.removed_rows.empty())
      r.warnings.push_back("redundant constraint equations turned off: " + ic.removed_rows);
    if (!adaptive) checkStep(integrator->traits(), h, r);
    integrator->initialize(*system_, state_);
  } catch (const Stopped& e) {
    stopped(r, e.reason, e.what(), 0.0);
    return r;
  } catch (const std::exception& e) {
    r.status = "failed";
    r.error = at(0.0) + e.what();
    return r;
  }
  double kin, pot, strain;
  energies(*compiled_, *data_, state_.t, state_.q, state_.v, kin, pot, strain);
  energy_scale_ = std::max({std::abs(kin) + std::abs(pot) + std::abs(strain), 1.0});
  energy0_ = kin + pot + strain;
  peak_exchange_ = kin + strain;
  conservative_ = isConservative(model_);
  sensors_->sample(*system_, state_, row.data());
  onRow(state_.t, row);
  FormulationCheck check(model_, *compiled_);
  check.sample(state_);

  for (long k = 1; k <= steps; ++k) {
    if (const StopReason why = stop.check(); why != StopReason::none) {
      stopped(r, why, stop.describe(why), state_.t);
      break;
    }
    try {
      integrator->step(*system_, state_, h);
    } catch (const StepFailure& e) {
      r.status = "failed";
      r.error = at(state_.t) + e.what();
      break;
    } catch (const Stopped& e) {  // between two sub-steps of an adaptive step
      stopped(r, e.reason, e.what(), state_.t);
      break;
    }
    // t from the step count in extended precision: no accumulated round-off in t.
    state_.t = static_cast<double>(static_cast<long double>(so.t_end) * k / steps);
    energies(*compiled_, *data_, state_.t, state_.q, state_.v, kin, pot, strain);
    peak_exchange_ = std::max(peak_exchange_, kin + strain);
    const std::string why = divergence(kin + pot + strain);
    if (!why.empty()) {
      r.status = "failed";
      r.error = at(state_.t) + "diverged: " + why;
      break;
    }
    if (k % every == 0 || k == steps) {
      sensors_->sample(*system_, state_, row.data());
      onRow(state_.t, row);
      check.sample(state_);
    }
    if (progress && k % 1000 == 0) progress(state_.t, k);
  }
  r.stats = integrator->stats();
  r.t = state_.t;
  r.deflections = check.results();
  for (std::string& w : check.warnings()) r.warnings.push_back(std::move(w));
  return r;
}

}  // namespace flexmbd
