// The one integrator interface. An integrator sees the equations (assembly/dae.h) and a
// sparse KKT solver (linalg/), never bodies. Adding one: a file pair here, a line in
// registry.cpp, a test file.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "assembly/dae.h"
#include "linalg/kkt_solver.h"
#include "state/state.h"

namespace flexmbd {

struct IntegratorOptions {
  double alpha = -0.1;          // HHT alpha in [-1/3, 0]
  double rho_infinity = -1.0;   // generalized-alpha's spectral radius at infinity; < 0: from alpha
  int max_iterations = 12;      // Newton iterations per step
  double tolerance = 1e-8;      // Newton: correction of q_i relative to (scale_i + |q_i|)
  std::string linear_solver = "auto";
  int max_halvings = 6;         // step halvings before a step is declared failed
  double rtol = 0.0, atol = 0.0;  // adaptive: error tolerances (step_control.h); 0: fixed step
  double initial_step = 0.0;    // adaptive: the first sub-step (s)
  double time_span = 0.0;       // adaptive: the run's length (s), the unit of error per unit step
                                // (step_control.h); 0: each call's interval
};

// What an integrator is, for those who choose its steps, warn about them or extrapolate its
// results (instead of tests on its name).
struct IntegratorTraits {
  const char* name;
  int order;                // global order of accuracy at a fixed step (positions)
  bool implicit;            // Newton on the index-3 DAE: stable at any step
  double stability_limit;   // explicit: largest omega h that keeps undamped modes bounded
                            // (about; 0 for implicit integrators)
  bool estimates_error;     // adaptive with rtol (an error estimate of its own)
};

struct IntegratorStats {
  long steps = 0;              // accepted steps (sub-steps included)
  long rejected = 0;           // attempts thrown away (error above the tolerance, or Newton failure)
  long newton_iterations = 0;
  long factorizations = 0;
  long evaluations = 0;        // Dae::evaluate calls
};

// A step that cannot be taken: the message says why.
struct StepFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string name() const { return traits().name; }
  virtual const IntegratorTraits& traits() const = 0;
  // Called once with a consistent state (q, v, a, lambda at t0).
  virtual void initialize(Dae& dae, const State& s) = 0;
  // Advances s by h (s). Throws StepFailure.
  virtual void step(Dae& dae, State& s, double h) = 0;
  virtual IntegratorStats stats() const = 0;
  // True when step(h) covers h with error-controlled sub-steps of its own choosing (options
  // rtol > 0 for an integrator that supports it). Simulation then calls step once per
  // output step; otherwise it calls step with the fixed step.
  virtual bool adaptive() const { return false; }
};

// Throws std::invalid_argument for an unknown name (message lists the known ones).
std::unique_ptr<Integrator> makeIntegrator(const std::string& name, const IntegratorOptions& o);
// Names of the registered integrators, comma separated, and as a list (registry order).
const char* integratorNames();
const std::vector<std::string>& registeredIntegrators();
// The traits of a registered integrator; nullptr for an unknown name.
const IntegratorTraits* integratorTraits(const std::string& name);

}  // namespace flexmbd
