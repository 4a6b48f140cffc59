#include "tradeoff.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <sstream>

#include "io/csv.h"
#include "io/model_files.h"
#include "io/model_io.h"
#include "simulation.h"

namespace flexmbd::server {

namespace {

using json = nlohmann::json;

// Sensors the trade-off adds to every run: energy drift and constraint drift.
constexpr const char* kEnergy = "tradeoff_energy";
constexpr const char* kConstraints = "tradeoff_constraints";

std::string num(double v) { return io::formatNumber(v); }

// Shortest form with at most 3 significant digits, for labels and the verdict.
std::string short3(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

// One combination of the grid.
struct Candidate {
  std::vector<std::pair<std::string, std::string>> formulation;  // body -> label
  std::vector<std::pair<std::string, std::string>> formulation_json;
  std::string integrator;
  double step = 0.0;
  std::optional<double> rtol;
  std::string text;  // the model text of this run
};

// The model text of a run: sets applied, the trade-off sensors added, the solver and the
// formulations replaced. Problems go to `issues`.
std::string variant(const json& base, const Candidate& c, std::vector<spec::Issue>& issues) {
  json j = base;
  json& solver = j["solver"];
  solver["integrator"] = c.integrator;
  solver["step"] = c.step;
  if (c.rtol) solver["rtol"] = *c.rtol;
  else {
    solver.erase("rtol");
    solver.erase("atol");
  }
  for (const auto& [body, f] : c.formulation_json) {
    bool found = false;
    for (json& b : j["bodies"]) {
      if (!b.is_object() || b.value("name", "") != body) continue;
      found = true;
      const json nf = json::parse(f);
      // Same type as the model's: keep its other keys (fe_elements, mode_set, ...).
      json merged = nf;
      if (b.contains("formulation") && b["formulation"].is_object() &&
          b["formulation"].value("type", "") == nf.value("type", "")) {
        merged = b["formulation"];
        merged.update(nf);
      }
      b["formulation"] = merged;
    }
    if (!found)
      issues.push_back({"plan.formulations." + body, "no beam or plate named '" + body + "'"});
  }
  return j.dump();
}

// The sampled series and result of one run of model text.
struct Outcome {
  Series series;
  RunResult result;
  int coordinates = 0;
};

std::unique_ptr<Simulation> compile(const std::string& text, const std::string& base_dir,
                                    std::vector<spec::Issue>& issues) {
  spec::Model model;
  std::vector<spec::Issue> found = io::parseModel(text, model);
  if (found.empty()) found = io::loadReferencedFiles(model, base_dir);
  std::unique_ptr<Simulation> sim;
  if (found.empty()) sim = Simulation::create(model, found);
  issues.insert(issues.end(), found.begin(), found.end());
  return found.empty() ? std::move(sim) : nullptr;
}

Outcome runOnce(const std::string& text, const std::string& base_dir,
                const std::atomic<bool>* cancel) {
  Outcome o;
  std::vector<spec::Issue> issues;
  std::unique_ptr<Simulation> sim = compile(text, base_dir, issues);
  if (!sim) {
    o.result.status = "failed";
    o.result.error = issues.empty() ? "invalid model" : issues.front().path + ": " +
                                                            issues.front().message;
    return o;
  }
  o.series.columns = sim->columns();
  o.coordinates = sim->system().numCoordinates();
  o.result = sim->run(
      [&](double t, const std::vector<double>& v) {
        o.series.t.push_back(t);
        o.series.rows.push_back(v);
      },
      {}, cancel);
  return o;
}

Outcome runBest(const std::string& text, const std::string& base_dir, int repeat,
                const std::atomic<bool>* cancel) {
  Outcome best = runOnce(text, base_dir, cancel);
  for (int k = 1; k < repeat && best.result.status == "ok"; ++k) {
    Outcome o = runOnce(text, base_dir, cancel);
    if (o.result.status == "ok" && o.result.cpu_s < best.result.cpu_s) best = std::move(o);
  }
  return best;
}

TradeoffRow rowOf(const Candidate& c) {
  TradeoffRow r;
  r.formulation = c.formulation;
  r.integrator = c.integrator;
  r.step = c.step;
  r.rtol = c.rtol;
  return r;
}

std::string describeFormulation(const std::string& label) {
  const auto colon = label.find(':');
  if (colon == std::string::npos) return label;
  const std::string type = label.substr(0, colon), n = label.substr(colon + 1);
  if (type == "modal") return "modal, " + n + (n == "1" ? " mode" : " modes");
  return type + ", " + n + (n == "1" ? " element" : " elements");
}

std::string describeSolver(const TradeoffRow& r) {
  if (r.rtol) return r.integrator + " rtol = " + short3(*r.rtol);
  return r.integrator + " h = " + short3(r.step);
}

std::string describeRow(const TradeoffRow& r) {
  std::string s;
  for (const auto& [body, label] : r.formulation) s += body + ": " + describeFormulation(label) + "; ";
  return s + describeSolver(r);
}

std::vector<std::string> positionSensors(const std::string& text) {
  spec::Model model;
  std::vector<std::string> names;
  if (!io::parseModel(text, model).empty()) return names;
  for (const auto& s : model.sensors)
    if (s.type == spec::SensorType::Position) names.push_back(s.name);
  return names;
}

// Fills a row's measures from its run against the reference.
void measure(const Series& reference, const Outcome& o, const std::vector<std::string>& sensors,
             double tolerance, TradeoffRow& row) {
  row.status = o.result.status;
  row.error = o.result.error;
  row.cpu_s = o.result.cpu_s;
  row.stats = o.result.stats;
  row.coordinates = o.coordinates;
  row.warnings = o.result.warnings;
  const Series& s = o.series;
  if (!s.t.empty()) {
    row.energy_drift = maxDrift(s, std::string(kEnergy) + ".total");
    double peak = 0.0;
    const auto kin = std::find(s.columns.begin(), s.columns.end(), std::string(kEnergy) + ".kinetic");
    const auto str = std::find(s.columns.begin(), s.columns.end(), std::string(kEnergy) + ".strain");
    for (const auto& r : s.rows)
      peak = std::max(peak, (kin != s.columns.end() ? std::abs(r[kin - s.columns.begin()]) : 0.0) +
                                (str != s.columns.end() ? std::abs(r[str - s.columns.begin()]) : 0.0));
    row.energy_drift_rel = peak > 0 ? row.energy_drift / peak : NAN;
    row.constraint_drift = maxAbs(s, std::string(kConstraints) + ".position");
  }
  if (row.status != "ok") return;
  std::string problem;
  if (!compareSeries(reference, s, sensors, row.errors, problem)) {
    row.status = "failed";
    row.error = "not comparable with the reference: " + problem;
    return;
  }
  row.error_rel = row.error_rms_rel = 0.0;
  for (const auto& e : row.errors) {
    row.error_rel = std::max(row.error_rel, e.max_rel);
    row.error_rms_rel = std::max(row.error_rms_rel, e.rms_rel);
  }
  row.within = row.error_rel <= tolerance;
}

bool sameTimes(const Series& a, const Series& b) {
  if (a.t.size() != b.t.size()) return false;
  for (size_t k = 0; k < a.t.size(); ++k)
    if (std::abs(a.t[k] - b.t[k]) > 1e-9 * std::max(1.0, std::abs(b.t[k]))) return false;
  return true;
}

bool isAdaptive(const std::string& integrator) {
  const IntegratorTraits* t = integratorTraits(integrator);
  return t && t->estimates_error;
}

}  // namespace

std::string formulationFromShorthand(const std::string& text) {
  if (!text.empty() && text.front() == '{') {
    const json j = json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("type") || !j["type"].is_string())
      throw std::invalid_argument("'" + text + "' is not a formulation object with a \"type\"");
    return j.dump();
  }
  const auto colon = text.find(':');
  const std::string type = text.substr(0, colon);
  json f{{"type", type}};
  static const std::set<std::string> types{"rigid", "modal", "ancf-beam", "ancf-cable",
                                           "ancf-plate"};
  if (!types.count(type))
    throw std::invalid_argument("unknown formulation '" + type +
                                "' (rigid, modal:N, ancf-beam:N, ancf-cable:N, ancf-plate:NxM)");
  if (colon == std::string::npos) {
    if (type != "rigid") throw std::invalid_argument("'" + text + "' needs a count, e.g. " + type + ":4");
    return f.dump();
  }
  const std::string n = text.substr(colon + 1);
  auto count = [&](const std::string& s) {
    size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != s.size() || v < 1) throw std::invalid_argument("'" + text + "': bad count '" + s + "'");
    return v;
  };
  if (type == "rigid") throw std::invalid_argument("'rigid' takes no count");
  if (type == "modal") f["modes"] = count(n);
  else if (type == "ancf-plate") {
    const auto x = n.find('x');
    if (x == std::string::npos) throw std::invalid_argument("'" + text + "': plates need NxM elements");
    f["elements"] = {count(n.substr(0, x)), count(n.substr(x + 1))};
  } else f["elements"] = count(n);
  return f.dump();
}

