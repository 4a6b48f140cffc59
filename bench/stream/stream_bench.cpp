// WebSocket streaming throughput of `flexmbd serve` (server/stream.h): frames per second
// delivered to K clients at once and bytes per frame, for a few scenes of models/.
//
// In one process: a RunManager and a StreamServer on an ephemeral loopback port (its own
// I/O thread, as in `flexmbd serve`), and K websocketpp clients that count what they get
// (nothing is stored per frame). For each scene:
//   - baseline: the model runs to completion with nobody watching (solver CPU time, RTF);
//   - replay:   K clients connect at once to that finished run with speed=max and read the
//               recorded frames as fast as they can, `--passes` times each ({"cmd":"restart"}
//               after every "end"); timed from the connect calls to each client's last "end";
//   - live:     the model is enqueued again and K clients connect right away (speed=max):
//               the frames/s they see are solver-limited, and the run's CPU time and RTF
//               compared with the baseline show whether streaming slows the solver.
// Prints markdown tables.
//
// Includes: websocketpp/Asio pull in glibc's resolv.h, whose macros break Eigen if Eigen
// comes after; so only server headers without Eigen here (runs.h, stream.h; not scene.h).

#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include <pthread.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "runs.h"
#include "stream.h"

namespace {

using flexmbd::server::Run;
using flexmbd::server::RunManager;
using flexmbd::server::StreamOptions;
using flexmbd::server::StreamServer;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;
using Ws = websocketpp::client<websocketpp::config::asio_client>;

// Frame header bytes (u32 kind, u32 index, f64 t): scene.h's kFrameHeaderBytes, which is not
// included here because scene.h includes Eigen.
constexpr std::size_t kFrameHeader = 16;

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

double cpuOf(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Bytes a server-to-client (unmasked) WebSocket message of one frame takes: header + payload.
std::size_t wsWireBytes(std::size_t payload) {
  return payload + (payload <= 125 ? 2 : payload <= 65535 ? 4 : 10);
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// ---------------------------------------------------------------------------------------
// Command line

struct Options {
  std::string models_dir = FLEXMBD_MODELS_DIR;
  std::vector<std::string> scenes;  // names in models_dir (".json" optional) or paths
  std::vector<int> clients = {1, 8};
  int passes = 20;                  // replays per connection
  bool shared_client_thread = false;
  std::optional<double> t_end;      // overrides solver.t_end of every scene
  bool replay = true, live = true;
  double timeout_s = 300;           // per measurement
};

const char* kUsage =
    "usage: flexmbd_stream_bench [options] [scene ...]\n"
    "  scene                    model name in the models folder (.json optional) or a path;\n"
    "                           default: seed-modal-beam seed-flexible-cantilever\n"
    "                           seed-modal-beam-ancf spin-up-beam\n"
    "  --clients K[,K...]       numbers of simultaneous clients (default 1,8)\n"
    "  --passes N               replays per connection, {\"cmd\":\"restart\"} after each end\n"
    "                           (default 20; 1 = exactly one replay)\n"
    "  --shared-client-thread   all clients on one websocketpp endpoint and I/O thread\n"
    "                           (default: one endpoint and thread per client)\n"
    "  --t-end S                set solver.t_end of every scene to S seconds\n"
    "  --models DIR             models folder (default: the source tree's models/)\n"
    "  --no-replay, --no-live   skip a measurement\n"
    "  --timeout S              give up on a measurement after S seconds (default 300)\n";

[[noreturn]] void usageError(const std::string& why) {
  std::cerr << "flexmbd_stream_bench: " << why << "\n" << kUsage;
  std::exit(2);
}

double number(const std::string& opt, const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
  }
  usageError(opt + ": not a number: '" + text + "'");
}

Options parseArgs(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usageError(a + " needs a value");
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      std::cout << kUsage;
      std::exit(0);
    } else if (a == "--clients") {
      o.clients.clear();
      std::stringstream list(value());
      for (std::string k; std::getline(list, k, ',');) {
        const double v = number(a, k);
        if (v < 1 || v != static_cast<int>(v)) usageError("--clients: counts are integers >= 1");
        o.clients.push_back(static_cast<int>(v));
      }
      if (o.clients.empty()) usageError("--clients: give at least one count");
    } else if (a == "--passes") {
      const double v = number(a, value());
      if (v < 1 || v != static_cast<int>(v)) usageError("--passes: an integer >= 1");
      o.passes = static_cast<int>(v);
    } else if (a == "--shared-client-thread") {
      o.shared_client_thread = true;
    } else if (a == "--t-end") {
      o.t_end = number(a, value());
      if (!(*o.t_end > 0)) usageError("--t-end: must be > 0");
    } else if (a == "--models") {
      o.models_dir = value();
    } else if (a == "--no-replay") {
      o.replay = false;
    } else if (a == "--no-live") {
      o.live = false;
    } else if (a == "--timeout") {
      o.timeout_s = number(a, value());
    } else if (!a.empty() && a[0] == '-') {
      usageError("unknown option " + a);
    } else {
      o.scenes.push_back(a);
    }
  }
  if (o.scenes.empty())
    o.scenes = {"seed-modal-beam", "seed-flexible-cantilever", "seed-modal-beam-ancf", "spin-up-beam"};
  return o;
}

