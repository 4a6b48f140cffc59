#include "cli.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "access.h"
#include "bodies/modal/modal_body.h"
#include "io/csv.h"
#include "io/model_files.h"
#include "io/model_io.h"
#include "io/vtk_writer.h"
#include "model_loader.h"
#include "model_store.h"
#include "rest.h"
#include "results_store.h"
#include "simulation.h"
#include "slurm.h"
#include "spool.h"
#include "stream.h"
#include "util/stop.h"

namespace flexmbd::cli {

namespace {

struct Loaded {
  std::unique_ptr<Simulation> sim;
  spec::Model model;
  std::string problem;  // the first problem, when it did not load
};

// Reads, parses, overrides and compiles MODEL; prints every problem as "FILE: path: message".
bool load(const std::string& file, const std::vector<std::pair<std::string, std::string>>& sets,
          Loaded& out, const SizeLimits& limits = {}) {
  std::vector<spec::Issue> issues;
  std::string text;
  try {
    text = io::readFile(file);
  } catch (const std::exception& e) {
    issues.push_back({"", e.what()});
  }
  if (issues.empty()) {
    LoadedModel loaded = loadModel(text, io::directoryOf(file), sets, Compile::Yes, limits);
    issues = std::move(loaded.issues);
    out.model = std::move(loaded.spec);
    out.sim = std::move(loaded.sim);
  }
  for (const auto& i : issues)
    std::cerr << file << ": " << (i.path.empty() ? "" : i.path + ": ") << i.message << "\n";
  if (!issues.empty())
    out.problem = (issues.front().path.empty() ? "" : issues.front().path + ": ") + issues.front().message;
  return issues.empty();
}

std::string jsonString(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\', o += c;
    else if (c == '\n') o += "\\n";
    else if (static_cast<unsigned char>(c) < 0x20) o += ' ';
    else o += c;
  }
  return o + "\"";
}

std::string summary(const RunResult& r) {
  std::ostringstream s;
  const double rtf = r.cpu_s > 0 ? r.t / r.cpu_s : 0.0;
  s << "{\"status\":" << jsonString(r.status) << ",\"steps\":" << r.stats.steps
    << ",\"cpu_s\":" << io::formatNumber(r.cpu_s) << ",\"wall_s\":" << io::formatNumber(r.wall_s)
    << ",\"threads\":" << r.threads << ",\"t\":" << io::formatNumber(r.t)
    << ",\"rtf\":" << io::formatNumber(rtf) << ",\"step\":" << io::formatNumber(r.step)
    << ",\"rejected\":" << r.stats.rejected
    << ",\"newton_iterations\":" << r.stats.newton_iterations
    << ",\"factorizations\":" << r.stats.factorizations;
  if (!r.error.empty()) s << ",\"error\":" << jsonString(r.error);
  if (!r.warnings.empty()) {
    s << ",\"warnings\":[";
    for (size_t k = 0; k < r.warnings.size(); ++k) s << (k ? "," : "") << jsonString(r.warnings[k]);
    s << "]";
  }
  s << "}";
  return s.str();
}

// --vtk DIR: the ParaView series of a run (docs/paraview.md), one .vtu per row. A row that
// cannot be written stops the series (the run and its CSV go on) and is reported at the end.
class VtkOutput {
 public:
  // False (the message printed) when the model's scene or the folder cannot be made.
  bool open(const std::string& dir, const std::string& model_file, const spec::Model& model) {
    try {
      scene_ = std::make_unique<io::VtkScene>(model);
      writer_ = std::make_unique<io::VtkSeriesWriter>(
          *scene_, dir, io::vtkStem(std::filesystem::path(model_file).stem().string()));
    } catch (const std::exception& e) {
      std::cerr << "flexmbd run: --vtk " << dir << ": " << e.what() << "\n";
      return false;
    }
    return true;
  }
  // A row at time t (a static analysis: the load factor) of the state s.
  void row(double t, const State& s) {
    if (!writer_ || !error_.empty()) return;
    try {
      writer_->write(t, s.q, s.v);
    } catch (const std::exception& e) {
      error_ = e.what();
    }
  }
  // Writes the .pvd; false (the message printed) when a file could not be written.
  bool finish(bool quiet) {
    if (!writer_) return true;
    try {
      if (error_.empty()) writer_->finish();
    } catch (const std::exception& e) {
      error_ = e.what();
    }
    if (!error_.empty()) {
      std::cerr << "flexmbd run: --vtk: " << error_ << "\n";
      return false;
    }
    if (!quiet)
      std::cerr << writer_->rows() << " ParaView files (" << writer_->bytes() << " bytes) and "
                << writer_->pvdPath() << " written\n";
    return true;
  }