std::string formulationLabel(const json& f) {
  const std::string type = f.value("type", "?");
  if (type == "modal" && f.contains("modes")) return "modal:" + f["modes"].dump();
  if (f.contains("elements")) {
    const json& e = f["elements"];
    if (e.is_array() && e.size() == 2) return type + ":" + e[0].dump() + "x" + e[1].dump();
    return type + ":" + e.dump();
  }
  return type;
}

bool planFromJson(const json& j, TradeoffPlan& plan, std::vector<spec::Issue>& issues) {
  const size_t before = issues.size();
  if (!j.is_object()) {
    issues.push_back({"", "the plan must be an object"});
    return false;
  }
  static const std::set<std::string> keys{"model",  "set",       "integrators", "steps",
                                          "rtols",  "formulations", "sensors",  "tolerance",
                                          "reference", "repeat"};
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!keys.count(it.key())) issues.push_back({it.key(), "unknown key"});
  auto numbers = [&](const char* key, std::vector<double>& out) {
    if (!j.contains(key)) return;
    if (!j[key].is_array()) return issues.push_back({key, "must be an array of numbers > 0"});
    for (size_t i = 0; i < j[key].size(); ++i) {
      const json& v = j[key][i];
      if (!v.is_number() || !(v.get<double>() > 0))
        issues.push_back({std::string(key) + "[" + std::to_string(i) + "]", "must be a number > 0"});
      else out.push_back(v.get<double>());
    }
  };
  auto strings = [&](const char* key, std::vector<std::string>& out) {
    if (!j.contains(key)) return;
    if (!j[key].is_array()) return issues.push_back({key, "must be an array of strings"});
    for (size_t i = 0; i < j[key].size(); ++i) {
      if (!j[key][i].is_string())
        issues.push_back({std::string(key) + "[" + std::to_string(i) + "]", "must be a string"});
      else out.push_back(j[key][i].get<std::string>());
    }
  };
  strings("integrators", plan.integrators);
  numbers("steps", plan.steps);
  numbers("rtols", plan.rtols);
  strings("sensors", plan.sensors);
  if (j.contains("tolerance")) {
    if (!j["tolerance"].is_number() || !(j["tolerance"].get<double>() > 0))
      issues.push_back({"tolerance", "must be a number > 0 (relative error)"});
    else plan.tolerance = j["tolerance"].get<double>();
  }
  if (j.contains("repeat")) {
    if (!j["repeat"].is_number_integer() || j["repeat"].get<int>() < 1 || j["repeat"].get<int>() > 20)
      issues.push_back({"repeat", "must be an integer from 1 to 20"});
    else plan.repeat = j["repeat"].get<int>();
  }
  if (j.contains("formulations")) {
    const json& f = j["formulations"];
    if (!f.is_object()) issues.push_back({"formulations", "must be an object: body -> [formulations]"});
    else
      for (auto it = f.begin(); it != f.end(); ++it) {
        const std::string path = "formulations." + it.key();
        if (!it.value().is_array() || it.value().empty()) {
          issues.push_back({path, "must be a non-empty array"});
          continue;
        }
        std::vector<std::string> list;
        for (size_t i = 0; i < it.value().size(); ++i) {
          const json& v = it.value()[i];
          try {
            list.push_back(formulationFromShorthand(v.is_string() ? v.get<std::string>() : v.dump()));
          } catch (const std::invalid_argument& e) {
            issues.push_back({path + "[" + std::to_string(i) + "]", e.what()});
          }
        }
        plan.formulations.emplace_back(it.key(), list);
      }
  }
  if (j.contains("reference")) {
    const json& r = j["reference"];
    if (!r.is_object()) issues.push_back({"reference", "must be an object"});
    else
      for (auto it = r.begin(); it != r.end(); ++it) {
        const std::string path = "reference." + it.key();
        const json& v = it.value();
        if (it.key() == "csv" && v.is_string()) plan.reference_csv = v.get<std::string>();
        else if (it.key() == "integrator" && v.is_string()) plan.reference_integrator = v.get<std::string>();
        else if (it.key() == "step" && v.is_number() && v.get<double>() > 0) plan.reference_step = v.get<double>();
        else if (it.key() == "rtol" && v.is_number() && v.get<double>() > 0) plan.reference_rtol = v.get<double>();
        else if (it.key() == "csv" || it.key() == "integrator" || it.key() == "step" || it.key() == "rtol")
          issues.push_back({path, it.key() == "csv" || it.key() == "integrator" ? "must be a string"
                                                                               : "must be a number > 0"});
        else issues.push_back({path, "unknown key (csv, integrator, step, rtol)"});
      }
  }
  if (j.contains("set")) {
    if (!j["set"].is_object()) issues.push_back({"set", "must be an object: path -> value"});
    else
      for (auto it = j["set"].begin(); it != j["set"].end(); ++it)
        plan.sets.emplace_back(it.key(), it.value().dump());
  }
  return issues.size() == before;
}

