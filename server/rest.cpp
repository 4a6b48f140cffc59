// Core headers (Eigen) come before httplib: glibc's <resolv.h> defines _res (DEVELOPERS.md).
#include "io/csv.h"
#include "io/model_io.h"
#include "io/model_schema.h"
#include "io/tradeoff_plan_io.h"
#include "io/vtk_writer.h"
#include "model_loader.h"
#include "simulation.h"
#include "tradeoff_jobs.h"
#include "batch.h"
#include "rest.h"
#include "vtk_archive.h"

#include <httplib.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "access.h"
#include "model_store.h"
#include "openapi_document.h"

namespace flexmbd::server {

using json = nlohmann::ordered_json;

namespace {

// Bytes that are not UTF-8 (quoted from a client's bad input in an error message) are
// written as U+FFFD: the answer stays well-formed JSON instead of throwing.
void reply(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
}

void error(httplib::Response& res, int status, const std::string& message) {
  reply(res, status, json{{"error", message}});
}

// Every problem of a model text (parse, referenced files, compile), with its JSON path.
std::vector<spec::Issue> validate(const std::string& text, const std::string& models_dir,
                                  const SizeLimits& limits) {
  return loadModel(text, models_dir, {}, Compile::Yes, limits).issues;
}

// {"name", "description", "bodies"} of a stored model; a file that is not JSON gets an
// "error" instead.
json summary(const std::string& name, const std::string& text) {
  json item{{"name", name}};
  try {
    const json m = json::parse(text);
    item["description"] = m.value("description", "");
    json bodies = json::array();
    if (m.contains("bodies") && m["bodies"].is_array())
      for (const auto& b : m["bodies"])
        if (b.is_object() && b.contains("name") && b["name"].is_string()) bodies.push_back(b["name"]);
    item["bodies"] = bodies;
  } catch (const std::exception& e) {
    item["description"] = "";
    item["bodies"] = json::array();
    item["error"] = std::string("not valid JSON: ") + e.what();
  }
  return item;
}

json issuesJson(const std::vector<spec::Issue>& issues) {
  json errors = json::array();
  for (const auto& i : issues) errors.push_back({{"path", i.path}, {"message", i.message}});
  return errors;
}

// A number for JSON: non-finite values are null.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json statusJson(const RunStatus& s) {
  json j{{"id", s.id},
         {"model", s.model},
         {"status", toString(s.status)},
         {"t", s.t},
         {"t_end", s.t_end},
         {"progress", s.t_end > 0 ? std::min(1.0, s.t / s.t_end) : 0.0},
         {"steps", s.steps},
         {"cpu_s", s.cpu_s},
         {"error", s.error.empty() ? json(nullptr) : json(s.error)},
         {"warnings", s.warnings},
         {"rows", s.rows},
         {"frames", s.frames},
         {"frames_truncated", s.frames_truncated},
         {"newton_iterations", s.newton_iterations},
         {"factorizations", s.factorizations},
         {"rejected", s.rejected},
         {"stream", "/stream?run=" + s.id}};
  return j;
}

// A request's body as a JSON object; false (and a 400) otherwise.
bool bodyObject(const httplib::Request& req, httplib::Response& res, json& body) {
  try {
    body = json::parse(req.body);
  } catch (const std::exception& e) {
    error(res, 400, std::string("the request body is not valid JSON: ") + e.what());
    return false;
  }
  if (!body.is_object()) {
    error(res, 400, "the request body must be a JSON object");
    return false;
  }
  return true;
}

bool wantsCsv(const httplib::Request& req) {
  if (req.has_param("format")) return req.get_param_value("format") == "csv";
  return req.get_header_value("Accept").find("text/csv") != std::string::npos;
}

}  // namespace