// ---------------------------------------------------------------------------------------
// Clients

// What one stream connection saw. Written on its client I/O thread, read after the join.
struct ClientStats {
  bool failed = false, ended = false;
  std::string error;
  Clock::time_point t_open, t_end;  // handshake done; last end message
  // Time spent streaming: per pass, from its first frame to its end message, summed (leaves
  // out the handshake, the scene message and the restart round trips between passes).
  double streaming_s = 0;
  std::uint64_t frames = 0, wire_bytes = 0;
  std::size_t min_frame = std::numeric_limits<std::size_t>::max(), max_frame = 0;
  // From the scene message.
  std::size_t scene_message_bytes = 0;
  long scene_coordinates = -1, scene_frame_bytes = -1;
  // From the last "end" message (sent and dropped are totals over the passes).
  int passes_done = 0;
  long end_frames = -1, end_sent = -1, end_dropped = -1;
  std::string end_status;
  long dropped_notices = 0;
};

// One WebSocket connection to the stream server, counting frames; after `passes` "end"
// messages it closes. `done` is incremented once, whatever the outcome.
class Connection {
 public:
  Connection(Ws& ws, const std::string& uri, int passes, std::atomic<int>& done)
      : ws_(ws), passes_(passes), done_(done) {
    websocketpp::lib::error_code ec;
    con_ = ws_.get_connection(uri, ec);
    if (ec) {
      stats.failed = true;
      stats.error = "bad uri: " + ec.message();
      finish();
      return;
    }
    con_->set_open_handler([this](websocketpp::connection_hdl) { stats.t_open = Clock::now(); });
    con_->set_fail_handler([this](websocketpp::connection_hdl) {
      stats.failed = true;
      stats.error = "handshake failed: HTTP " + std::to_string(con_->get_response().get_status_code()) +
                    " " + con_->get_response().get_body() + " (" + con_->get_ec().message() + ")";
      finish();
    });
    con_->set_close_handler([this](websocketpp::connection_hdl) {
      if (!stats.ended && stats.error.empty()) stats.error = "closed before the last end message";
      finish();
    });
    con_->set_message_handler(
        [this](websocketpp::connection_hdl, Ws::message_ptr m) { onMessage(m); });
  }

  // Starts the handshake (it proceeds once the endpoint's I/O thread runs).
  void connect() {
    if (con_ && !finished_) ws_.connect(con_);
  }

  ClientStats stats;