// A validated trade-off: every run's model text, compiled once to check it.
struct PreparedTradeoff {
  TradeoffPlan plan;
  std::string base_dir, model;
  json base;                     // the model with the plan's sets and the trade-off sensors
  std::vector<double> steps;     // the plan's steps (or the defaults)
  std::vector<std::string> sensors;
  std::vector<Candidate> grid;
  Series reference_csv;          // a given reference, read
};

std::shared_ptr<PreparedTradeoff> prepareTradeoff(const std::string& model_text,
                                                  const std::string& base_dir,
                                                  const TradeoffPlan& plan,
                                                  std::vector<spec::Issue>& issues) {
  auto p = std::make_shared<PreparedTradeoff>();
  p->plan = plan;
  p->base_dir = base_dir;
  // The model with the plan's sets, valid as given.
  std::string text = model_text;
  if (!plan.sets.empty()) {
    std::vector<spec::Issue> found = io::applyOverrides(text, plan.sets);
    if (!found.empty()) {
      issues.insert(issues.end(), found.begin(), found.end());
      return nullptr;
    }
  }
  spec::Model model;
  {
    std::vector<spec::Issue> found;
    if (!compile(text, base_dir, found)) {
      issues.insert(issues.end(), found.begin(), found.end());
      return nullptr;
    }
    io::parseModel(text, model);
  }
  p->model = model.name;
  if (model.solver.analysis != "dynamic") {
    issues.push_back({"solver.analysis", "the trade-off measures dynamic runs"});
    return nullptr;
  }
  json base = json::parse(text);
  // Every run samples at the model's output step, and records energy and constraints.
  base["solver"]["output_step"] = model.solver.output_step.value_or(model.solver.step);
  base["sensors"].push_back({{"name", kEnergy}, {"type", "energy"}});
  base["sensors"].push_back({{"name", kConstraints}, {"type", "constraint_violation"}});

  // The grid's axes.
  std::vector<std::string> integrators = plan.integrators;
  if (integrators.empty()) {
    std::stringstream names(integratorNames());
    for (std::string n; std::getline(names, n, ',');) integrators.push_back(n.substr(n.find_first_not_of(' ')));
  }
  for (size_t i = 0; i < integrators.size(); ++i) {
    try {
      makeIntegrator(integrators[i], IntegratorOptions{});
    } catch (const std::invalid_argument& e) {
      issues.push_back({"plan.integrators[" + std::to_string(i) + "]", e.what()});
    }
  }
  std::vector<double> steps = plan.steps;
  if (steps.empty() && plan.fixed_steps)
    for (double f : {4.0, 2.0, 1.0, 0.5}) steps.push_back(f * model.solver.step);
  if (!plan.fixed_steps && plan.rtols.empty())
    issues.push_back({"plan.steps", "no fixed steps and no rtols: nothing to run"});
  p->sensors = plan.sensors.empty() ? positionSensors(text) : plan.sensors;
  if (p->sensors.empty())
    issues.push_back({"plan.sensors", "the model has no position sensor: name the sensors to compare"});
  if (!issues.empty()) return nullptr;

  // Formulation combinations: the cartesian product over the listed bodies.
  std::vector<std::vector<std::pair<std::string, std::string>>> forms{{}};
  for (const auto& [body, list] : plan.formulations) {
    std::vector<std::vector<std::pair<std::string, std::string>>> next;
    for (const auto& prefix : forms)
      for (const std::string& f : list) {
        auto combo = prefix;
        combo.emplace_back(body, f);
        next.push_back(combo);
      }
    forms = next;
  }
  std::vector<Candidate> grid;
  for (const auto& combo : forms)
    for (const std::string& integ : integrators) {
      std::vector<std::pair<double, std::optional<double>>> settings;
      for (double h : steps) settings.emplace_back(h, std::nullopt);
      if (isAdaptive(integ))
        for (double rtol : plan.rtols) settings.emplace_back(model.solver.step, rtol);
      for (const auto& [h, rtol] : settings) {
        Candidate c;
        c.integrator = integ;
        c.step = h;
        c.rtol = rtol;
        c.formulation_json = combo;
        for (const auto& [body, f] : combo) c.formulation.emplace_back(body, formulationLabel(json::parse(f)));
        grid.push_back(c);
      }
    }
  // Compile every combination first: a bad one stops the trade-off before anything runs.
  for (Candidate& c : grid) {
    std::vector<spec::Issue> found;
    c.text = variant(base, c, found);
    if (found.empty()) compile(c.text, base_dir, found);
    for (auto& f : found) {
      std::string where = describeRow(rowOf(c));
      issues.push_back({f.path, f.message + " (in the run " + where + ")"});
    }
    if (!issues.empty()) return nullptr;
  }

  if (!plan.reference_csv.empty()) {
    std::string problem;
    Series& r = p->reference_csv;
    if (!io::readCsv(plan.reference_csv, r.columns, r.t, r.rows, problem)) {
      issues.push_back({"plan.reference.csv", problem});
      return nullptr;
    }
  }
  p->base = std::move(base);
  p->steps = std::move(steps);
  p->grid = std::move(grid);
  return p;
}

