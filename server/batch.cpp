// Core headers (Eigen) first: glibc's <resolv.h> defines _res (DEVELOPERS.md).
#include "io/csv.h"
#include "model_loader.h"
#include "util/cartesian.h"

#include "batch.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "model_store.h"

namespace flexmbd::server {

using json = nlohmann::ordered_json;

namespace {

bool refuse(RequestProblem& p, int status, const std::string& message) {
  p.status = status;
  p.message = message;
  return false;
}

// A swept value (JSON text) as a CSV field: a string as it is (its quotes make it a quoted
// field), anything else with a separator, a quote or a line break quoted (RFC 4180):
// [0.1,0,0] -> "[0.1,0,0]".
std::string csvField(const std::string& v) {
  if (v.empty() || v.front() == '"' || v.find_first_of(",\"\r\n") == std::string::npos) return v;
  std::string q = "\"";
  for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// A number for JSON: non-finite values are null.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

bool modelOfRequest(const json& body, const ModelStore& store, ModelRequest& out, RequestProblem& problem) {
  if (!body.contains("model"))
    return refuse(problem, 400, "model: is required (a stored model's name or a model object)");
  const json& m = body["model"];
  if (m.is_string()) {
    out.name = m.get<std::string>();
    std::string why;
    if (!validModelName(out.name, why))
      return refuse(problem, 400, "model: invalid model name '" + out.name + "': " + why);
    const auto stored = store.read(out.name);
    if (!stored) return refuse(problem, 404, "model: no model '" + out.name + "'");
    out.text = *stored;
  } else if (m.is_object()) {
    out.text = m.dump();
    out.name = m.contains("name") && m["name"].is_string() ? m["name"].get<std::string>() : "inline";
  } else {
    return refuse(problem, 400, "model: must be a stored model's name or a model object");
  }
  if (body.contains("set")) {
    const json& set = body["set"];
    if (!set.is_object()) return refuse(problem, 400, "set: must be an object {\"path\": value}");
    for (auto it = set.begin(); it != set.end(); ++it) out.sets.emplace_back(it.key(), it.value().dump());
  }
  return true;
}

bool prepareBatch(const json& plan, const ModelStore& store, RunManager& runs, const SizeLimits& limits,
                  const std::string& default_executor, Batch& batch, RequestProblem& problem) {
  if (!plan.is_object()) return refuse(problem, 400, "a batch plan must be a JSON object");
  for (auto it = plan.begin(); it != plan.end(); ++it)
    if (it.key() != "model" && it.key() != "set" && it.key() != "sweep" && it.key() != "sensors" &&
        it.key() != "executor")
      return refuse(problem, 400, it.key() + ": unknown key (a batch takes model, set, sweep, sensors, executor)");
  batch.executor = default_executor;
  if (plan.contains("executor")) {
    if (!plan["executor"].is_string() ||
        (plan["executor"] != "local" && plan["executor"] != "slurm"))
      return refuse(problem, 400, "executor: must be \"local\" or \"slurm\"");
    batch.executor = plan["executor"].get<std::string>();
  }
  if (!runs.hasExecutor(batch.executor))
    return refuse(problem, 400, "executor: this server has no " + batch.executor +
                                    " executor (flexmbd serve --executor slurm --spool DIR)");
  if (!plan.contains("sweep") || !plan["sweep"].is_object() || plan["sweep"].empty())
    return refuse(problem, 400, "sweep: is required, an object {\"path\": [values, ...]}");
  std::vector<std::vector<json>> axes;
  std::size_t count = 1;
  for (auto it = plan["sweep"].begin(); it != plan["sweep"].end(); ++it) {
    if (!it.value().is_array() || it.value().empty())
      return refuse(problem, 400, "sweep." + it.key() + ": must be a non-empty array of values");
    batch.paths.push_back(it.key());
    axes.emplace_back(it.value().begin(), it.value().end());
    count *= axes.back().size();
    if (count > runs.limits().max_queued)
      return refuse(problem, 400, "sweep: more than " + std::to_string(runs.limits().max_queued) +
                                      " runs (the server's queue limit)");
  }
  ModelRequest model;
  if (!modelOfRequest(plan, store, model, problem)) return false;
  batch.model = model.name;
  if (plan.contains("sensors")) {
    const json& cols = plan["sensors"];
    if (!cols.is_array() || !std::all_of(cols.begin(), cols.end(), [](const json& c) { return c.is_string(); }))
      return refuse(problem, 400, "sensors: must be an array of sensor or column names");
    for (const auto& c : cols) batch.columns.push_back(c.get<std::string>());
  }
  // The model read once; each run a variant of its spec (the cartesian product, the last
  // path varying fastest), compiled once; all valid or nothing queued. A run for another
  // executor keeps its model as a file (its modes files named from the models folder).
  const std::string& dir = store.folder();
  const bool remote = batch.executor != "local";
  const LoadedModel base = loadModel(model.text, dir, model.sets, Compile::No, limits);
  json errors = json::array();
  const auto combinations = cartesianProduct(axes);
  for (std::size_t k = 0; k < combinations.size(); ++k) {
    io::Overrides run_sets;
    std::vector<std::string> values;
    for (std::size_t a = 0; a < axes.size(); ++a) {
      run_sets.emplace_back(batch.paths[a], combinations[k][a].dump());
      values.push_back(combinations[k][a].dump());
    }
    std::vector<spec::Issue> issues = base.issues;
    std::shared_ptr<Run> run;
    if (issues.empty())
      run = runs.prepare(loadVariant(base.spec, dir, run_sets, Compile::Yes, limits), model.name, issues,
                         false, remote ? std::optional<std::string>(dir) : std::nullopt);
    for (const auto& i : issues) errors.push_back({{"run", k}, {"path", i.path}, {"message", i.message}});
    if (run) batch.runs.push_back(run);
    batch.values.push_back(std::move(values));
  }
  if (!errors.empty()) {
    problem.status = 400;
    problem.message = "invalid runs";
    problem.errors = errors;
    return false;
  }
  return true;
}

namespace {

// The chosen columns (a sensor name chooses all of its columns; all by default), over every
// run in order of first appearance: runs of a sweep over the formulation have different
// columns (modal coordinates), and a run without one leaves it empty.
std::vector<std::string> tableHeader(const Batch& b) {
  const auto chosen = [&](const std::string& column) {
    return b.columns.empty() || std::any_of(b.columns.begin(), b.columns.end(), [&](const std::string& n) {
             return column == n || column.rfind(n + ".", 0) == 0;
           });
  };
  std::vector<std::string> header;
  for (const auto& run : b.runs)
    for (const auto& c : run->columns())
      if (chosen(c) && std::find(header.begin(), header.end(), c) == header.end()) header.push_back(c);
  return header;
}

// The final value of `name` in a run's last row, when it has one.
bool finalValue(const Run& run, const std::vector<double>& last, const std::string& name, double& v) {
  const auto& columns = run.columns();
  const auto at = std::find(columns.begin(), columns.end(), name);
  const std::size_t c = static_cast<std::size_t>(at - columns.begin()) + 1;  // t first
  if (at == columns.end() || c >= last.size()) return false;
  v = last[c];
  return true;
}

}  // namespace

std::string batchCsv(const Batch& b) {
  const std::vector<std::string> header = tableHeader(b);
  std::ostringstream csv;
  csv << "run";
  for (const auto& p : b.paths) csv << "," << p;
  csv << ",status,cpu_s,t,steps";
  for (const auto& c : header) csv << "," << c;
  csv << "\n";
  for (std::size_t k = 0; k < b.runs.size(); ++k) {
    const auto& run = b.runs[k];
    const RunStatus st = run->status();
    const std::vector<double> last = run->lastRow();
    csv << st.id;
    for (const auto& v : b.values[k]) csv << "," << csvField(v);
    csv << "," << toString(st.status) << "," << io::formatNumber(st.cpu_s) << "," << io::formatNumber(st.t)
        << "," << st.steps;
    for (const auto& name : header) {
      double v = 0.0;
      csv << "," << (finalValue(*run, last, name, v) ? io::formatNumber(v) : "");
    }
    csv << "\n";
  }
  return csv.str();
}

json batchJson(const Batch& b) {
  const std::vector<std::string> header = tableHeader(b);
  // A batch is done once every run has ended (interrupted when one was), else running.
  // Counted before the rows are read: runs only ever go from running to ended, so a batch
  // reported done never carries a row still reported running (the other order raced).
  const std::size_t finished = b.finished();
  const bool cut = std::any_of(b.runs.begin(), b.runs.end(),
                               [](const auto& r) { return r->state() == JobStatus::interrupted; });
  const JobStatus status = finished < b.runs.size() ? JobStatus::running
                           : cut                     ? JobStatus::interrupted
                                                     : JobStatus::done;
  json rows = json::array();
  for (std::size_t k = 0; k < b.runs.size(); ++k) {
    const auto& run = b.runs[k];
    const RunStatus st = run->status();
    const std::vector<double> last = run->lastRow();
    json values = json::object(), final_values = json::object();
    for (std::size_t a = 0; a < b.paths.size(); ++a) values[b.paths[a]] = json::parse(b.values[k][a]);
    for (const auto& name : header) {
      double v = 0.0;
      const bool has = finalValue(*run, last, name, v);
      const auto& columns = run->columns();
      if (std::find(columns.begin(), columns.end(), name) != columns.end())
        final_values[name] = has ? number(v) : json(nullptr);
    }
    json row{{"run", st.id}, {"values", values}, {"status", toString(st.status)},
             {"cpu_s", st.cpu_s}, {"t", st.t}, {"steps", st.steps},
             {"error", st.error.empty() ? json(nullptr) : json(st.error)},
             {"final", final_values}};
    // Where it ran: the cluster's task, its state, exit code and attempts.
    const TaskInfo task = run->task();
    if (task.executor != "local")
      row["task"] = {{"executor", task.executor}, {"job", task.job}, {"state", task.state},
                     {"reason", task.reason.empty() ? json(nullptr) : json(task.reason)},
                     {"exit_code", task.exit_code < 0 ? json(nullptr) : json(task.exit_code)},
                     {"attempts", task.attempts}};
    // The same values flat in the row too ("solver.step", "tip.z"), as in the CSV table.
    for (auto it = values.begin(); it != values.end(); ++it) row[it.key()] = it.value();
    for (auto it = final_values.begin(); it != final_values.end(); ++it)
      if (!row.contains(it.key())) row[it.key()] = it.value();
    rows.push_back(std::move(row));
  }
  return json{{"id", b.id},         {"model", b.model},         {"executor", b.executor},
              {"paths", b.paths},   {"columns", header},        {"status", toString(status)},
              {"finished", finished}, {"count", b.runs.size()}, {"rows", rows}};
}

}  // namespace flexmbd::server
