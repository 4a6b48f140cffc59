// The facade: compile a spec (or take an already compiled Model), find consistent initial
// conditions, integrate to t_end, sample the sensors every output_step. The CLI and the server
// drive runs through this. A Simulation owns its Data: several Simulations of one compiled
// Model run independently, on several threads at once.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "analysis/formulation_check.h"
#include "assembly/system.h"
#include "model/data.h"
#include "model/model.h"
#include "integrators/integrator.h"
#include "model/spec.h"
#include "sensors/sensors.h"
#include "state/state.h"
#include "util/stop.h"

namespace flexmbd {

struct RunResult {
  std::string status = "ok";  // "ok", "failed", "cancelled"
  std::string error;          // why it failed, with the time
  double t = 0.0;             // s, time reached
  double cpu_s = 0.0;         // CPU time of the run (its thread and its pool's workers), s
  double wall_s = 0.0;        // wall-clock time of the run, s
  int threads = 1;            // threads of its element loops (solver.threads)
  double output_step = 0.0;   // s, sampling interval used
  double step = 0.0;          // s, step used (t_end / steps)
  IntegratorStats stats;
  std::vector<std::string> warnings;
  // Beams and plates whose formulation may not suit the motion: each modal body's largest
  // elastic deflection and each rigid beam's estimated one (analysis/formulation_check.h).
  std::vector<BodyDeflection> deflections;
  // The stiffest mode at t = 0 (analysis/stiffest_mode.h), Hz; 0 when not estimated
  // (adaptive steps) or the system has no stiffness.
  double stiffest_hz = 0.0;
};

class Simulation {
 public:
  using RowCallback = std::function<void(double t, const std::vector<double>& values)>;
  using ProgressCallback = std::function<void(double t, long steps)>;

  // Compiles the model; nullptr with every problem in `errors` when it is invalid.
  static std::unique_ptr<Simulation> create(const spec::Model& model,
                                            std::vector<spec::Issue>& errors);
  // A run of a model compiled from `model` (compileSystem(model, ...)), with its own Data;
  // nullptr with every problem in `errors`.
  static std::unique_ptr<Simulation> create(std::shared_ptr<const Model> compiled,
                                            const spec::Model& model,
                                            std::vector<spec::Issue>& errors);

  const std::vector<std::string>& columns() const { return sensors_->columns(); }
  const spec::Model& model() const { return model_; }
  const Model& compiledModel() const { return *compiled_; }
  const std::shared_ptr<const Model>& sharedModel() const { return compiled_; }
  Data& data() { return *data_; }
  SystemDae& system() { return *system_; }
  const State& state() const { return state_; }

  // Runs the analysis. Dynamic: onRow gets the first row at t0 and one per output step;
  // progress is called about every 1000 steps. Static: one row per load step, t = the load
  // factor. `cancel` and `limits` (util/stop.h) are checked every step, every sub-step of an
  // adaptive step and every Newton iteration of the initial conditions and of a static solve:
  // a cancelled run ends "cancelled", a run over a limit ends "failed" with the limit as its
  // error; the rows given to onRow so far stand.
  RunResult run(const RowCallback& onRow, const ProgressCallback& progress = {},
                const std::atomic<bool>* cancel = nullptr, const StopLimits& limits = {});

 private:
  Simulation() = default;
  RunResult runStatic(const RowCallback& onRow);
  RunResult runDynamic(const RowCallback& onRow, const ProgressCallback& progress,
                       StopScope& stop);
  // Warns when the fixed step h is too large for the stiffest mode at the initial state.
  void checkStep(const IntegratorTraits& traits, double h, RunResult& r);
  // Reason the state looks diverged, or "" (non-finite, constraint drift, energy blow-up).
  std::string divergence(double energy) const;

  spec::Model model_;
  std::shared_ptr<const Model> compiled_;
  std::unique_ptr<Data> data_;
  std::unique_ptr<SystemDae> system_;
  std::unique_ptr<SensorSet> sensors_;
  State state_;
  double energy_scale_ = 1.0;
  // Conservative models (no applied forces or torques, drivers or dampers): the total energy
  // at t0, and the largest kinetic + strain energy so far; a rise of the total beyond a tenth
  // of the latter is a numerical instability (divergence()).
  bool conservative_ = false;
  double energy0_ = 0.0, peak_exchange_ = 0.0;
};

}  // namespace flexmbd