bool executeTradeoff(const PreparedTradeoff& p, TradeoffReport& report,
                     std::vector<spec::Issue>& issues, const TradeoffProgress& progress,
                     const std::atomic<bool>* cancel) {
  const TradeoffPlan& plan = p.plan;
  const json& base = p.base;
  const std::string& base_dir = p.base_dir;
  const std::vector<Candidate>& grid = p.grid;
  const std::vector<double>& steps = p.steps;
  report = TradeoffReport{};
  report.tolerance = plan.tolerance;
  report.model = p.model;
  report.sensors = p.sensors;

  // The reference.
  Series reference;
  const int total = static_cast<int>(grid.size()) + (plan.reference_csv.empty() ? 2 : 0);
  int done = 0;
  if (!plan.reference_csv.empty()) {
    reference = p.reference_csv;
    report.reference = "a given CSV (" + std::to_string(reference.t.size()) + " samples)";
  } else {
    Candidate ref;
    // Default: generalized-alpha, implicit (stable on stiff meshes) and second order on
    // every formulation, so that its Richardson extrapolation below is sound.
    ref.integrator = plan.reference_integrator.empty() ? "generalized-alpha" : plan.reference_integrator;
    ref.step = plan.reference_step > 0 ? plan.reference_step
               : steps.empty()           ? base["solver"].value("step", 1e-3) / 4
                                         : *std::min_element(steps.begin(), steps.end()) / 4;
    ref.rtol = plan.reference_rtol;
    // The reference samples 8 times as often as the runs: where a run's samples fall between
    // the reference's (a step that does not divide the output step), the cubic interpolation
    // adds an error 8^4 times smaller than at the runs' own sampling.
    // That sampling is a multiple of twice the reference step, so that the run at twice the
    // step samples at the same times (for the extrapolation below).
    // Its Newton iterations are converged 100 times tighter than the model asks (over many
    // small steps, and in chaotic scenes, the iteration error otherwise sets a floor).
    json ref_base = base;
    ref_base["solver"]["tolerance"] = 0.01 * base["solver"].value("tolerance", 1e-8);
    const double h2 = 2 * ref.step;
    ref_base["solver"]["output_step"] =
        std::max(1.0, std::round(base["solver"]["output_step"].get<double>() / 8 / h2)) * h2;
    std::vector<spec::Issue> found;
    ref.text = variant(ref_base, ref, found);
    if (found.empty()) compile(ref.text, base_dir, found);
    if (!found.empty()) {
      for (auto& f : found) issues.push_back({"plan.reference", f.path + ": " + f.message});
      return false;
    }
    // Its own accuracy: compared with a run at twice its step (ten times its rtol). Without
    // a given reference step the step is halved until that difference is under a twentieth
    // of the tolerance (at most 4 halvings).
    const bool refine = plan.reference_step <= 0 && !plan.reference_rtol;
    Candidate check = ref;
    if (ref.rtol) check.rtol = *ref.rtol * 10;
    else check.step = 2 * ref.step;
    check.text = variant(ref_base, check, found);
    Outcome coarse;
    // 2^p of the reference integrator's order p.
    const double order = std::ldexp(1.0, integratorTraits(ref.integrator)->order);
    for (int halvings = 0;; ++halvings) {
      if (halvings == 0) {
        if (progress) progress(done, total, "reference check: " + describeSolver(rowOf(check)));
        coarse = runOnce(check.text, base_dir, cancel);
        ++done;
      }
      if (progress) progress(done, total, "reference: " + describeSolver(rowOf(ref)));
      Outcome fine = runOnce(ref.text, base_dir, cancel);
      ++done;
      if (fine.result.status != "ok") {
        report.cancelled = fine.result.status == "cancelled";
        issues.push_back({"plan.reference", "the reference run (the model as given, " +
                                                describeSolver(rowOf(ref)) + ") " +
                                                fine.result.status + ": " + fine.result.error});
        return false;
      }
      TradeoffRow r;
      measure(fine.series, coarse, report.sensors, plan.tolerance, r);
      // The fine run's error, estimated from the difference (Richardson: fine - exact ~
      // (coarse - fine) / (2^p - 1) for an order-p method at fixed steps).
      report.reference_check = r.status == "ok" ? r.error_rel / (ref.rtol ? 1.0 : order - 1.0) : NAN;
      reference = std::move(fine.series);
      report.reference_cpu_s = fine.result.cpu_s;
      if (!refine || halvings == 4 ||
          (std::isfinite(report.reference_check) && report.reference_check <= plan.tolerance / 20))
        break;
      coarse.series = reference;
      coarse.result = fine.result;
      ref.step /= 2;
      ref.text = variant(ref_base, ref, found);
    }
    report.reference = "the model as given, " + describeSolver(rowOf(ref));
    // At fixed steps, the last two runs give a Richardson-extrapolated reference, an order
    // more accurate, where both sampled at the same times.
    if (!ref.rtol && coarse.result.status == "ok" && sameTimes(coarse.series, reference) &&
        coarse.series.columns == reference.columns) {
      for (size_t k = 0; k < reference.rows.size(); ++k)
        for (size_t j = 0; j < reference.columns.size(); ++j)
          reference.rows[k][j] += (reference.rows[k][j] - coarse.series.rows[k][j]) / (order - 1);
      report.reference += ", Richardson-extrapolated from h = " + short3(2 * ref.step);
    }
  }

  // The grid.
  for (const Candidate& c : grid) {
    if (cancel && cancel->load()) {
      report.cancelled = true;
      break;
    }
    TradeoffRow row = rowOf(c);
    if (progress) progress(done, total, describeRow(row));
    const Outcome o = runBest(c.text, base_dir, plan.repeat, cancel);
    ++done;
    measure(reference, o, report.sensors, plan.tolerance, row);
    if (o.result.status == "cancelled") {
      report.cancelled = true;
      break;
    }
    report.rows.push_back(std::move(row));
  }

  // The verdict: the fastest within the tolerance.
  for (int i = 0; i < static_cast<int>(report.rows.size()); ++i) {
    const TradeoffRow& r = report.rows[i];
    if (r.within && (report.cheapest < 0 || r.cpu_s < report.rows[report.cheapest].cpu_s))
      report.cheapest = i;
    if (r.status == "ok" && (report.most_accurate < 0 ||
                             r.error_rel < report.rows[report.most_accurate].error_rel))
      report.most_accurate = i;
  }
  report.verdict = verdictWithin(report, plan.tolerance);
  if (std::isfinite(report.reference_check) && report.reference_check > 0.1 * plan.tolerance)
    report.warnings.push_back("the reference is not much better than the tolerance: a run at " +
                              std::string(plan.reference_rtol ? "ten times its rtol" : "twice its step") +
                              " differs from it by " + short3(report.reference_check) +
                              "; refine reference.step");
  // Warnings of the runs, once each, with the run that first raised them.
  std::set<std::string> seen;
  for (const TradeoffRow& r : report.rows)
    for (const std::string& w : r.warnings) {
      // A step longer than the output step is the grid's choice, not news.
      if (w.rfind("output_step rounded", 0) == 0) continue;
      if (seen.insert(w).second) report.warnings.push_back(describeRow(r) + ": " + w);
    }
  return true;
}