 private:
  void onMessage(const Ws::message_ptr& m) {
    const std::string& payload = m->get_payload();
    if (m->get_opcode() == websocketpp::frame::opcode::binary) {
      if (!in_pass_) {
        in_pass_ = true;
        pass_start_ = Clock::now();
      }
      ++stats.frames;
      stats.wire_bytes += wsWireBytes(payload.size());
      stats.min_frame = std::min(stats.min_frame, payload.size());
      stats.max_frame = std::max(stats.max_frame, payload.size());
      return;
    }
    json j;
    try {
      j = json::parse(payload);
    } catch (const std::exception&) {
      stats.error = "a text message that is not JSON";
      return;
    }
    const std::string type = j.value("type", "");
    if (type == "scene") {
      stats.scene_message_bytes = payload.size();
      if (j.contains("frame") && j["frame"].is_object()) {
        stats.scene_coordinates = j["frame"].value("coordinates", -1L);
        stats.scene_frame_bytes = j["frame"].value("bytes", -1L);
      }
    } else if (type == "dropped") {
      ++stats.dropped_notices;
    } else if (type == "error") {
      stats.error = "server: " + j.value("message", std::string("?"));
    } else if (type == "end") {
      ++stats.passes_done;
      const Clock::time_point now = Clock::now();
      if (in_pass_) stats.streaming_s += seconds(now - pass_start_);
      in_pass_ = false;
      stats.end_status = j.value("status", "");
      stats.end_frames = j.value("frames", -1L);
      stats.end_sent = j.value("sent", -1L);
      stats.end_dropped = j.value("dropped", -1L);
      websocketpp::lib::error_code ec;
      if (stats.passes_done < passes_) {
        ws_.send(con_->get_handle(), R"({"cmd":"restart"})", websocketpp::frame::opcode::text, ec);
      } else {
        stats.t_end = now;
        stats.ended = true;
        ws_.close(con_->get_handle(), websocketpp::close::status::normal, "done", ec);
      }
    }
  }

  void finish() {
    if (finished_) return;
    finished_ = true;
    ++done_;
  }

  Ws& ws_;
  Ws::connection_ptr con_;
  int passes_;
  std::atomic<int>& done_;
  bool finished_ = false;
  bool in_pass_ = false;  // a frame of the current pass has come
  Clock::time_point pass_start_;
};

// A websocketpp client endpoint with its own I/O thread, serving one or more connections.
class Endpoint {
 public:
  Endpoint() {
    ws.clear_access_channels(websocketpp::log::alevel::all);
    ws.clear_error_channels(websocketpp::log::elevel::all);
    ws.init_asio();
  }
  ~Endpoint() { join(); }
  void start() {
    thread_ = std::thread([this] { ws.run(); });
  }
  void stop() { ws.stop(); }
  void join() {
    if (thread_.joinable()) thread_.join();
  }

  Ws ws;

 private:
  std::thread thread_;
};

// ---------------------------------------------------------------------------------------
// The server and the measurements

// A RunManager and a StreamServer on an ephemeral loopback port, as `flexmbd serve` runs them
// (no REST: runs are prepared and queued directly).
class Server {
 public:
  Server() {
    StreamOptions so;
    so.port = 0;
    stream_ = std::make_unique<StreamServer>(
        so, runs, [](const std::string&, int& status, std::string& error) {
          status = 404;
          error = "the benchmark streams runs by id";
          return std::shared_ptr<Run>();
        });
    port = stream_->bind();
    if (port < 0) throw std::runtime_error("cannot listen on 127.0.0.1");
    thread_ = std::thread([this] { stream_->serve(); });
    if (pthread_getcpuclockid(thread_.native_handle(), &io_clock_) != 0)
      throw std::runtime_error("no CPU clock for the server thread");
  }
  ~Server() {
    runs.shutdown();
    stream_->stop();
    thread_.join();
  }
  // CPU time of the server's I/O thread so far, s.
  double ioCpu() const { return cpuOf(io_clock_); }
  std::string uri(const Run& run) const {
    return "ws://127.0.0.1:" + std::to_string(port) + "/stream?run=" + run.id() + "&speed=max";
  }

  RunManager runs;
  int port = -1;

 private:
  std::unique_ptr<StreamServer> stream_;
  std::thread thread_;
  clockid_t io_clock_{};
};

// One scene: its model text (after overrides), its name and folder.
struct Scene {
  std::string name, text, base_dir;
  double t_end = 0, output_step = 0;
};

