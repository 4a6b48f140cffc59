// flexmbd tradeoff: the work-precision trade-off of a scene (docs/tradeoff.md).
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli.h"
#include "slurm.h"
#include "io/csv.h"
#include "io/model_files.h"
#include "io/model_io.h"
#include "io/tradeoff_plan_io.h"
#include "model_loader.h"
#include "tradeoff.h"

namespace flexmbd::cli {

namespace {

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

std::vector<double> numbers(const std::string& option, const std::string& s) {
  std::vector<double> out;
  for (const std::string& item : splitList(s)) {
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || !(v > 0)) throw UsageError(option + ": '" + item + "' is not a number > 0");
    out.push_back(v);
  }
  if (out.empty()) throw UsageError(option + " needs a list of numbers");
  return out;
}

bool writeFile(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::trunc | std::ios::binary);
  f << text;
  f.flush();
  if (!f) std::cerr << "flexmbd tradeoff: cannot write " << path << "\n";
  return static_cast<bool>(f);
}

}  // namespace

int tradeoff(const std::vector<std::string>& args) {
  std::string file, out, json_out, svg_out, plan_file, reference_file, executor = "local";
  bool quiet = false, slurm_given = false;
  TradeoffPlan plan;
  server::SlurmOptions slurm;
  auto value = [&](size_t& i) { return optionValue(args, i); };
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (slurmOption(args, i, slurm, slurm_given)) continue;
    if (a == "--executor") {
      executor = value(i);
      if (executor != "local" && executor != "slurm") throw UsageError("--executor takes local or slurm");
      continue;
    }
    if (a == "--out") out = value(i);
    else if (a == "--json") json_out = value(i);
    else if (a == "--svg") svg_out = value(i);
    else if (a == "--plan") plan_file = value(i);
    else if (a == "--quiet") quiet = true;
    else if (a == "--integrators") plan.integrators = splitList(value(i));
    else if (a == "--steps" && i + 1 < args.size() && args[i + 1] == "none") {
      plan.fixed_steps = false;
      ++i;
    } else if (a == "--steps") plan.steps = numbers(a, value(i));
    else if (a == "--rtols") plan.rtols = numbers(a, value(i));
    else if (a == "--sensors") plan.sensors = splitList(value(i));
    else if (a == "--tolerance") plan.tolerance = numbers(a, value(i)).front();
    else if (a == "--reference") reference_file = value(i);
    else if (a == "--reference-integrator") plan.reference_integrator = value(i);
    else if (a == "--reference-step") plan.reference_step = numbers(a, value(i)).front();
    else if (a == "--reference-rtol") plan.reference_rtol = numbers(a, value(i)).front();
    else if (a == "--repeat") plan.repeat = std::max(1, static_cast<int>(numbers(a, value(i)).front()));
    else if (a == "--t-end") plan.sets.emplace_back("solver.t_end", value(i));
    else if (a == "--formulation") {
      // BODY=F1,F2,...  (F: rigid, modal:N, ancf-beam:N, ancf-cable:N, ancf-plate:NxM)
      const std::string kv = value(i);
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) throw UsageError("--formulation needs BODY=F1,F2,...");
      std::vector<FormulationChoice> list;
      for (const std::string& f : splitList(kv.substr(eq + 1))) {
        try {
          list.push_back(io::formulationChoice(f));
        } catch (const std::invalid_argument& e) {
          throw UsageError("--formulation " + kv.substr(0, eq) + ": " + e.what());
        }
      }
      if (list.empty()) throw UsageError("--formulation " + kv + ": no formulation listed");
      plan.formulations.emplace_back(kv.substr(0, eq), list);
    } else if (a == "--set") plan.sets.push_back(setOption(value(i)));
    else if (!a.empty() && a[0] == '-') throw UsageError("unknown option " + a);
    else if (file.empty()) file = a;
    else throw UsageError("unexpected argument " + a);
  }
  if (file.empty()) throw UsageError("missing MODEL.json");
  if (executor == "slurm" && slurm.spool.empty()) throw UsageError("--executor slurm needs --spool DIR");
  // On Slurm: the reference's runs, then the grid as one array (docs/slurm.md).
  std::shared_ptr<server::SlurmExecutor> cluster;
  TradeoffRunner runner;
  if (executor == "slurm") {
    try {
      cluster = std::make_shared<server::SlurmExecutor>(slurm);
    } catch (const std::exception& e) {
      std::cerr << "flexmbd tradeoff: " << e.what() << "\n";
      return 2;
    }
    runner = cluster->tradeoffRunner("tradeoff" + std::to_string(getpid()));
  }

  // Inputs: the model, a plan file (its keys fill what the options left unset), a reference.
  std::vector<spec::Issue> issues;
  std::string text;
  try {
    text = io::readFile(file);
    if (!plan_file.empty()) {
      TradeoffPlan from_file;
      std::vector<spec::Issue> found;
      const bool read = io::readTradeoffPlan(io::readFile(plan_file), from_file, found);
      for (auto& i : found)
        issues.push_back({i.path, i.path.empty() ? plan_file + ": " + i.message : i.message});
      if (read) {
        if (plan.integrators.empty()) plan.integrators = from_file.integrators;
        if (plan.steps.empty()) plan.steps = from_file.steps;
        if (plan.rtols.empty()) plan.rtols = from_file.rtols;
        if (plan.sensors.empty()) plan.sensors = from_file.sensors;
        if (plan.formulations.empty()) plan.formulations = from_file.formulations;
        if (plan.tolerance == TradeoffPlan{}.tolerance) plan.tolerance = from_file.tolerance;
        if (plan.reference_integrator.empty()) plan.reference_integrator = from_file.reference_integrator;
        if (plan.reference_step <= 0) plan.reference_step = from_file.reference_step;
        if (!plan.reference_rtol) plan.reference_rtol = from_file.reference_rtol;
        if (plan.reference_csv.empty()) plan.reference_csv = from_file.reference_csv;
        plan.sets.insert(plan.sets.begin(), from_file.sets.begin(), from_file.sets.end());
        if (plan.repeat == 1) plan.repeat = from_file.repeat;
      }
    }
    if (!reference_file.empty()) plan.reference_csv = io::readFile(reference_file);
  } catch (const std::exception& e) {
    issues.push_back({"", e.what()});
  }
  TradeoffReport report;
  const bool tty = !quiet && isatty(2);
  LoadedModel model;
  if (issues.empty()) {
    model = loadModel(text, io::directoryOf(file), {}, Compile::No);
    issues = model.issues;
  }
  if (issues.empty())
    runTradeoff(model.spec, io::directoryOf(file), plan, report, issues,
                        [&](int done, int total, const std::string& running) {
                          if (quiet) return;
                          std::fprintf(stderr, tty ? "\r  [%d/%d] %-70.70s" : "  [%d/%d] %s\n",
                                       done + 1, total, running.c_str());
                        },
                        nullptr, runner);
  if (tty) std::fprintf(stderr, "\r%80s\r", "");
  if (!issues.empty()) {
    // An invalid model or plan: exit 2; a reference that failed: exit 3. Nothing written.
    bool reference_failed = false;
    for (const auto& i : issues) {
      std::cerr << file << ": " << (i.path.empty() ? "" : i.path + ": ") << i.message << "\n";
      reference_failed = reference_failed || (i.path == "plan.reference" &&
                                              i.message.rfind("the reference run", 0) == 0);
    }
    std::cerr << "{\"status\":\"" << (reference_failed ? "failed" : "invalid") << "\"}" << std::endl;
    return reference_failed ? 3 : 2;
  }

  const std::string csv = server::tradeoffCsv(report);
  bool written = true;
  if (out.empty()) std::cout << csv << std::flush;
  else written = writeFile(out, csv) && written;
  if (!json_out.empty()) written = writeFile(json_out, server::tradeoffJson(report).dump(2) + "\n") && written;
  if (!svg_out.empty()) written = writeFile(svg_out, server::workPrecisionSvg(report)) && written;

  // The summary: a line per run, the warnings, the verdict; then the JSON line.
  int failed = 0;
  for (const auto& r : report.rows) failed += r.status != "ok";
  if (!quiet) {
    std::cerr << "reference: " << report.reference;
    if (report.reference_cpu_s > 0) std::cerr << " (" << io::formatNumber(report.reference_cpu_s) << " s CPU)";
    std::cerr << "\n";
    for (const auto& w : report.warnings) std::cerr << "warning: " << w << "\n";
    std::cerr << report.rows.size() << " runs, " << failed << " failed; within "
              << report.tolerance << ": " << report.verdict << "\n";
    for (double tol : {1e-2, 1e-3})
      if (tol != report.tolerance)
        std::cerr << "  within " << tol << ": " << verdictWithin(report, tol) << "\n";
  }
  nlohmann::ordered_json summary{{"status", report.cancelled ? "cancelled" : "ok"},
                                 {"runs", report.rows.size()},
                                 {"failed", failed},
                                 {"tolerance", report.tolerance},
                                 {"verdict", report.verdict}};
  if (report.cheapest >= 0) {
    const auto& c = report.rows[report.cheapest];
    summary["cheapest"] = {{"integrator", c.integrator}, {"step", c.step},
                           {"cpu_s", c.cpu_s},           {"error_rel", c.error_rel}};
  }
  std::cerr << summary.dump() << std::endl;
  return written ? 0 : 1;
}

}  // namespace flexmbd::cli