std::string verdictWithin(const TradeoffReport& report, double tolerance) {
  int cheapest = -1;
  for (int i = 0; i < static_cast<int>(report.rows.size()); ++i) {
    const TradeoffRow& r = report.rows[i];
    if (r.status == "ok" && r.error_rel <= tolerance &&
        (cheapest < 0 || r.cpu_s < report.rows[cheapest].cpu_s))
      cheapest = i;
  }
  auto line = [&](const TradeoffRow& r) {
    return describeRow(r) + ": " + short3(r.cpu_s) + " s, error " + short3(r.error_rel);
  };
  if (cheapest >= 0) return line(report.rows[cheapest]);
  if (report.most_accurate >= 0)
    return "nothing within " + short3(tolerance) + "; the most accurate: " +
           line(report.rows[report.most_accurate]);
  return "no run succeeded";
}

bool runTradeoff(const std::string& model_text, const std::string& base_dir,
                 const TradeoffPlan& plan, TradeoffReport& report,
                 std::vector<spec::Issue>& issues, const TradeoffProgress& progress,
                 const std::atomic<bool>* cancel) {
  const auto prepared = prepareTradeoff(model_text, base_dir, plan, issues);
  return prepared && executeTradeoff(*prepared, report, issues, progress, cancel);
}

int tradeoffRuns(const PreparedTradeoff& p) {
  return static_cast<int>(p.grid.size()) + (p.plan.reference_csv.empty() ? 2 : 0);
}