struct RestServer::Impl {
  ServerOptions options;
  ModelStore store;
  RunManager& runs;
  TradeoffJobs tradeoffs;
  httplib::Server http;
  std::shared_ptr<ClientLimiter> limiter;
  Impl(const ServerOptions& o, RunManager& r)
      : options(o), store(o.models), runs(r), tradeoffs(4, 16, r.results(), r.slurm()),
        limiter(std::make_shared<ClientLimiter>(o.max_requests_per_client)) {}
  // The size check's limits: the server's, raised by its option.
  SizeLimits sizeLimits() const { return {options.max_model_bytes, "serve --max-model-gb"}; }
  void routes();
  void access();
  void responseLog();
  void runRoutes();
  void batchRoutes();
  void tradeoffRoutes();
  // The model text of a run request ({"model": name or object, "set": {...}}) and its
  // overrides; false with the reply set when the request cannot run.
  bool modelText(const json& body, std::string& text, std::string& name, io::Overrides& sets,
                 httplib::Response& res);
  // Loads (with its overrides) and compiles one run; issues when the model is invalid.
  std::shared_ptr<Run> prepare(const std::string& text, const std::string& name,
                               const io::Overrides& sets, std::vector<spec::Issue>& issues) {
    return runs.prepare(loadModel(text, options.models, sets, Compile::Yes, sizeLimits()), name, issues);
  }
  bool enqueue(const std::vector<std::shared_ptr<Run>>& list, httplib::Response& res) {
    try {
      runs.enqueue(list);
      return true;
    } catch (const RunRefused& e) {
      if (e.httpStatus() == 429) res.set_header("Retry-After", "1");
      error(res, e.httpStatus(), e.what());
      return false;
    }
  }
  // The {name} of the request; false (and a 400) when it is not a valid model name.
  bool modelName(const httplib::Request& req, httplib::Response& res, std::string& name) {
    name = req.matches[1];
    std::string why;
    if (validModelName(name, why)) return true;
    error(res, 400, "invalid model name '" + name + "': " + why);
    return false;
  }
};

void RestServer::Impl::routes() {
  http.set_payload_max_length(options.max_body);
  // A browser keeps up to 6 idle keep-alive connections per host, and each holds one of
  // httplib's threads until it times out: with the default 8 threads a page's polls waited
  // seconds behind them. More threads, and idle connections released after 2 s. One client
  // holds at most max_requests_per_client of them with requests (access.h: at most half).
  http.new_task_queue = [] { return new httplib::ThreadPool(32); };
  http.set_keep_alive_timeout(2);
  access();
  runRoutes();
  batchRoutes();
  tradeoffRoutes();
  http.Get("/api/schema", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(io::modelSchema(), "application/json");
  });
  http.Get("/api/openapi.json", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(openApiDocument(), "application/json");
  });
  responseLog();
  http.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "internal error";
    int status = 500;
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const Stopped& e) {  // util/stop.h: a compile or solve stopped by the shutdown
      status = 503;
      what = e.what();
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    error(res, status, what);
  });
  http.Get("/api/config", [this](const httplib::Request&, httplib::Response& res) {
    reply(res, 200, json{{"ws_port", options.ws_port},
                         {"default_model", options.default_model},
                         {"workers", runs.workers()},
                         {"max_queued", runs.limits().max_queued},
                         {"max_stream_clients", options.max_stream_clients},
                         {"executors", runs.hasExecutor("slurm") ? json::array({"local", "slurm"}) : json::array({"local"})},
                         {"executor", options.executor}});
  });
  http.Get("/api/models", [this](const httplib::Request&, httplib::Response& res) {
    json list = json::array();
    for (const std::string& name : store.list())
      if (const auto text = store.read(name)) list.push_back(summary(name, *text));
    reply(res, 200, list);
  });
  http.Get(R"(/api/models/([^/]*))", [this](const httplib::Request& req, httplib::Response& res) {
    std::string name;
    if (!modelName(req, res, name)) return;
    const auto text = store.read(name);
    if (!text) return error(res, 404, "no model '" + name + "'");
    res.set_content(*text, "application/json");
  });
  http.Put(R"(/api/models/([^/]*))", [this](const httplib::Request& req, httplib::Response& res) {
    std::string name;
    if (!modelName(req, res, name)) return;
    // Validated first: with any problem the stored file is left as it is.
    const std::vector<spec::Issue> issues = validate(req.body, options.models, sizeLimits());
    if (!issues.empty()) {
      json errors = json::array();
      for (const auto& i : issues) errors.push_back({{"path", i.path}, {"message", i.message}});
      return reply(res, 400, json{{"errors", errors}});
    }
    const bool existed = store.read(name).has_value();
    store.write(name, req.body);
    reply(res, existed ? 200 : 201, json{{"name", name}});
  });
  http.Delete(R"(/api/models/([^/]*))", [this](const httplib::Request& req, httplib::Response& res) {
    std::string name;
    if (!modelName(req, res, name)) return;
    if (!store.remove(name)) return error(res, 404, "no model '" + name + "'");
    res.status = 204;
  });
  // Anything else under /api is unknown (also names with a '/', such as "../x"); the rest is
  // the web page.
  const auto unknown = [](const httplib::Request& req, httplib::Response& res) {
    error(res, 404, "no such endpoint: " + req.method + " " + req.path);
  };
  http.Get(R"(/api/.*)", unknown);
  http.Put(R"(/api/.*)", unknown);
  http.Post(R"(/api/.*)", unknown);
  http.Delete(R"(/api/.*)", unknown);
  http.set_mount_point("/", options.web);
}