Scene loadScene(const Options& o, const std::string& arg) {
  std::string path = arg;
  if (!std::ifstream(path)) {
    path = o.models_dir + "/" + arg;
    if (path.size() < 5 || path.compare(path.size() - 5, 5, ".json") != 0) path += ".json";
  }
  std::ifstream in(path);
  if (!in) throw std::runtime_error("no model '" + arg + "' (looked for " + path + ")");
  std::stringstream text;
  text << in.rdbuf();
  json model = json::parse(text.str());
  if (o.t_end) model["solver"]["t_end"] = *o.t_end;
  Scene s;
  const std::size_t slash = path.find_last_of('/');
  s.base_dir = slash == std::string::npos ? "." : path.substr(0, slash);
  s.name = path.substr(slash == std::string::npos ? 0 : slash + 1);
  s.name = s.name.substr(0, s.name.size() - 5);
  s.text = model.dump();
  const json solver = model.value("solver", json::object());
  s.t_end = solver.value("t_end", 0.0);
  s.output_step = solver.value("output_step", solver.value("step", 0.0));
  return s;
}

std::shared_ptr<Run> prepare(Server& server, const Scene& scene) {
  std::vector<flexmbd::spec::Issue> issues;
  auto run = server.runs.prepare(scene.text, scene.base_dir, scene.name, issues);
  if (!run) {
    std::string why;
    for (const auto& i : issues) why += "\n  " + i.path + ": " + i.message;
    throw std::runtime_error("model " + scene.name + " does not compile:" + why);
  }
  return run;
}

// A run from enqueue to its end, with nobody watching or with clients.
struct RunTiming {
  flexmbd::server::RunStatus status;
  double wall_s = 0;  // enqueue to finished (polled every ms)
};

// What K clients of one run saw, and the CPU spent meanwhile.
struct StreamResult {
  std::vector<ClientStats> clients;
  Clock::time_point t0;  // just before the connect calls
  double io_cpu_s = 0, process_cpu_s = 0;
  bool timed_out = false;
  RunTiming run;  // live: the run's own timing
};

