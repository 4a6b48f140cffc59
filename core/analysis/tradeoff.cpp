#include "analysis/tradeoff.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <sstream>

#include "io/csv.h"
#include "model/model.h"
#include "model_loader.h"
#include "simulation.h"
#include "util/cartesian.h"

namespace flexmbd {

namespace {

// Sensors the trade-off adds to every run: energy drift and constraint drift.
constexpr const char* kEnergy = "tradeoff_energy";
constexpr const char* kConstraints = "tradeoff_constraints";

// Shortest form with at most 3 significant digits, for labels and the verdict.
std::string short3(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

using Combination = std::vector<std::pair<std::string, const FormulationChoice*>>;

// One combination of the grid: its setting, its spec, and that spec compiled.
struct Candidate {
  Combination formulation;  // body -> choice
  std::string integrator;
  double step = 0.0;
  std::optional<double> rtol;
  spec::Model model;  // the spec of this run
  // Compiled once when the grid is prepared; every run (and repeat) makes its own Data.
  std::shared_ptr<const Model> compiled;
};

TradeoffRow rowOf(const Candidate& c) {
  TradeoffRow r;
  for (const auto& [body, choice] : c.formulation) r.formulation.emplace_back(body, choice->label);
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

// The overrides that switch the formulations of a combination: the choice's keys over the
// model's formulation of the same type, else the choice's object in place of it.
io::Overrides formulationSets(const spec::Model& model, const Combination& combo,
                              std::vector<spec::Issue>& issues) {
  io::Overrides sets;
  for (const auto& [body, choice] : combo) {
    const auto b = std::find_if(model.bodies.begin(), model.bodies.end(),
                                [&name = body](const spec::Body& x) { return x.name == name; });
    if (b == model.bodies.end()) {
      issues.push_back({"plan.formulations." + body, "no beam or plate named '" + body + "'"});
      continue;
    }
    const std::string path = "bodies." + body + ".formulation";
    if (b->type == spec::BodyType::Rigid || b->formulation.type != choice->type) {
      sets.emplace_back(path, choice->object);
    } else {
      for (const auto& [key, value] : choice->keys) sets.emplace_back(path + "." + key, value);
    }
  }
  return sets;
}

// The spec of a candidate: the base with the solver and the formulations replaced, compiled.
// Problems go to `issues`.
void build(const spec::Model& base, const std::string& base_dir, Candidate& c,
           std::vector<spec::Issue>& issues) {
  spec::Model m = base;
  m.solver.integrator = c.integrator;
  m.solver.step = c.step;
  m.solver.rtol = c.rtol;
  if (!c.rtol) m.solver.atol.reset();
  std::vector<spec::Issue> found;
  const io::Overrides sets = formulationSets(m, c.formulation, found);
  if (found.empty()) {
    LoadedModel loaded = loadVariant(m, base_dir, sets, Compile::Yes);
    found = std::move(loaded.issues);
    c.model = std::move(loaded.spec);
    if (loaded.sim) c.compiled = loaded.sim->sharedModel();
  }
  issues.insert(issues.end(), found.begin(), found.end());
}

using Outcome = TradeoffOutcome;

// Runs a compiled simulation from its initial state.
Outcome runOnce(Simulation& sim, const std::atomic<bool>* cancel) {
  Outcome o;
  o.series.columns = sim.columns();
  o.coordinates = sim.system().numCoordinates();
  o.result = sim.run(
      [&](double t, const std::vector<double>& v) {
        o.series.t.push_back(t);
        o.series.rows.push_back(v);
      },
      {}, cancel);
  return o;
}

// Runs a candidate on a fresh Data of its compiled model (compiled again only if it was not).
Outcome runCandidate(const Candidate& c, const std::atomic<bool>* cancel) {
  std::vector<spec::Issue> issues;
  std::unique_ptr<Simulation> sim = c.compiled ? Simulation::create(c.compiled, c.model, issues)
                                               : Simulation::create(c.model, issues);
  if (!sim) {
    Outcome o;
    o.result.status = "failed";
    o.result.error = issues.empty() ? "invalid model" : issues.front().path + ": " + issues.front().message;
    return o;
  }
  return runOnce(*sim, cancel);
}

// The least CPU time of `repeat` runs (each on a fresh Data of the candidate's one compile).
Outcome runBest(const Candidate& c, int repeat, const std::atomic<bool>* cancel) {
  Outcome best = runCandidate(c, cancel);
  for (int k = 1; k < repeat && best.result.status == "ok"; ++k) {
    Outcome o = runCandidate(c, cancel);
    if (o.result.status == "ok" && o.result.cpu_s < best.result.cpu_s) best = std::move(o);
  }
  return best;
}

std::vector<std::string> positionSensors(const spec::Model& model) {
  std::vector<std::string> names;
  for (const auto& s : model.sensors)
    if (s.type == spec::SensorType::Position) names.push_back(s.name);
  return names;
}

// Fills a row's energy and constraint drifts from its run.
void measureDrifts(const Series& s, TradeoffRow& row) {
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

// Fills a row's measures from its run against the reference.
void measure(const Series& reference, const Outcome& o, const std::vector<std::string>& sensors,
             double tolerance, TradeoffRow& row) {
  row.status = o.result.status;
  row.error = o.result.error;
  row.cpu_s = o.result.cpu_s;
  row.stats = o.result.stats;
  row.coordinates = o.coordinates;
  row.warnings = o.result.warnings;
  if (!o.series.t.empty()) measureDrifts(o.series, row);
  if (row.status != "ok") return;
  std::string problem;
  if (!compareSeries(reference, o.series, sensors, row.errors, problem)) {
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

spec::Sensor tradeoffSensor(const std::string& name, spec::SensorType type) {
  spec::Sensor s;
  s.path = "sensors." + name;
  s.name = name;
  s.type = type;
  return s;
}

}  // namespace

// A validated trade-off: every run's spec, compiled.
struct PreparedTradeoff {
  TradeoffPlan plan;
  std::string base_dir, model;
  spec::Model base;              // the model with the plan's sets and the trade-off sensors
  std::vector<double> steps;     // the plan's steps (or the defaults)
  std::vector<std::string> sensors;
  std::vector<Candidate> grid;
  Series reference_csv;          // a given reference, read
};

namespace {

// The integrators of the plan (every registered one by default), each checked.
std::vector<std::string> planIntegrators(const TradeoffPlan& plan, std::vector<spec::Issue>& issues) {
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
  return integrators;
}

// The grid: formulation combinations (the cartesian product over the listed bodies) x
// integrators x (fixed steps, then rtols for the integrators that adapt).
std::vector<Candidate> gridOf(const TradeoffPlan& plan, const std::vector<std::string>& integrators,
                              const std::vector<double>& steps, double model_step) {
  std::vector<std::vector<std::pair<std::string, const FormulationChoice*>>> axes;
  for (const auto& [body, list] : plan.formulations) {
    axes.emplace_back();
    for (const FormulationChoice& f : list) axes.back().emplace_back(body, &f);
  }
  std::vector<Candidate> grid;
  for (const Combination& combo : cartesianProduct(axes))
    for (const std::string& integ : integrators) {
      std::vector<std::pair<double, std::optional<double>>> settings;
      for (double h : steps) settings.emplace_back(h, std::nullopt);
      if (isAdaptive(integ))
        for (double rtol : plan.rtols) settings.emplace_back(model_step, rtol);
      for (const auto& [h, rtol] : settings) {
        Candidate& c = grid.emplace_back();
        c.formulation = combo;
        c.integrator = integ;
        c.step = h;
        c.rtol = rtol;
      }
    }
  return grid;
}

// The base of every run: the plan's sets applied; sampling at the model's output step, and
// energy and constraints recorded. Problems go to `issues`.
bool baseOf(const spec::Model& model, const std::string& base_dir, const TradeoffPlan& plan,
            spec::Model& base, std::vector<spec::Issue>& issues) {
  LoadedModel loaded = loadVariant(model, base_dir, plan.sets, Compile::Yes);
  if (!loaded.ok()) {
    issues.insert(issues.end(), loaded.issues.begin(), loaded.issues.end());
    return false;
  }
  base = std::move(loaded.spec);
  if (base.solver.analysis != "dynamic") {
    issues.push_back({"solver.analysis", "the trade-off measures dynamic runs"});
    return false;
  }
  return true;
}

}  // namespace

std::shared_ptr<PreparedTradeoff> prepareTradeoff(const spec::Model& model,
                                                  const std::string& base_dir,
                                                  const TradeoffPlan& plan,
                                                  std::vector<spec::Issue>& issues) {
  auto p = std::make_shared<PreparedTradeoff>();
  p->plan = plan;
  p->base_dir = base_dir;
  spec::Model base;
  if (!baseOf(model, base_dir, plan, base, issues)) return nullptr;
  p->model = base.name;
  const std::vector<std::string> integrators = planIntegrators(plan, issues);
  std::vector<double> steps = plan.steps;
  if (steps.empty() && plan.fixed_steps)
    for (double f : {4.0, 2.0, 1.0, 0.5}) steps.push_back(f * base.solver.step);
  if (!plan.fixed_steps && plan.rtols.empty())
    issues.push_back({"plan.steps", "no fixed steps and no rtols: nothing to run"});
  p->sensors = plan.sensors.empty() ? positionSensors(base) : plan.sensors;
  if (p->sensors.empty())
    issues.push_back({"plan.sensors", "the model has no position sensor: name the sensors to compare"});
  if (!issues.empty()) return nullptr;
  base.solver.output_step = base.solver.output_step.value_or(base.solver.step);
  base.sensors.push_back(tradeoffSensor(kEnergy, spec::SensorType::Energy));
  base.sensors.push_back(tradeoffSensor(kConstraints, spec::SensorType::ConstraintViolation));

  // Build and compile every combination first: a bad one stops the trade-off before anything runs.
  p->grid = gridOf(plan, integrators, steps, base.solver.step);
  for (Candidate& c : p->grid) {
    std::vector<spec::Issue> found;
    build(base, base_dir, c, found);
    for (auto& f : found)
      issues.push_back({f.path, f.message + " (in the run " + tradeoffRowLabel(rowOf(c)) + ")"});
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
  return p;
}

namespace {

// The reference's base: its Newton iterations converged 100 times tighter than the model
// asks (over many small steps, and in chaotic scenes, the iteration error otherwise sets a
// floor), sampling 8 times as often as the runs: where a run's samples fall between the
// reference's (a step that does not divide the output step), the cubic interpolation adds an
// error 8^4 times smaller than at the runs' own sampling. That sampling is a multiple of twice
// the reference step, so that the run at twice the step samples at the same times (for the
// extrapolation).
spec::Model referenceBase(const spec::Model& base, double step) {
  spec::Model m = base;
  m.solver.tolerance = 0.01 * base.solver.tolerance;
  const double h2 = 2 * step;
  m.solver.output_step = std::max(1.0, std::round(*base.solver.output_step / 8 / h2)) * h2;
  return m;
}

TradeoffTask taskOf(const PreparedTradeoff& p, const Candidate& c, std::string label) {
  return TradeoffTask{&c.model, c.compiled, p.base_dir, std::move(label)};
}

// The reference run of the model as given, its step halved (without a given step or rtol)
// until a run at twice its step (ten times its rtol) differs from it by under a twentieth
// of the tolerance (at most 4 halvings); then Richardson-extrapolated at fixed steps.
bool makeReference(const PreparedTradeoff& p, Series& reference, TradeoffReport& report,
                   std::vector<spec::Issue>& issues, int& done, int total,
                   const TradeoffProgress& progress, const std::atomic<bool>* cancel,
                   const TradeoffRunner& runner) {
  const TradeoffPlan& plan = p.plan;
  Candidate ref;
  // Default: generalized-alpha, implicit (stable on stiff meshes) and second order on
  // every formulation, so that its Richardson extrapolation is sound.
  ref.integrator = plan.reference_integrator.empty() ? "generalized-alpha" : plan.reference_integrator;
  ref.step = plan.reference_step > 0 ? plan.reference_step
             : p.steps.empty()       ? p.base.solver.step / 4
                                     : *std::min_element(p.steps.begin(), p.steps.end()) / 4;
  ref.rtol = plan.reference_rtol;
  const spec::Model ref_base = referenceBase(p.base, ref.step);
  std::vector<spec::Issue> found;
  build(ref_base, p.base_dir, ref, found);
  if (!found.empty()) {
    for (auto& f : found) issues.push_back({"plan.reference", f.path + ": " + f.message});
    return false;
  }
  const bool refine = plan.reference_step <= 0 && !plan.reference_rtol;
  Candidate check;
  check.integrator = ref.integrator;
  check.step = ref.rtol ? ref.step : 2 * ref.step;
  check.rtol = ref.rtol ? std::optional<double>(*ref.rtol * 10) : std::nullopt;
  build(ref_base, p.base_dir, check, found);
  Outcome coarse;
  // 2^p of the reference integrator's order p.
  const double order = std::ldexp(1.0, integratorTraits(ref.integrator)->order);
  for (int halvings = 0;; ++halvings) {
    Outcome fine;
    if (runner) {
      // Elsewhere: the check and the first reference together, then each refinement.
      std::vector<TradeoffTask> tasks;
      if (halvings == 0) tasks.push_back(taskOf(p, check, "reference check: " + describeSolver(rowOf(check))));
      tasks.push_back(taskOf(p, ref, "reference: " + describeSolver(rowOf(ref))));
      if (progress) progress(done, total, tasks.back().label);
      std::vector<Outcome> out = runner(tasks, 1, cancel);
      out.resize(tasks.size());
      if (halvings == 0) coarse = std::move(out.front());
      fine = std::move(out.back());
      done += static_cast<int>(tasks.size());
    } else {
      if (halvings == 0) {
        if (progress) progress(done, total, "reference check: " + describeSolver(rowOf(check)));
        coarse = runCandidate(check, cancel);
        ++done;
      }
      if (progress) progress(done, total, "reference: " + describeSolver(rowOf(ref)));
      fine = runCandidate(ref, cancel);
      ++done;
    }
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
    build(ref_base, p.base_dir, ref, found);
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
  return true;
}

// The report's warnings: a reference barely better than the tolerance, and the runs'
// warnings, once each, with the run that first raised them.
void collectWarnings(const TradeoffPlan& plan, TradeoffReport& report) {
  if (std::isfinite(report.reference_check) && report.reference_check > 0.1 * plan.tolerance)
    report.warnings.push_back("the reference is not much better than the tolerance: a run at " +
                              std::string(plan.reference_rtol ? "ten times its rtol" : "twice its step") +
                              " differs from it by " + short3(report.reference_check) +
                              "; refine reference.step");
  std::set<std::string> seen;
  for (const TradeoffRow& r : report.rows)
    for (const std::string& w : r.warnings) {
      // A step longer than the output step is the grid's choice, not news.
      if (w.rfind("output_step rounded", 0) == 0) continue;
      if (seen.insert(w).second) report.warnings.push_back(tradeoffRowLabel(r) + ": " + w);
    }
}

}  // namespace

bool executeTradeoff(const PreparedTradeoff& p, TradeoffReport& report,
                     std::vector<spec::Issue>& issues, const TradeoffProgress& progress,
                     const std::atomic<bool>* cancel, const TradeoffRunner& runner) {
  const TradeoffPlan& plan = p.plan;
  report = TradeoffReport{};
  report.tolerance = plan.tolerance;
  report.model = p.model;
  report.sensors = p.sensors;

  // The reference.
  Series reference;
  const int total = tradeoffRuns(p);
  int done = 0;
  if (!plan.reference_csv.empty()) {
    reference = p.reference_csv;
    report.reference = "a given CSV (" + std::to_string(reference.t.size()) + " samples)";
  } else if (!makeReference(p, reference, report, issues, done, total, progress, cancel, runner)) {
    return false;
  }

  // The grid: elsewhere at once, or here one run after another.
  std::vector<Outcome> elsewhere;
  if (runner && !p.grid.empty() && !(cancel && cancel->load())) {
    std::vector<TradeoffTask> tasks;
    for (const Candidate& c : p.grid) tasks.push_back(taskOf(p, c, tradeoffRowLabel(rowOf(c))));
    if (progress) progress(done, total, "the grid: " + std::to_string(tasks.size()) + " runs");
    elsewhere = runner(tasks, plan.repeat, cancel);
    elsewhere.resize(tasks.size());
  }
  for (std::size_t k = 0; k < p.grid.size(); ++k) {
    const Candidate& c = p.grid[k];
    if (!runner && cancel && cancel->load()) {
      report.cancelled = true;
      break;
    }
    TradeoffRow row = rowOf(c);
    if (!runner && progress) progress(done, total, tradeoffRowLabel(row));
    Outcome o = runner ? std::move(elsewhere[k]) : runBest(c, plan.repeat, cancel);
    if (o.coordinates == 0 && c.compiled) o.coordinates = c.compiled->n;
    ++done;
    measure(reference, o, report.sensors, plan.tolerance, row);
    if (o.result.status == "cancelled") {  // elsewhere, the runs that ended are kept
      report.cancelled = true;
      if (runner) continue;
      break;
    }
    report.rows.push_back(std::move(row));
  }

  // The verdict: the fastest within the tolerance; and the most accurate.
  report.cheapest = cheapestWithin(report, plan.tolerance);
  for (int i = 0; i < static_cast<int>(report.rows.size()); ++i) {
    const TradeoffRow& r = report.rows[i];
    if (r.status == "ok" && (report.most_accurate < 0 ||
                             r.error_rel < report.rows[report.most_accurate].error_rel))
      report.most_accurate = i;
  }
  report.verdict = verdictWithin(report, plan.tolerance);
  collectWarnings(plan, report);
  return true;
}

int cheapestWithin(const TradeoffReport& report, double tolerance) {
  int cheapest = -1;
  for (int i = 0; i < static_cast<int>(report.rows.size()); ++i) {
    const TradeoffRow& r = report.rows[i];
    if (r.status == "ok" && r.error_rel <= tolerance &&
        (cheapest < 0 || r.cpu_s < report.rows[cheapest].cpu_s))
      cheapest = i;
  }
  return cheapest;
}

std::string verdictWithin(const TradeoffReport& report, double tolerance) {
  const int cheapest = cheapestWithin(report, tolerance);
  auto line = [&](const TradeoffRow& r) {
    return tradeoffRowLabel(r) + ": " + short3(r.cpu_s) + " s, error " + short3(r.error_rel);
  };
  if (cheapest >= 0) return line(report.rows[cheapest]);
  if (report.most_accurate >= 0)
    return "nothing within " + short3(tolerance) + "; the most accurate: " +
           line(report.rows[report.most_accurate]);
  return "no run succeeded";
}

std::string tradeoffRowLabel(const TradeoffRow& r) {
  std::string s;
  for (const auto& [body, label] : r.formulation) s += body + ": " + describeFormulation(label) + "; ";
  return s + describeSolver(r);
}

bool runTradeoff(const spec::Model& model, const std::string& base_dir,
                 const TradeoffPlan& plan, TradeoffReport& report,
                 std::vector<spec::Issue>& issues, const TradeoffProgress& progress,
                 const std::atomic<bool>* cancel, const TradeoffRunner& runner) {
  const auto prepared = prepareTradeoff(model, base_dir, plan, issues);
  return prepared && executeTradeoff(*prepared, report, issues, progress, cancel, runner);
}

int tradeoffRuns(const PreparedTradeoff& p) {
  return static_cast<int>(p.grid.size()) + (p.plan.reference_csv.empty() ? 2 : 0);
}

}  // namespace flexmbd