namespace {
// The counted request of this thread: httplib handles a request on one thread, from the
// pre-routing handler to the post-routing one (which it calls for every routed request,
// errors and exceptions included). Should it ever not, the next request on the thread
// releases the stale one.
thread_local std::optional<ClientSlot> t_slot;
}  // namespace

// With FLEXMBD_API_LOG=DIR in the environment, every /api/ response is appended to
// DIR/responses-PID-N.jsonl as {"method", "path", "status", "content_type", "body"} (the body
// when it is JSON and below 1 MB): the server tests' traffic, which tests/web/openapi.test.mjs
// checks against server/openapi.json. Off (and free) without the variable.
void RestServer::Impl::responseLog() {
  const char* dir = std::getenv("FLEXMBD_API_LOG");
  if (!dir || !*dir) return;
  static std::atomic<int> servers{0};
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::string path = std::string(dir) + "/responses-" + std::to_string(::getpid()) + "-" +
                           std::to_string(servers++) + ".jsonl";
  auto file = std::make_shared<std::ofstream>(path, std::ios::app);
  auto mutex = std::make_shared<std::mutex>();
  if (!*file) return;
  http.set_logger([file, mutex](const httplib::Request& req, const httplib::Response& res) {
    if (req.path.rfind("/api/", 0) != 0) return;
    const std::string type = res.get_header_value("Content-Type");
    json line{{"method", req.method}, {"path", req.path}, {"status", res.status},
              {"content_type", type}};
    if (type.rfind("application/json", 0) == 0 && res.body.size() < (1u << 20)) {
      json body = json::parse(res.body, nullptr, false);
      if (!body.is_discarded()) line["body"] = std::move(body);
    }
    std::lock_guard<std::mutex> lock(*mutex);
    *file << line.dump() << "\n" << std::flush;
  });
}

// Before any route (and before the body is read): the token on /api/ (401), then the
// client's requests in flight (429). A refused request's body is never read: the answer asks
// the client to close the connection.
void RestServer::Impl::access() {
  http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    t_slot.reset();
    if (!options.token.empty() && req.path.rfind("/api/", 0) == 0) {
      std::string given = bearerToken(req.get_header_value("Authorization"));
      if (given.empty()) given = req.get_param_value("token");
      if (!sameToken(given, options.token)) {
        error(res, 401, "this server needs its access token: header 'Authorization: Bearer "
                        "TOKEN' or ?token=TOKEN (printed by flexmbd serve at start)");
        res.set_header("WWW-Authenticate", "Bearer");
        res.set_header("Connection", "close");
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    if (!limiter->acquire(req.remote_addr)) {
      error(res, 429, "too many requests in flight from " + req.remote_addr + " (limit " +
                          std::to_string(limiter->limit()) + "): retry later");
      res.set_header("Retry-After", "1");
      res.set_header("Connection", "close");
      return httplib::Server::HandlerResponse::Handled;
    }
    t_slot.emplace(limiter, req.remote_addr);
    return httplib::Server::HandlerResponse::Unhandled;
  });
  http.set_post_routing_handler([](const httplib::Request&, httplib::Response&) { t_slot.reset(); });
  // httplib's own refusals come without a body (413, 414, a request it cannot parse, a
  // missing static file): they get a JSON message too.
  http.set_error_handler(httplib::Server::HandlerWithResponse(
      [this](const httplib::Request&, httplib::Response& res) {
        if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
        const int s = res.status;
        error(res, s, s == 413   ? "the request body is larger than this server accepts (" +
                                       std::to_string(options.max_body) + " bytes)"
                      : s == 414 ? "the request line is too long"
                      : s == 404 ? "not found"
                      : s == 400 ? "bad request: not HTTP this server can read"
                                 : "HTTP status " + std::to_string(s));
        return httplib::Server::HandlerResponse::Handled;
      }));
}