// Connects K clients to `run` at once and waits until every one has ended (or failed).
// With `enqueue`, the run is queued just before the connections (live) and also timed.
StreamResult streamTo(Server& server, const std::shared_ptr<Run>& run, int k, const Options& o,
                      bool enqueue) {
  StreamResult r;
  std::atomic<int> done{0};
  const int n_endpoints = o.shared_client_thread ? 1 : k;
  // Connections are declared after the endpoints, so destroyed first: a connection's socket
  // must go before the endpoint's io_context it is registered with. (The endpoints' threads
  // are joined below, so no handler runs any more by then.)
  std::vector<std::unique_ptr<Endpoint>> endpoints;
  std::vector<std::unique_ptr<Connection>> conns;
  for (int i = 0; i < n_endpoints; ++i) endpoints.push_back(std::make_unique<Endpoint>());
  for (int i = 0; i < k; ++i)
    conns.push_back(std::make_unique<Connection>(endpoints[i % n_endpoints]->ws, server.uri(*run),
                                                 o.passes, done));
  const double io0 = server.ioCpu(), proc0 = cpuOf(CLOCK_PROCESS_CPUTIME_ID);
  const Clock::time_point t_enqueue = Clock::now();
  if (enqueue) server.runs.enqueue({run});
  r.t0 = Clock::now();
  for (auto& c : conns) c->connect();
  for (auto& e : endpoints) e->start();
  const Clock::time_point deadline = r.t0 + std::chrono::duration_cast<Clock::duration>(
                                                std::chrono::duration<double>(o.timeout_s));
  bool run_seen_finished = !enqueue;
  while (done.load() < k || !run_seen_finished) {
    if (Clock::now() > deadline) {
      r.timed_out = true;
      break;
    }
    if (!run_seen_finished && run->finished()) {
      run_seen_finished = true;
      r.run.wall_s = seconds(Clock::now() - t_enqueue);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (r.timed_out) {
    run->cancel();
    for (auto& e : endpoints) e->stop();
  }
  for (auto& e : endpoints) e->join();
  r.io_cpu_s = server.ioCpu() - io0;
  r.process_cpu_s = cpuOf(CLOCK_PROCESS_CPUTIME_ID) - proc0;
  r.run.status = run->status();
  for (auto& c : conns) r.clients.push_back(c->stats);
  return r;
}

// Runs a prepared run to its end with no clients.
RunTiming runAlone(Server& server, const std::shared_ptr<Run>& run, double timeout_s) {
  RunTiming t;
  const Clock::time_point t0 = Clock::now();
  server.runs.enqueue({run});
  while (!run->finished()) {
    if (seconds(Clock::now() - t0) > timeout_s) {
      run->cancel();
      throw std::runtime_error("run " + run->id() + " of " + run->model() + " timed out");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  t.wall_s = seconds(Clock::now() - t0);
  t.status = run->status();
  return t;
}

// ---------------------------------------------------------------------------------------
// Reporting

// Per-client frames/s over the clients that got their last end: "mean (min-max)".
struct Rates {
  double mean = 0, min = 0, max = 0;
  std::string text(int k) const {
    if (k == 1) return fixed(mean, 0);
    return fixed(mean, 0) + " (" + fixed(min, 0) + "-" + fixed(max, 0) + ")";
  }
};

// `streaming`: over the streaming time (first frame to end, per pass); else from the connect
// calls to the last end.
Rates perClientRates(const StreamResult& r, bool streaming) {
  Rates rates;
  rates.min = std::numeric_limits<double>::infinity();
  int n = 0;
  for (const auto& c : r.clients) {
    if (!c.ended) continue;
    const double s = streaming ? c.streaming_s : seconds(c.t_end - r.t0);
    const double fps = s > 0 ? static_cast<double>(c.frames) / s : 0.0;
    rates.mean += fps;
    rates.min = std::min(rates.min, fps);
    rates.max = std::max(rates.max, fps);
    ++n;
  }
  if (n == 0) return {};
  rates.mean /= n;
  return rates;
}

// Frames per client: "N" when every client got the same count, else "min-max".
std::string framesPerClient(const StreamResult& r) {
  std::uint64_t lo = std::numeric_limits<std::uint64_t>::max(), hi = 0;
  for (const auto& c : r.clients) {
    lo = std::min(lo, c.frames);
    hi = std::max(hi, c.frames);
  }
  if (r.clients.empty()) return "-";
  return lo == hi ? std::to_string(lo) : std::to_string(lo) + "-" + std::to_string(hi);
}

// The slowest handshake: connect calls to the open handler, ms.
std::string openMs(const StreamResult& r) {
  double worst = 0;
  for (const auto& c : r.clients)
    if (c.t_open != Clock::time_point()) worst = std::max(worst, seconds(c.t_open - r.t0));
  return fixed(1e3 * worst, 1);
}

long totalDropped(const StreamResult& r) {
  long d = 0;
  for (const auto& c : r.clients) d += std::max(0L, c.end_dropped);
  return d;
}

// Problems worth a note under the tables: failures, missing frames, drops, timeouts.
void collectNotes(const std::string& what, const StreamResult& r, int passes,
                  std::vector<std::string>& notes) {
  if (r.timed_out) notes.push_back(what + ": timed out");
  for (std::size_t i = 0; i < r.clients.size(); ++i) {
    const ClientStats& c = r.clients[i];
    const std::string who = what + ", client " + std::to_string(i + 1) + ": ";
    if (c.failed || !c.error.empty()) notes.push_back(who + (c.error.empty() ? "failed" : c.error));
    if (c.ended && c.end_frames >= 0 &&
        c.frames != static_cast<std::uint64_t>(c.end_frames) * static_cast<std::uint64_t>(passes))
      notes.push_back(who + "got " + std::to_string(c.frames) + " frames, the run recorded " +
                      std::to_string(c.end_frames) + " (x" + std::to_string(passes) + " passes)");
    if (c.ended && c.end_sent >= 0 && static_cast<std::uint64_t>(c.end_sent) != c.frames)
      notes.push_back(who + "got " + std::to_string(c.frames) + " frames, the server says it sent " +
                      std::to_string(c.end_sent));
    if (c.end_dropped > 0 || c.dropped_notices > 0)
      notes.push_back(who + std::to_string(c.end_dropped) + " frames dropped (" +
                      std::to_string(c.dropped_notices) + " notices)");
    if (c.ended && c.end_status != "done") notes.push_back(who + "run ended '" + c.end_status + "'");
  }
}

std::string machine() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(line.find_first_not_of(' ', colon + 1));
      break;
    }
  }
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " cores";
}

struct SceneReport {
  Scene scene;
  RunTiming alone;
  ClientStats first;  // a replay client's view of frames and scene (sizes)
  bool have_first = false;
  std::vector<std::pair<int, StreamResult>> replay, live;
};

}  // namespace

