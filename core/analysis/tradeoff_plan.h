// What a work-precision trade-off runs (docs/tradeoff.md): the plan `flexmbd tradeoff` and
// POST /api/tradeoff take, as plain structs. core/io/tradeoff_plan_io.h reads it from JSON.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace flexmbd {

// One formulation to try on a beam or plate.
struct FormulationChoice {
  std::string type;    // "modal"
  std::string label;   // "rigid", "modal:4", "ancf-beam:8", "ancf-plate:4x4"
  std::string object;  // the formulation object as JSON text: {"modes":4,"type":"modal"}
  // Its keys, as overrides of the body's formulation: ("modes", "4"), ("type", "\"modal\"").
  std::vector<std::pair<std::string, std::string>> keys;
};

struct TradeoffPlan {
  std::vector<std::string> integrators;  // empty: every registered integrator
  std::vector<double> steps;             // fixed steps (s); empty: the model's step x 4, 2, 1, 1/2
  bool fixed_steps = true;               // false: no fixed-step runs (only the rtols)
  std::vector<double> rtols;             // adaptive runs, for integrators that adapt
  // Per beam or plate: the formulations to try; the cartesian product over the bodies is run.
  // Same type as the model's: the choice's keys replace the model's, the others are kept;
  // another type replaces the whole formulation. A body not listed keeps the model's.
  std::vector<std::pair<std::string, std::vector<FormulationChoice>>> formulations;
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

}  // namespace flexmbd