 private:
  std::unique_ptr<io::VtkScene> scene_;
  std::unique_ptr<io::VtkSeriesWriter> writer_;
  std::string error_;
};

}  // namespace

const std::string& optionValue(const std::vector<std::string>& args, size_t& i) {
  if (i + 1 >= args.size()) throw UsageError(args[i] + " needs a value");
  return args[++i];
}

std::pair<std::string, std::string> setOption(const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0) throw UsageError("--set needs PATH=VALUE");
  return {kv.substr(0, eq), kv.substr(eq + 1)};
}

// A number > 0 given to `option`; a usage error otherwise.
double positiveNumber(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(v > 0)) throw UsageError(option + " needs a number > 0");
  return v;
}

namespace {

// The options of `flexmbd run` (cli.h); throws UsageError.
struct RunOptions {
  std::string file, out, summary_file, vtk_dir;
  bool quiet = false;
  std::vector<std::pair<std::string, std::string>> sets;
  SizeLimits limits;  // the default; --max-model-gb accepts larger models
};

RunOptions runOptions(const std::vector<std::string>& args) {
  RunOptions o;
  o.limits.raise_with = "run --max-model-gb";
  auto value = [&](size_t& i) { return optionValue(args, i); };
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--out") o.out = value(i);
    else if (a == "--summary") o.summary_file = value(i);
    else if (a == "--vtk") o.vtk_dir = value(i);
    else if (a == "--quiet") o.quiet = true;
    else if (a == "--t-end") o.sets.emplace_back("solver.t_end", value(i));
    else if (a == "--integrator") o.sets.emplace_back("solver.integrator", value(i));
    else if (a == "--step") o.sets.emplace_back("solver.step", value(i));
    else if (a == "--rtol") o.sets.emplace_back("solver.rtol", value(i));
    else if (a == "--set") o.sets.push_back(setOption(value(i)));
    else if (a == "--max-model-gb") o.limits.max_bytes = 1e9 * positiveNumber(a, value(i));
    else if (!a.empty() && a[0] == '-') throw UsageError("unknown option " + a);
    else if (o.file.empty()) o.file = a;
    else throw UsageError("unexpected argument " + a);
  }
  if (o.file.empty()) throw UsageError("missing MODEL.json");
  return o;
}

}  // namespace