bool RestServer::Impl::modelText(const json& body, std::string& text, std::string& name,
                                 io::Overrides& sets, httplib::Response& res) {
  ModelRequest m;
  RequestProblem problem;
  if (!modelOfRequest(body, store, m, problem)) {
    error(res, problem.status, problem.message);
    return false;
  }
  text = std::move(m.text);
  name = std::move(m.name);
  sets = std::move(m.sets);
  return true;
}

void RestServer::Impl::runRoutes() {
  http.Get("/api/runs", [this](const httplib::Request&, httplib::Response& res) {
    json list = json::array();
    for (const auto& r : runs.list()) {
      const RunStatus s = r->status();
      list.push_back({{"id", s.id}, {"model", s.model}, {"status", toString(s.status)}, {"t", s.t},
                      {"t_end", s.t_end}, {"cpu_s", s.cpu_s}});
    }
    reply(res, 200, list);
  });
  http.Post("/api/runs", [this](const httplib::Request& req, httplib::Response& res) {
    json body;
    if (!bodyObject(req, res, body)) return;
    for (auto it = body.begin(); it != body.end(); ++it)
      if (it.key() != "model" && it.key() != "set")
        return error(res, 400, it.key() + ": unknown key (a run takes model and set)");
    std::string text, name;
    io::Overrides sets;
    if (!modelText(body, text, name, sets, res)) return;
    std::vector<spec::Issue> issues;
    const auto run = prepare(text, name, sets, issues);
    if (!run) return reply(res, 400, json{{"errors", issuesJson(issues)}});
    if (!enqueue({run}, res)) return;
    reply(res, 202, statusJson(run->status()));
  });
  http.Get(R"(/api/runs/([^/]+))", [this](const httplib::Request& req, httplib::Response& res) {
    const auto run = runs.find(req.matches[1]);
    if (!run) return error(res, 404, "no run '" + std::string(req.matches[1]) + "'");
    reply(res, 200, statusJson(run->status()));
  });
  http.Delete(R"(/api/runs/([^/]+))", [this](const httplib::Request& req, httplib::Response& res) {
    const auto run = runs.find(req.matches[1]);
    if (!run) return error(res, 404, "no run '" + std::string(req.matches[1]) + "'");
    // Idempotent: a run that has already ended stays as it is, and says so.
    const bool requested = run->cancel();
    json st = statusJson(run->status());
    st["cancel"] = requested ? "requested" : "the run had already ended";
    reply(res, 200, st);
  });
  http.Get(R"(/api/runs/([^/]+)/result)", [this](const httplib::Request& req,
                                                 httplib::Response& res) {
    const auto run = runs.find(req.matches[1]);
    if (!run) return error(res, 404, "no run '" + std::string(req.matches[1]) + "'");
    std::vector<std::string> columns;
    std::vector<double> rows;
    run->results(columns, rows);
    const std::size_t w = columns.size() + 1;
    const RunStatus st = run->status();
    res.set_header("X-Run-Status", toString(st.status));
    if (wantsCsv(req)) {
      std::ostringstream out;
      io::CsvWriter csv(out);
      csv.header(columns);
      for (std::size_t i = 0; i + w <= rows.size(); i += w) csv.row(rows[i], &rows[i + 1], w - 1);
      res.set_content(out.str(), "text/csv");
      return;
    }
    // JSON columns: {"id", "status", "error", "columns": [names], "t": [...], "tip.z": [...]}
    // (sensor columns always hold a '.', so they never meet the other keys).
    std::vector<std::string> names{"t"};
    names.insert(names.end(), columns.begin(), columns.end());
    json out{{"id", st.id},
             {"status", toString(st.status)},
             {"error", st.error.empty() ? json(nullptr) : json(st.error)},
             {"columns", names}};
    for (std::size_t c = 0; c < w; ++c) {
      json col = json::array();
      for (std::size_t i = c; i < rows.size(); i += w) col.push_back(number(rows[i]));
      out[names[c]] = std::move(col);
    }
    reply(res, 200, out);
  });
  // The ParaView files of a finished run: a tar of NAME.pvd and its .vtu files, made one file
  // at a time as it is sent (vtk_archive.h).
  http.Get(R"(/api/runs/([^/]+)/vtk)", [this](const httplib::Request& req, httplib::Response& res) {
    const auto run = runs.find(req.matches[1]);
    if (!run) return error(res, 404, "no run '" + std::string(req.matches[1]) + "'");
    std::shared_ptr<const spec::Model> spec;
    std::vector<Frame> frames;
    std::string why;
    if (!run->paraviewInput(spec, frames, why)) return error(res, 409, why);
    const std::string stem = io::vtkStem(run->model().empty() ? spec->name : run->model());
    auto archive = std::make_shared<VtkArchive>(*spec, std::move(frames), stem);
    res.set_header("Content-Disposition",
                   "attachment; filename=\"" + stem + "-" + run->id() + "-vtk.tar\"");
    res.set_chunked_content_provider("application/x-tar", [archive](size_t, httplib::DataSink& sink) {
      std::string piece;
      try {
        if (!archive->next(piece)) {
          sink.done();
          return true;
        }
      } catch (const std::exception&) {
        return false;  // the connection is closed: the client sees a short archive
      }
      return sink.write(piece.data(), piece.size());
    });
  });
}

