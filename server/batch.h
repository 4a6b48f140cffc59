// Batches as POST /api/batch and `flexmbd batch PLAN.json` take them (docs/server.md,
// "Batches"; docs/slurm.md): a plan {"model", "set", "sweep", "sensors", "executor"} made into
// prepared runs (every variant validated and compiled; all or nothing), and a batch's table
// (CSV and JSON), the same whichever executor ran it. A JSON edge of the server.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/model_size.h"
#include "io/model_io.h"
#include "runs.h"

namespace flexmbd::server {

class ModelStore;

// A request's model: a stored model's name or an inline object, and its "set" overrides.
struct ModelRequest {
  std::string text, name;
  io::Overrides sets;
};

// A refused request: its HTTP status (400, 404) and message, or the problems of the model.
struct RequestProblem {
  int status = 0;  // 0: none
  std::string message;
  nlohmann::ordered_json errors;  // [{"run", "path", "message"}] when the variants are invalid
};

// {"model": name or object, "set": {...}} of `body`; false with `problem` set otherwise.
bool modelOfRequest(const nlohmann::ordered_json& body, const ModelStore& store, ModelRequest& out,
                    RequestProblem& problem);

// The batch of a plan, its runs prepared for `executor` (the plan's "executor", else
// `default_executor`): false with `problem` set when the plan or a variant is invalid or the
// executor is not one of `runs`. Nothing is queued (RunManager::submitBatch does).
bool prepareBatch(const nlohmann::ordered_json& plan, const ModelStore& store, RunManager& runs,
                  const SizeLimits& limits, const std::string& default_executor, Batch& out,
                  RequestProblem& problem);

// The table of a batch: one row per run (its swept values, status, CPU time, t, steps and
// the final values of the chosen columns). CSV, and the JSON GET /api/batch/{id} returns.
std::string batchCsv(const Batch& b);
nlohmann::ordered_json batchJson(const Batch& b);

}  // namespace flexmbd::server