int run(const std::vector<std::string>& args) {
  const RunOptions o = runOptions(args);
  const std::string &file = o.file, &out = o.out, &summary_file = o.summary_file;
  const bool quiet = o.quiet;

  if (!summary_file.empty() && out.empty()) throw UsageError("--summary needs --out");
  Loaded m;
  if (!load(file, o.sets, m, o.limits)) {
    if (!summary_file.empty())
      server::writeThroughPart(summary_file, "{\"status\":\"invalid\",\"exit_code\":2,\"error\":" +
                                        jsonString(m.problem) + "}\n");
    return 2;
  }
  // The ParaView folder first: a bad one leaves every other output untouched.
  VtkOutput vtk;
  if (!o.vtk_dir.empty() && !vtk.open(o.vtk_dir, file, m.model)) return 1;

  // Output: the file named by --out, else standard output. With --summary, both files are
  // written through FILE.part and a rename, the summary last: a task killed half-way leaves
  // no file that looks complete (docs/slurm.md).
  const std::string csv_file = summary_file.empty() ? out : out + ".part";
  std::ofstream fout;
  if (!out.empty()) {
    fout.open(csv_file, std::ios::trunc);
    if (!fout) {
      std::cerr << "flexmbd run: cannot write " << out << "\n";
      return 1;
    }
  }
  std::ostream& os = out.empty() ? std::cout : fout;
  io::CsvWriter csv(os);
  csv.header(m.sim->columns());
  long rows = 0;
  const bool tty = !quiet && isatty(STDERR_FILENO);
  const auto wall0 = std::chrono::steady_clock::now();
  const double t_end = m.model.solver.t_end;
  double last_print = 0.0;
  auto progress = [&](double t, long steps) {
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (!tty || wall < 1.0 || wall - last_print < 0.25) return;
    last_print = wall;
    std::fprintf(stderr, "\r  t = %.6g / %.6g s (%3.0f%%), %ld steps, %.1f s", t, t_end,
                 100 * t / t_end, steps, wall);
  };
  const RunResult r = m.sim->run(
      [&](double t, const std::vector<double>& v) {
        csv.row(t, v.data(), v.size());
        vtk.row(t, m.sim->state());
        ++rows;
      },
      progress);
  csv.flush();  // the writer flushes rows in batches: all of them are in the file from here
  const bool vtk_ok = vtk.finish(quiet);
  if (tty) std::fprintf(stderr, "\r%70s\r", "");
  for (const auto& w : r.warnings)
    if (!quiet) std::cerr << "warning: " << w << "\n";
  if (r.status != "ok") std::cerr << "flexmbd run: simulation failed " << r.error << "\n";
  if (!quiet) std::cerr << rows << " rows written to " << (out.empty() ? "stdout" : out) << "\n";
  std::cerr << summary(r) << std::endl;
  const int code = r.status != "ok" ? 3 : vtk_ok ? 0 : 1;
  if (!summary_file.empty()) {
    fout.close();
    std::error_code ec;
    std::filesystem::rename(csv_file, out, ec);
    std::string line = summary(r);
    line.insert(line.size() - 1, ",\"exit_code\":" + std::to_string(code) + ",\"rows\":" +
                                     std::to_string(rows));
    if (ec || !fout || !server::writeThroughPart(summary_file, line + "\n")) {
      std::cerr << "flexmbd run: cannot write " << (ec ? out : summary_file) << "\n";
      return 1;
    }
  }
  return code;
}

int check(const std::vector<std::string>& args) {
  if (args.size() != 1) throw UsageError("check takes one MODEL.json");
  Loaded m;
  if (!load(args[0], {}, m)) return 2;
  const Model& sys = m.sim->compiledModel();
  std::cout << "model " << m.model.name << ": valid\n";
  std::cout << "bodies:\n";
  for (const auto& b : sys.bodies)
    if (b->size() > 0)
      std::cout << "  " << b->name() << ": " << b->formulation() << ", " << b->size()
                << " coordinates\n";
  std::cout << "joints:\n";
  for (const auto& c : sys.constraints)
    std::cout << "  " << c->name() << ": " << c->type() << ", " << c->rows() << " equations\n";
  std::cout << "coordinates: " << sys.n << ", constraint equations: "
            << sys.m << " (Euler parameter normalization included)\n";
  std::cout << "sensor columns: " << m.sim->columns().size() << "\n";
  return 0;
}

int modes(const std::vector<std::string>& args) {
  if (args.size() != 2) throw UsageError("modes takes MODEL.json BODY");
  Loaded m;
  if (!load(args[0], {}, m)) return 2;
  const int b = m.sim->compiledModel().bodyIndex(args[1]);
  if (b < 0) {
    std::cerr << args[0] << ": no body '" << args[1] << "'\n";
    return 2;
  }
  const Body& body = *m.sim->compiledModel().bodies[b];
  const auto* modal = dynamic_cast<const ModalBody*>(&body);
  if (!modal) {
    std::cerr << args[0] << ": body '" << args[1] << "' is " << body.formulation()
              << ", not modal: it has no modes\n";
    return 2;
  }
  // The kept frequencies (Hz), one per line, lowest first; how they were found on stderr.
  std::cerr << args[1] << ": " << modal->basis().description << "\n";
  for (int k = 0; k < modal->modes(); ++k)
    std::cout << io::formatNumber(modal->basis().frequencies_hz[k]) << "\n";
  return 0;
}