int main(int argc, char** argv) {
  const Options o = parseArgs(argc, argv);
  std::vector<SceneReport> reports;
  std::vector<std::string> notes;
  try {
    Server server;
    for (const std::string& arg : o.scenes) {
      SceneReport rep;
      rep.scene = loadScene(o, arg);
      std::cerr << "[" << rep.scene.name << "] running with no clients..." << std::endl;
      const auto finished_run = prepare(server, rep.scene);
      rep.alone = runAlone(server, finished_run, o.timeout_s);
      if (reports.empty() && o.replay) {  // warm-up, not reported: first threads and sockets
        Options warm = o;
        warm.passes = 1;
        streamTo(server, finished_run, 1, warm, false);
      }
      if (rep.alone.status.status != "done")
        notes.push_back(rep.scene.name + ": the run ended '" + toString(rep.alone.status.status) + "' " +
                        rep.alone.status.error);
      for (int k : o.clients) {
        if (o.replay) {
          std::cerr << "[" << rep.scene.name << "] replay to " << k << " client(s)..." << std::endl;
          StreamResult r = streamTo(server, finished_run, k, o, false);
          collectNotes(rep.scene.name + " replay K=" + std::to_string(k), r, o.passes, notes);
          if (!rep.have_first && !r.clients.empty() && r.clients[0].frames > 0) {
            rep.first = r.clients[0];
            rep.have_first = true;
          }
          rep.replay.emplace_back(k, std::move(r));
        }
        if (o.live) {
          std::cerr << "[" << rep.scene.name << "] live to " << k << " client(s)..." << std::endl;
          Options live_o = o;
          live_o.passes = 1;  // a live run is streamed once
          StreamResult r = streamTo(server, prepare(server, rep.scene), k, live_o, true);
          collectNotes(rep.scene.name + " live K=" + std::to_string(k), r, 1, notes);
          if (!rep.have_first && !r.clients.empty() && r.clients[0].frames > 0) {
            rep.first = r.clients[0];
            rep.have_first = true;
          }
          rep.live.emplace_back(k, std::move(r));
        }
      }
      reports.push_back(std::move(rep));
    }
  } catch (const std::exception& e) {
    std::cerr << "flexmbd_stream_bench: " << e.what() << "\n";
    return 1;
  }

  std::cout << "# flexmbd stream benchmark\n\n"
            << "- machine: " << machine() << "\n"
            << "- server: StreamServer defaults (one I/O thread, 4 ms pump tick, 2 MiB queue per "
               "client), RunManager defaults; loopback, speed=max\n"
            << "- clients: "
            << (o.shared_client_thread ? "all on one websocketpp endpoint and I/O thread"
                                       : "one websocketpp endpoint and I/O thread per client")
            << "; frames counted, not stored\n"
            << "- replay: " << o.passes << " pass(es) per connection ({\"cmd\":\"restart\"} after each "
               "end), after one unreported warm-up replay; frames/s per client = frames / (connect "
               "calls to that client's last end); while streaming = frames / sum over passes of "
               "(first frame to end); aggregate = all frames / (connect to the last end); MB/s = "
               "WebSocket wire bytes (payload + 2-10 byte header, no TCP/IP), 1 MB = 1e6 B\n"
            << "- live: K clients connect right after the enqueue; RTF = t / solver thread CPU s; "
               "K = 0 is the same model run with no clients (the run the replays read)\n\n";

  std::cout << "## Scenes\n\n"
            << "| scene | t_end s | output step s | coordinates | frame bytes (scene msg) | binary "
               "msg bytes | WS wire bytes/frame | frames/run | scene msg bytes |\n"
            << "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& rep : reports) {
    const ClientStats& f = rep.first;
    const std::string bin = !rep.have_first ? "-"
                            : f.min_frame == f.max_frame
                                ? std::to_string(f.min_frame)
                                : std::to_string(f.min_frame) + "-" + std::to_string(f.max_frame);
    std::cout << "| " << rep.scene.name << " | " << rep.alone.status.t << " | " << rep.scene.output_step
              << " | " << (rep.have_first ? std::to_string(f.scene_coordinates) : "-") << " | "
              << (rep.have_first ? std::to_string(f.scene_frame_bytes) : "-") << " | " << bin << " | "
              << (rep.have_first ? std::to_string(wsWireBytes(f.max_frame)) : "-") << " | "
              << rep.alone.status.frames << " | "
              << (rep.have_first ? std::to_string(f.scene_message_bytes) : "-") << " |\n";
  }

  if (o.replay) {
    std::cout << "\n## Replay (finished run, speed=max)\n\n"
              << "| scene | K | frames/client | per-client frames/s, mean (min-max) | per-client "
                 "frames/s while streaming | aggregate frames/s | aggregate MB/s | dropped | wall s | "
                 "slowest open ms | server I/O CPU us/frame | client CPU us/frame |\n"
              << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& rep : reports) {
      for (const auto& [k, r] : rep.replay) {
        std::uint64_t frames = 0, wire = 0;
        Clock::time_point last = r.t0;
        for (const auto& c : r.clients) {
          frames += c.frames;
          wire += c.wire_bytes;
          if (c.ended) last = std::max(last, c.t_end);
        }
        const double wall = seconds(last - r.t0);
        const double per_frame = frames > 0 ? 1e6 / static_cast<double>(frames) : 0;
        std::cout << "| " << rep.scene.name << " | " << k << " | " << framesPerClient(r) << " | "
                  << perClientRates(r, false).text(k) << " | " << perClientRates(r, true).text(k)
                  << " | " << (wall > 0 ? fixed(static_cast<double>(frames) / wall, 0) : "-") << " | "
                  << (wall > 0 ? fixed(1e-6 * static_cast<double>(wire) / wall, 1) : "-") << " | "
                  << totalDropped(r) << " | " << fixed(wall, 3) << " | " << openMs(r) << " | "
                  << fixed(r.io_cpu_s * per_frame, 2) << " | "
                  << fixed((r.process_cpu_s - r.io_cpu_s) * per_frame, 2) << " |\n";
      }
    }
  }

  if (o.live) {
    std::cout << "\n## Live (clients connect right after the enqueue, speed=max)\n\n"
              << "| scene | K | frames/client | per-client frames/s, mean (min-max) | run frames/s "
                 "(frames / run wall) | run wall s | solver CPU s | RTF (t / CPU s) | CPU s vs K=0 | "
                 "dropped |\n"
              << "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& rep : reports) {
      const auto& a = rep.alone;
      const double base_cpu = a.status.cpu_s;
      auto runCells = [&](const RunTiming& t) {
        return fixed(static_cast<double>(t.status.frames) / t.wall_s, 0) + " | " + fixed(t.wall_s, 3) +
               " | " + fixed(t.status.cpu_s, 3) + " | " +
               (t.status.cpu_s > 0 ? fixed(t.status.t / t.status.cpu_s, 2) : "-") + " | " +
               (base_cpu > 0 ? fixed(t.status.cpu_s / base_cpu, 2) + "x" : "-");
      };
      std::cout << "| " << rep.scene.name << " | 0 | - | - | " << runCells(a) << " | - |\n";
      for (const auto& [k, r] : rep.live)
        std::cout << "| " << rep.scene.name << " | " << k << " | " << framesPerClient(r) << " | "
                  << perClientRates(r, false).text(k) << " | " << runCells(r.run) << " | "
                  << totalDropped(r) << " |\n";
    }
  }

  std::cout << "\n## Notes\n\n";
  if (notes.empty()) std::cout << "- every client got every frame and its end message; no drops\n";
  for (const auto& n : notes) std::cout << "- " << n << "\n";
  return 0;
}