std::string tradeoffCsv(const TradeoffReport& r) {
  std::string out;
  std::vector<std::string> bodies;
  for (const auto& row : r.rows)
    for (const auto& [b, f] : row.formulation)
      if (std::find(bodies.begin(), bodies.end(), b) == bodies.end()) bodies.push_back(b);
  for (const auto& b : bodies) out += "formulation." + b + ",";
  out += "integrator,step,rtol,status,cpu_s,coordinates,steps,rejected,newton_iterations,"
         "factorizations,error_rel,error_rms_rel,error_per_rtol";
  for (const auto& s : r.sensors) out += "," + s + ".max_abs," + s + ".rms_abs," + s + ".max_rel";
  out += ",energy_drift,energy_drift_rel,constraint_drift,within_tolerance,error\n";
  for (const auto& row : r.rows) {
    for (const auto& b : bodies) {
      std::string label;
      for (const auto& [bb, f] : row.formulation)
        if (bb == b) label = f;
      out += label + ",";
    }
    out += row.integrator + "," + num(row.step) + "," + (row.rtol ? num(*row.rtol) : "") + "," +
           row.status + "," + num(row.cpu_s) + "," + std::to_string(row.coordinates) + "," +
           std::to_string(row.stats.steps) + "," + std::to_string(row.stats.rejected) + "," +
           std::to_string(row.stats.newton_iterations) + "," +
           std::to_string(row.stats.factorizations) + "," + num(row.error_rel) + "," +
           num(row.error_rms_rel) + "," + (row.rtol ? num(row.error_rel / *row.rtol) : "");
    for (const auto& s : r.sensors) {
      const SensorError* e = nullptr;
      for (const auto& x : row.errors)
        if (x.sensor == s) e = &x;
      out += e ? "," + num(e->max_abs) + "," + num(e->rms_abs) + "," + num(e->max_rel) : ",,,";
    }
    std::string err = row.error;
    std::replace(err.begin(), err.end(), '"', '\'');
    out += "," + num(row.energy_drift) + "," + num(row.energy_drift_rel) + "," +
           num(row.constraint_drift) + "," + (row.within ? "1" : "0") + ",\"" + err + "\"\n";
  }
  return out;
}

