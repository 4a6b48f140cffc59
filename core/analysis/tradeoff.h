// The work-precision trade-off of a scene (docs/tradeoff.md): the scene is run over a grid of
// integrators x steps (or tolerances) x formulations of its flexible bodies, each run compared
// with a reference, and the cheapest setting within a tolerance named. Behind both
// `flexmbd tradeoff` and POST /api/tradeoff (the server writes the report as JSON, CSV and a
// plot). Runs are sequential (one thread) so that their CPU times compare.
#pragma once

#include <atomic>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analysis/accuracy.h"
#include "analysis/tradeoff_plan.h"
#include "integrators/integrator.h"
#include "model/spec.h"
#include "simulation.h"  // RunResult

namespace flexmbd {

struct TradeoffRow {
  std::vector<std::pair<std::string, std::string>> formulation;  // body -> label ("modal:4")
  std::string integrator;
  double step = 0.0;
  std::optional<double> rtol;
  std::string status, error;  // status of the run; error: why it failed
  double cpu_s = 0.0;
  IntegratorStats stats;
  int coordinates = 0;
  std::vector<SensorError> errors;
  double error_rel = NAN, error_rms_rel = NAN;  // worst sensor (max over time, RMS over time)
  double energy_drift = NAN;                    // J, max |E(t) - E(0)|
  double energy_drift_rel = NAN;                // over the run's largest kinetic + strain energy
  double constraint_drift = NAN;                // max position constraint violation
  std::vector<std::string> warnings;
  bool within = false;  // ran to the end with error_rel <= the plan's tolerance
};

struct TradeoffReport {
  std::string model;
  std::vector<std::string> sensors;
  double tolerance = 0.0;
  std::string reference;          // how the reference was made
  double reference_cpu_s = 0.0;
  // The reference's own error: a run at twice its step compared with it (NaN for a CSV).
  double reference_check = NAN;
  std::vector<TradeoffRow> rows;
  int cheapest = -1;       // fastest row within the tolerance
  int most_accurate = -1;  // smallest error of the rows that ran
  std::string verdict;     // "beam: modal, 4 modes; hht h = 0.002: 0.8 s, error 6e-4"
  std::vector<std::string> warnings;
  bool cancelled = false;
};

using TradeoffProgress = std::function<void(int done, int total, const std::string& running)>;

// One run of a trade-off, as what runs it sees it: the spec (io files read relative to
// base_dir) and that spec compiled.
struct TradeoffTask {
  const spec::Model* model = nullptr;
  std::shared_ptr<const Model> compiled;
  std::string base_dir;
  std::string label;  // "reference: generalized-alpha h = 0.001", a row's setting
};
// What a run gave: its samples and result (coordinates: 0 when the runner does not know).
struct TradeoffOutcome {
  Series series;
  RunResult result;
  int coordinates = 0;
};
// Runs a trade-off's tasks somewhere else (a Slurm array: server/slurm.h), each `repeat`
// times (its outcome: the one of least CPU time); their outcomes in order. Without one, the
// trade-off runs them on the calling thread, one after another.
using TradeoffRunner = std::function<std::vector<TradeoffOutcome>(
    const std::vector<TradeoffTask>& tasks, int repeat, const std::atomic<bool>* cancel)>;

// A validated plan, ready to run (opaque): every run's spec, each compiled once.
struct PreparedTradeoff;

// Validates the plan against `model` (a loaded spec: io files read, relative to base_dir),
// builds every combination from the spec and compiles each once: their problems (with
// paths) and nullptr when anything is invalid. Nothing runs.
std::shared_ptr<PreparedTradeoff> prepareTradeoff(const spec::Model& model,
                                                  const std::string& base_dir,
                                                  const TradeoffPlan& plan,
                                                  std::vector<spec::Issue>& issues);
// Runs the reference and the grid of a prepared trade-off (sequentially, on this thread;
// once per prepared trade-off). False with the problem when the reference run fails or is
// cancelled. Failed runs are rows with their error.
// With a runner: the reference's runs (each refinement at once), then the whole grid as one
// call; the report is the same as run here, the CPU times aside.
bool executeTradeoff(const PreparedTradeoff& p, TradeoffReport& report,
                     std::vector<spec::Issue>& issues, const TradeoffProgress& progress = {},
                     const std::atomic<bool>* cancel = nullptr, const TradeoffRunner& runner = {});
// The number of runs it makes at least (the reference's refinement may add up to four).
int tradeoffRuns(const PreparedTradeoff& p);

// prepareTradeoff then executeTradeoff.
bool runTradeoff(const spec::Model& model, const std::string& base_dir,
                 const TradeoffPlan& plan, TradeoffReport& report,
                 std::vector<spec::Issue>& issues, const TradeoffProgress& progress = {},
                 const std::atomic<bool>* cancel = nullptr, const TradeoffRunner& runner = {});

// The verdict: the index of the fastest row that ran with error_rel <= tolerance, or -1.
int cheapestWithin(const TradeoffReport& report, double tolerance);
// The fastest row within a relative error `tolerance`, as a line ("beam: modal, 4 modes;
// hht h = 0.002: 0.8 s, error 6e-4"), or what came closest.
std::string verdictWithin(const TradeoffReport& report, double tolerance);
// A row's setting: "beam: modal, 4 modes; hht h = 0.002".
std::string tradeoffRowLabel(const TradeoffRow& row);

}  // namespace flexmbd
