// The work-precision trade-off of a scene (docs/tradeoff.md): the scene is run over a grid of
// integrators x steps (or tolerances) x formulations of its flexible bodies, each run compared
// with a reference, and the cheapest setting within a tolerance named. Behind both
// `flexmbd tradeoff` and POST /api/tradeoff. Runs are sequential (one thread) so that their
// CPU times compare.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/accuracy.h"
#include "integrators/integrator.h"
#include "model/spec.h"

namespace flexmbd::server {

struct TradeoffPlan {
  std::vector<std::string> integrators;  // empty: every registered integrator
  std::vector<double> steps;             // fixed steps (s); empty: the model's step x 4, 2, 1, 1/2
  bool fixed_steps = true;               // false: no fixed-step runs (only the rtols)
  std::vector<double> rtols;             // adaptive runs, for integrators that adapt
  // Per beam or plate: the formulations to try, as formulation objects in JSON text
  // ({"type":"modal","modes":4}); the cartesian product over the bodies is run. A body not
  // listed keeps the model's formulation.
  std::vector<std::pair<std::string, std::vector<std::string>>> formulations;
  std::vector<std::string> sensors;  // compared sensors; empty: every position sensor
  double tolerance = 1e-2;           // relative error the named setting must meet
  // The reference: CSV text of a trusted run (reference_csv), else the model as given
  // (after `sets`) run with reference_integrator (default: generalized-alpha) at
  // reference_step or reference_rtol; without either, from the smallest step of the plan / 4,
  // halved until it agrees with the run at twice its step, then Richardson-extrapolated.
  std::string reference_csv;
  std::string reference_integrator;
  double reference_step = 0.0;
  std::optional<double> reference_rtol;
  std::vector<std::pair<std::string, std::string>> sets;  // applied to every run, as --set
  int repeat = 1;  // each run's CPU time is the least of `repeat` runs
};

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

// Reads a formulation shorthand: "rigid", "modal:4" (modes), "ancf-beam:8", "ancf-cable:8"
// (elements), "ancf-plate:4x4", or a JSON object. Throws std::invalid_argument.
std::string formulationFromShorthand(const std::string& text);
// The label of a formulation object: "rigid", "modal:4", "ancf-beam:8", "ancf-plate:4x4".
std::string formulationLabel(const nlohmann::json& f);

// The plan from JSON (the REST body's keys: integrators, steps, rtols, formulations,
// sensors, tolerance, reference {csv | integrator, step, rtol}, set, repeat); problems are
// appended with their paths. Returns false on a problem.
bool planFromJson(const nlohmann::json& j, TradeoffPlan& plan, std::vector<spec::Issue>& issues);

using TradeoffProgress = std::function<void(int done, int total, const std::string& running)>;

// A validated plan, ready to run (opaque).
struct PreparedTradeoff;

// Validates the model and plan and compiles every combination: their problems (with paths)
// and nullptr when anything is invalid. Nothing runs.
std::shared_ptr<PreparedTradeoff> prepareTradeoff(const std::string& model_text,
                                                  const std::string& base_dir,
                                                  const TradeoffPlan& plan,
                                                  std::vector<spec::Issue>& issues);
// Runs the reference and the grid of a prepared trade-off (sequentially, on this thread).
// False with the problem when the reference run fails or is cancelled.
bool executeTradeoff(const PreparedTradeoff& p, TradeoffReport& report,
                     std::vector<spec::Issue>& issues, const TradeoffProgress& progress = {},
                     const std::atomic<bool>* cancel = nullptr);
// The number of runs it makes at least (the reference's refinement may add up to four).
int tradeoffRuns(const PreparedTradeoff& p);

// prepareTradeoff then executeTradeoff. Validates and compiles every combination first: an invalid model or plan gives its problems
// (with paths) and runs nothing (returns false). Then runs the reference and the grid.
// `base_dir` resolves files the model names. Failed runs are rows with their error.
bool runTradeoff(const std::string& model_text, const std::string& base_dir,
                 const TradeoffPlan& plan, TradeoffReport& report,
                 std::vector<spec::Issue>& issues, const TradeoffProgress& progress = {},
                 const std::atomic<bool>* cancel = nullptr);

// The fastest row within a relative error `tolerance`, as a line ("beam: modal, 4 modes;
// hht h = 0.002: 0.8 s, error 6e-4"), or what came closest.
std::string verdictWithin(const TradeoffReport& report, double tolerance);

// The table: one line per row (CSV with a header), the JSON report, and the work-precision
// plot (SVG: relative error against CPU time, log-log).
std::string tradeoffCsv(const TradeoffReport& r);
nlohmann::ordered_json tradeoffJson(const TradeoffReport& r);
std::string workPrecisionSvg(const TradeoffReport& r);

}  // namespace flexmbd::server
