// flexmbd batch PLAN.json: the plan POST /api/batch takes, run to its end on this machine's
// threads or as one Slurm job array, and the table GET /api/batch/{id} returns (docs/slurm.md).
#include "batch.h"
#include "cli.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <thread>

#include "io/model_files.h"
#include "model_store.h"
#include "slurm.h"

namespace flexmbd::cli {

namespace {

std::atomic<bool> g_interrupted{false};
void onInterrupt(int) { g_interrupted = true; }

int intOption(const std::string& option, const std::string& v, int least) {
  std::size_t used = 0;
  int n = 0;
  try {
    n = std::stoi(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || n < least)
    throw UsageError(option + " needs a whole number >= " + std::to_string(least));
  return n;
}

}  // namespace

bool slurmOption(const std::vector<std::string>& args, size_t& i, server::SlurmOptions& o,
                 bool& given) {
  const std::string& a = args[i];
  if (a != "--spool" && a != "--slurm-binary" && a != "--partition" && a != "--account" &&
      a != "--time-limit" && a != "--throttle" && a != "--sbatch-arg" && a != "--retries" &&
      a != "--spool-quota-mb" && a != "--poll-seconds")
    return false;
  const std::string& v = optionValue(args, i);
  given = true;
  if (a == "--spool") o.spool = v;
  else if (a == "--slurm-binary") o.binary = v;
  else if (a == "--partition") o.partition = v;
  else if (a == "--account") o.account = v;
  else if (a == "--time-limit") o.time_limit = v;
  else if (a == "--throttle") o.throttle = intOption(a, v, 1);
  else if (a == "--sbatch-arg") o.sbatch_args.push_back(v);
  else if (a == "--retries") o.retries = intOption(a, v, 0);
  else if (a == "--spool-quota-mb") o.spool_quota_bytes = std::uint64_t(intOption(a, v, 1)) << 20;
  else if (a == "--poll-seconds") {
    try {
      o.poll_s = std::stod(v);
    } catch (const std::exception&) {
      o.poll_s = 0;
    }
    if (!(o.poll_s > 0) || o.poll_s > 60) throw UsageError("--poll-seconds needs a number in (0, 60]");
  }
  return true;
}

int batch(const std::vector<std::string>& args) {
  std::string plan_file, executor = "local", models = "models", out, json_out;
  server::SlurmOptions slurm;
  bool slurm_given = false, quiet = false;
  server::RunLimits limits;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (slurmOption(args, i, slurm, slurm_given)) continue;
    if (a == "--executor") executor = optionValue(args, i);
    else if (a == "--models") models = optionValue(args, i);
    else if (a == "--out") out = optionValue(args, i);
    else if (a == "--json") json_out = optionValue(args, i);
    else if (a == "--workers") limits.workers = intOption(a, optionValue(args, i), 1);
    else if (a == "--quiet") quiet = true;
    else if (!a.empty() && a[0] == '-') throw UsageError("unknown option " + a);
    else if (plan_file.empty()) plan_file = a;
    else throw UsageError("unexpected argument " + a);
  }
  if (plan_file.empty()) throw UsageError("missing PLAN.json");
  if (executor != "local" && executor != "slurm") throw UsageError("--executor takes local or slurm");
  if (executor == "slurm" && slurm.spool.empty()) throw UsageError("--executor slurm needs --spool DIR");

  nlohmann::ordered_json plan;
  try {
    plan = nlohmann::ordered_json::parse(io::readFile(plan_file));
  } catch (const std::exception& e) {
    std::cerr << plan_file << ": " << e.what() << "\n";
    return 2;
  }
  // A plan that names its executor asks for it; --executor is the default.
  std::unique_ptr<server::ModelStore> store;
  server::RunManager runs(limits);
  try {
    store = std::make_unique<server::ModelStore>(models);
    if (executor == "slurm" || slurm_given || (plan.is_object() && plan.value("executor", "") == "slurm")) {
      if (slurm.spool.empty()) throw std::runtime_error("a plan for slurm needs --spool DIR");
      runs.useSlurm(std::make_shared<server::SlurmExecutor>(slurm));
    }
  } catch (const std::exception& e) {
    std::cerr << "flexmbd batch: " << e.what() << "\n";
    return 2;
  }
  server::Batch b;
  server::RequestProblem problem;
  if (!server::prepareBatch(plan, *store, runs, SizeLimits{}, executor, b, problem)) {
    if (problem.errors.is_array())
      for (const auto& e : problem.errors)
        std::cerr << plan_file << ": run " << e["run"].get<int>() << ": " << e["path"].get<std::string>()
                  << ": " << e["message"].get<std::string>() << "\n";
    else
      std::cerr << plan_file << ": " << problem.message << "\n";
    return 2;
  }
  std::shared_ptr<server::Batch> batch;
  try {
    batch = runs.submitBatch(std::move(b));
  } catch (const std::exception& e) {
    std::cerr << "flexmbd batch: " << e.what() << "\n";
    return 3;
  }
  // Until every run has ended; Ctrl-C cancels what has not (scancel on Slurm).
  std::signal(SIGINT, onInterrupt);
  std::signal(SIGTERM, onInterrupt);
  const bool tty = !quiet && isatty(STDERR_FILENO);
  bool cancelled = false;
  while (batch->finished() < batch->runs.size()) {
    if (g_interrupted && !cancelled) {
      for (const auto& r : batch->runs) r->cancel();
      cancelled = true;
    }
    if (tty)
      std::fprintf(stderr, "\r  %zu of %zu runs ended", batch->finished(), batch->runs.size());
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (tty) std::fprintf(stderr, "\r%40s\r", "");
  const std::string table = server::batchCsv(*batch);
  const auto write = [](const std::string& file, const std::string& text) {
    std::ofstream f(file, std::ios::trunc);
    return static_cast<bool>(f << text);
  };
  if (out.empty()) std::cout << table;
  else if (!write(out, table)) {
    std::cerr << "flexmbd batch: cannot write " << out << "\n";
    return 1;
  }
  if (!json_out.empty() && !write(json_out, server::batchJson(*batch).dump(2) + "\n")) {
    std::cerr << "flexmbd batch: cannot write " << json_out << "\n";
    return 1;
  }
  std::size_t failed = 0;
  for (const auto& r : batch->runs) {
    if (r->state() == server::JobStatus::done) continue;
    ++failed;
    const server::RunStatus st = r->status();
    std::cerr << st.id << ": " << server::toString(st.status) << (st.error.empty() ? "" : ": " + st.error) << "\n";
  }
  if (!quiet)
    std::cerr << batch->runs.size() - failed << " of " << batch->runs.size() << " runs done ("
              << batch->executor << ")\n";
  return failed == 0 ? 0 : 3;
}

}  // namespace flexmbd::cli