nlohmann::ordered_json tradeoffJson(const TradeoffReport& r) {
  using ojson = nlohmann::ordered_json;
  auto number = [](double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); };
  ojson rows = ojson::array();
  for (const auto& row : r.rows) {
    ojson f = ojson::object();
    for (const auto& [b, l] : row.formulation) f[b] = l;
    ojson errs = ojson::object();
    for (const auto& e : row.errors)
      errs[e.sensor] = {{"max_abs", number(e.max_abs)}, {"rms_abs", number(e.rms_abs)},
                        {"scale", number(e.scale)},     {"max_rel", number(e.max_rel)},
                        {"rms_rel", number(e.rms_rel)}};
    rows.push_back({{"formulation", f},
                    {"integrator", row.integrator},
                    {"step", row.step},
                    {"rtol", row.rtol ? ojson(*row.rtol) : ojson(nullptr)},
                    {"label", describeRow(row)},
                    {"status", row.status},
                    {"error", row.error},
                    {"cpu_s", row.cpu_s},
                    {"coordinates", row.coordinates},
                    {"steps", row.stats.steps},
                    {"rejected", row.stats.rejected},
                    {"newton_iterations", row.stats.newton_iterations},
                    {"factorizations", row.stats.factorizations},
                    {"error_rel", number(row.error_rel)},
                    {"error_rms_rel", number(row.error_rms_rel)},
                    // Tolerance proportionality: the error over rtol (adaptive rows).
                    {"error_per_rtol", row.rtol ? number(row.error_rel / *row.rtol) : ojson(nullptr)},
                    {"sensors", errs},
                    {"energy_drift", number(row.energy_drift)},
                    {"energy_drift_rel", number(row.energy_drift_rel)},
                    {"constraint_drift", number(row.constraint_drift)},
                    {"within_tolerance", row.within},
                    {"warnings", row.warnings}});
  }
  return {{"model", r.model},
          {"sensors", r.sensors},
          {"tolerance", r.tolerance},
          {"reference", {{"how", r.reference}, {"cpu_s", r.reference_cpu_s},
                         {"check", number(r.reference_check)}}},
          {"cheapest", r.cheapest >= 0 ? ojson(r.cheapest) : ojson(nullptr)},
          {"most_accurate", r.most_accurate >= 0 ? ojson(r.most_accurate) : ojson(nullptr)},
          {"verdict", r.verdict},
          {"warnings", r.warnings},
          {"cancelled", r.cancelled},
          {"rows", rows}};
}

}  // namespace flexmbd::server
