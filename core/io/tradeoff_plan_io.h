// Trade-off plans (analysis/tradeoff_plan.h) from JSON, with the model reader's machinery
// (model_io_reader.h): every problem with its path. This header does not expose the JSON
// library.
#pragma once

#include <string>
#include <vector>

#include "analysis/tradeoff_plan.h"
#include "model/spec.h"

namespace flexmbd::io {

// Reads a plan object (the keys of docs/tradeoff.md: integrators, steps, rtols,
// formulations, sensors, tolerance, reference {csv | integrator, step, rtol}, set, repeat;
// "model" is accepted and left to the caller) into `plan`. Problems are appended with their
// paths ("steps[1]", "formulations.beam[0]"), unknown keys first; false when there is one.
bool readTradeoffPlan(const std::string& text, TradeoffPlan& plan,
                      std::vector<spec::Issue>& issues);

// A formulation from its shorthand: "rigid", "modal:4" (modes), "ancf-beam:8", "ancf-cable:8"
// (elements), "ancf-plate:4x4", or a JSON object with a "type". Throws std::invalid_argument
// saying what is wrong.
FormulationChoice formulationChoice(const std::string& text);

}  // namespace flexmbd::io