void RestServer::Impl::batchRoutes() {
  http.Post("/api/batch", [this](const httplib::Request& req, httplib::Response& res) {
    json body;
    if (!bodyObject(req, res, body)) return;
    Batch batch;
    RequestProblem problem;
    if (!prepareBatch(body, store, runs, sizeLimits(), options.executor, batch, problem)) {
      if (!problem.errors.is_null()) return reply(res, problem.status, json{{"errors", problem.errors}});
      return error(res, problem.status, problem.message);
    }
    std::shared_ptr<Batch> b;
    try {
      b = runs.submitBatch(std::move(batch));
    } catch (const RunRefused& e) {
      if (e.httpStatus() == 429) res.set_header("Retry-After", "1");
      return error(res, e.httpStatus(), e.what());
    }
    json ids = json::array();
    for (const auto& r : b->runs) ids.push_back(r->id());
    reply(res, 202, json{{"id", b->id}, {"runs", ids}, {"executor", b->executor}});
  });
  http.Get(R"(/api/batch/([^/]+))", [this](const httplib::Request& req, httplib::Response& res) {
    const auto b = runs.findBatch(req.matches[1]);
    if (!b) return error(res, 404, "no batch '" + std::string(req.matches[1]) + "'");
    if (wantsCsv(req)) return res.set_content(batchCsv(*b), "text/csv");
    reply(res, 200, batchJson(*b));
  });
  // Cancels every run of the batch that has not ended (on Slurm: scancel of its tasks).
  http.Delete(R"(/api/batch/([^/]+))", [this](const httplib::Request& req, httplib::Response& res) {
    const auto b = runs.findBatch(req.matches[1]);
    if (!b) return error(res, 404, "no batch '" + std::string(req.matches[1]) + "'");
    std::size_t requested = 0;
    for (const auto& r : b->runs) requested += r->cancel() ? 1 : 0;
    reply(res, 200, json{{"id", b->id}, {"cancel", requested > 0 ? "requested" : "every run had already ended"},
                         {"runs", requested}});
  });
}