namespace {

std::atomic<bool> g_stop{false};     // a signal asked the server to stop
std::atomic<bool> g_stopped{false};  // it has stopped (serve is returning)
void onSignal(int) { g_stop = true; }

double nonNegative(const std::string& option, double v) {
  if (!(v >= 0) || !std::isfinite(v)) throw UsageError(option + " takes seconds >= 0 (0: no limit)");
  return v;
}

// How long a stop may take before the process exits anyway: a request deep in a computation
// that cannot be interrupted (a factorization) must not keep a stopping server alive. What a
// run had written stays (a results folder lists it as interrupted after a restart).
constexpr auto kStopDeadline = std::chrono::milliseconds(1500);

}  // namespace

int serve(const std::vector<std::string>& args) {
  server::ServerOptions o;
  server::SlurmOptions slurm;
  bool results_given = false, slurm_given = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (slurmOption(args, i, slurm, slurm_given)) continue;
    if (a == "--no-results") {
      o.results.clear();
      results_given = true;
      continue;
    }
    if (i + 1 >= args.size()) throw UsageError("missing value after " + a);
    const std::string& v = args[++i];
    try {
      if (a == "--port") o.port = std::stoi(v);
      else if (a == "--ws-port") o.ws_port = std::stoi(v);
      else if (a == "--bind") o.bind = v;
      else if (a == "--models") o.models = v;
      else if (a == "--web") o.web = v;
      else if (a == "--default-model") o.default_model = v;
      else if (a == "--workers") o.runs.workers = std::stoi(v);
      else if (a == "--max-queued") o.runs.max_queued = std::stoul(v);
      else if (a == "--max-clients") o.max_stream_clients = std::stoul(v);
      else if (a == "--max-model-gb") o.max_model_bytes = 1e9 * std::stod(v);
      else if (a == "--max-run-seconds") o.runs.max_run_wall_s = nonNegative(a, std::stod(v));
      else if (a == "--max-run-cpu-seconds") o.runs.max_run_cpu_s = nonNegative(a, std::stod(v));
      else if (a == "--token") o.token = v.empty() ? throw std::invalid_argument(a) : v;
      else if (a == "--max-requests-per-client") o.max_requests_per_client = std::stoul(v);
      else if (a == "--results") o.results = v, results_given = true;
      else if (a == "--results-quota-mb") o.results_quota_bytes = std::stoull(v) << 20;
      else if (a == "--executor") o.executor = v == "local" || v == "slurm" ? v : throw std::invalid_argument(a);
      else throw UsageError("unknown option " + a);
    } catch (const std::logic_error&) {
      throw UsageError("bad value '" + v + "' for " + a);
    }
  }
  if (o.max_requests_per_client < 1 || o.max_requests_per_client > server::kMaxRequestsPerClientLimit)
    throw UsageError("--max-requests-per-client needs 1 to " +
                     std::to_string(server::kMaxRequestsPerClientLimit));
  // Beyond loopback every request needs a token: the one given, else a new one.
  const bool generated = o.token.empty() && !server::isLoopback(o.bind);
  try {
    if (generated) o.token = server::generateToken();
  } catch (const std::exception& e) {
    std::cerr << "flexmbd serve: " << e.what() << "\n";
    return 3;
  }
  std::unique_ptr<server::ModelStore> store;
  try {
    store = std::make_unique<server::ModelStore>(o.models);
  } catch (const std::exception& e) {
    std::cerr << "flexmbd serve: " << e.what() << "\n";
    return 2;
  }
  // The model the page opens first: --default-model, else the seed's modal beam when the
  // folder has it, else the first model.
  if (o.default_model.empty()) {
    const auto names = store->list();
    if (std::find(names.begin(), names.end(), "seed-modal-beam") != names.end())
      o.default_model = "seed-modal-beam";
    else if (!names.empty())
      o.default_model = names.front();
  } else if (std::string why; !server::validModelName(o.default_model, why) ||
                                !store->read(o.default_model)) {
    std::cerr << "flexmbd serve: no model '" << o.default_model << "' in " << o.models << "\n";
    return 2;
  }
  // Results: --results DIR, else a `results` folder next to the models folder.
  if (!results_given)
    o.results = (std::filesystem::path(o.models) / ".." / "results").lexically_normal().string();
  std::shared_ptr<server::ResultsStore> results;
  try {
    results = server::ResultsStore::open(o.results, o.results_quota_bytes);
  } catch (const std::exception& e) {
    std::cerr << "flexmbd serve: " << e.what() << "\n";
    return 2;
  }
  server::RunManager runs(o.runs, results);
  // Slurm: --executor slurm makes it the default of batches and trade-offs; --spool alone
  // lets requests ask for it. The spool's unfinished batches are taken up.
  if (o.executor == "slurm" && slurm.spool.empty()) throw UsageError("--executor slurm needs --spool DIR");
  if (o.executor == "slurm" || slurm_given) {
    if (slurm.spool.empty()) throw UsageError("Slurm options need --spool DIR");
    try {
      runs.useSlurm(std::make_shared<server::SlurmExecutor>(slurm));
    } catch (const std::exception& e) {
      std::cerr << "flexmbd serve: " << e.what() << "\n";
      return 2;
    }
  }
  server::StreamOptions so;
  so.bind = o.bind;
  so.port = o.ws_port;
  so.max_clients = o.max_stream_clients;
  so.token = o.token;
  // ?model=NAME: a run of the stored model, for viewing.
  server::StreamServer stream(so, runs, server::StreamServer::storedModels(*store, runs));
  const int ws_port = stream.bind();
  if (ws_port < 0) {
    std::cerr << "flexmbd serve: cannot listen on " << o.bind << ":" << o.ws_port
              << " (WebSocket)\n";
    return 3;
  }
  o.ws_port = ws_port;  // the page asks /api/config for it
  server::RestServer rest(o, runs);
  const int port = rest.bind();
  if (port < 0) {
    std::cerr << "flexmbd serve: cannot listen on " << o.bind << ":" << o.port << "\n";
    return 3;
  }
  std::cout << "flexmbd serve: http://" << o.bind << ":" << port << "/ (default model: "
            << (o.default_model.empty() ? "none" : o.default_model) << ", models: " << o.models
            << ", results: " << (o.results.empty() ? "in memory only" : o.results)
            << ", stream: ws://" << o.bind << ":" << ws_port << "/stream, " << runs.workers()
            << " workers" << (runs.slurm() ? ", batches on Slurm by " + o.executor + " default, spool: " + runs.slurm()->spool().dir() : std::string())
            << ")" << std::endl;
  if (generated)
    std::cerr << "flexmbd serve: " << o.bind << " is not loopback: every request needs the access "
              << "token; open " << server::pageUrl(o.bind, port, o.token) << std::endl;
  else if (!o.token.empty())
    std::cerr << "flexmbd serve: every request needs the access token given by --token" << std::endl;
  // SIGINT/SIGTERM stop the server from a watcher thread (not from the signal handler):
  // runs are cancelled, streams closed, then the HTTP server stops.
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::thread ws_thread([&] { stream.serve(); });
  std::thread watcher([&] {
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    // Every compile, mode computation and solve of every request and run sees the stop at
    // its next check (util/stop.h); a deadline covers the rest.
    requestShutdown();
    std::thread([] {
      const auto until = std::chrono::steady_clock::now() + kStopDeadline;
      while (!g_stopped && std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (g_stopped) return;
      std::cerr << "flexmbd serve: a request did not stop in time; exiting" << std::endl;
      std::_Exit(0);
    }).detach();
    runs.shutdown();
    stream.stop();
    rest.stop();
  });
  rest.serve();
  g_stop = true;
  watcher.join();
  ws_thread.join();
  g_stopped = true;
  return 0;
}

}  // namespace flexmbd::cli