void RestServer::Impl::tradeoffRoutes() {
  // POST /api/tradeoff: {"model", "set", and the plan: integrators, steps, rtols,
  // formulations, sensors, tolerance, reference, repeat}. Validated and compiled here (400
  // with every problem); run later, one trade-off at a time.
  http.Post("/api/tradeoff", [this](const httplib::Request& req, httplib::Response& res) {
    json body;
    if (!bodyObject(req, res, body)) return;
    std::string text, name;
    io::Overrides sets;
    if (!modelText(body, text, name, sets, res)) return;
    // Where it runs: the request's "executor", else the server's default.
    std::string executor = options.executor;
    if (body.contains("executor")) {
      if (!body["executor"].is_string() || (body["executor"] != "local" && body["executor"] != "slurm"))
        return error(res, 400, "executor: must be \"local\" or \"slurm\"");
      executor = body["executor"].get<std::string>();
      body.erase("executor");
    }
    if (executor == "slurm" && !tradeoffs.hasSlurm())
      return error(res, 400, "executor: this server has no slurm executor (flexmbd serve --executor slurm --spool DIR)");
    TradeoffPlan plan;
    std::vector<spec::Issue> issues;
    std::shared_ptr<PreparedTradeoff> prepared;
    if (io::readTradeoffPlan(body.dump(), plan, issues)) {
      plan.sets = sets;  // the request's "set", applied to every run
      const LoadedModel model = loadModel(text, options.models, {}, Compile::No, sizeLimits());
      issues = model.issues;
      if (model.ok()) prepared = prepareTradeoff(model.spec, options.models, plan, issues);
    }
    if (!prepared) return reply(res, 400, json{{"errors", issuesJson(issues)}});
    const int total = tradeoffRuns(*prepared);
    std::string id;
    try {
      id = tradeoffs.submit(std::move(prepared), name, executor);
    } catch (const JobRefused& e) {
      if (e.httpStatus() != 429) return error(res, e.httpStatus(), e.what());
      res.set_header("Retry-After", "5");
      return error(res, 429, "trade-offs run one at a time and the queue is full: retry later");
    }
    reply(res, 202, json{{"id", id}, {"runs", total}, {"executor", executor}});
  });
  // GET /api/tradeoff/{id}: status and progress; the report once done (?format=csv: the table).
  http.Get(R"(/api/tradeoff/([^/]+))", [this](const httplib::Request& req, httplib::Response& res) {
    TradeoffSnapshot s;
    if (!tradeoffs.snapshot(req.matches[1], s))
      return error(res, 404, "no trade-off '" + std::string(req.matches[1]) + "'");
    if (wantsCsv(req)) {
      if (!s.outputs)
        return error(res, 409, "trade-off " + s.id + " is " + toString(s.status) + ": no table yet");
      res.set_content(s.outputs->csv, "text/csv");
      return;
    }
    json out{{"id", s.id}, {"model", s.model}, {"status", toString(s.status)}, {"done", s.done},
             {"total", s.total}, {"running", s.running}};
    if (!s.errors.empty()) out["errors"] = issuesJson(s.errors);
    if (s.outputs) out["report"] = s.outputs->report;
    reply(res, 200, out);
  });
  // GET /api/tradeoff/{id}/plot.svg: the work-precision plot.
  http.Get(R"(/api/tradeoff/([^/]+)/plot\.svg)", [this](const httplib::Request& req, httplib::Response& res) {
    TradeoffSnapshot s;
    if (!tradeoffs.snapshot(req.matches[1], s))
      return error(res, 404, "no trade-off '" + std::string(req.matches[1]) + "'");
    if (!s.outputs)
      return error(res, 409, "trade-off " + s.id + " is " + toString(s.status) + ": no plot yet");
    res.set_content(s.outputs->svg, "image/svg+xml");
  });
  http.Delete(R"(/api/tradeoff/([^/]+))", [this](const httplib::Request& req, httplib::Response& res) {
    TradeoffSnapshot before;
    if (!tradeoffs.snapshot(req.matches[1], before))
      return error(res, 404, "no trade-off '" + std::string(req.matches[1]) + "'");
    tradeoffs.cancel(req.matches[1]);
    const bool ended = isFinal(before.status);
    reply(res, 200, json{{"id", before.id},
                         {"cancel", ended ? std::string("already ") + toString(before.status) : "requested"}});
  });
}

RestServer::RestServer(const ServerOptions& options, RunManager& runs)
    : impl_(std::make_unique<Impl>(options, runs)) {
  impl_->routes();
}

RestServer::~RestServer() = default;

int RestServer::bind() {
  if (impl_->options.port == 0) return impl_->http.bind_to_any_port(impl_->options.bind);
  return impl_->http.bind_to_port(impl_->options.bind, impl_->options.port) ? impl_->options.port
                                                                            : -1;
}

void RestServer::serve() { impl_->http.listen_after_bind(); }

void RestServer::stop() {
  impl_->tradeoffs.shutdown();
  impl_->http.stop();
}

}  // namespace flexmbd::server
