// websocketpp + Asio (ASIO_STANDALONE): no Eigen in this translation unit (glibc's <resolv.h>
// defines _res, DEVELOPERS.md).
#include "stream.h"

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "access.h"
#include "model_store.h"

namespace flexmbd::server {

namespace {

using nlohmann::json;
using WsServer = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;
using Clock = std::chrono::steady_clock;

// key=value pairs of a resource's query ("/stream?run=r1&speed=max").
std::map<std::string, std::string> query(const std::string& resource, std::string& path) {
  std::map<std::string, std::string> out;
  const auto q = resource.find('?');
  path = resource.substr(0, q);
  if (q == std::string::npos) return out;
  std::string rest = resource.substr(q + 1);
  while (!rest.empty()) {
    const auto amp = rest.find('&');
    const std::string kv = rest.substr(0, amp);
    const auto eq = kv.find('=');
    out[kv.substr(0, eq)] = eq == std::string::npos ? "" : kv.substr(eq + 1);
    if (amp == std::string::npos) break;
    rest = rest.substr(amp + 1);
  }
  return out;
}

// Playback speed from text: "max" (or 0) = as fast as the client reads; else a factor > 0 on
// real time. False when it is neither.
bool parseSpeed(const std::string& text, double& speed) {
  if (text == "max") {
    speed = 0.0;
    return true;
  }
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(v) || v < 0) return false;
    speed = v;
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

json speedJson(double speed) { return speed > 0 ? json(speed) : json("max"); }

}  // namespace

bool parseControl(const std::string& text, Control& out, std::string& error) {
  json cmd;
  try {
    cmd = json::parse(text);
  } catch (const std::exception&) {
    error = "commands are JSON: {\"cmd\": \"pause\"}";
    return false;
  }
  const std::string what = cmd.is_object() && cmd.contains("cmd") && cmd["cmd"].is_string()
                               ? cmd["cmd"].get<std::string>()
                               : "";
  using Cmd = Control::Cmd;
  const std::map<std::string, Cmd> names{{"pause", Cmd::pause},     {"resume", Cmd::resume},
                                         {"restart", Cmd::restart}, {"speed", Cmd::speed},
                                         {"seek", Cmd::seek},       {"status", Cmd::status}};
  const auto it = names.find(what);
  if (it == names.end()) {
    error = "unknown cmd '" + what + "' (pause, resume, restart, speed, seek, status)";
    return false;
  }
  out.cmd = it->second;
  if (out.cmd == Cmd::speed) {
    double s = -1;
    const json v = cmd.value("value", json());
    if (!(v.is_number() && v.get<double>() >= 0 && (s = v.get<double>(), true)) &&
        !(v.is_string() && parseSpeed(v.get<std::string>(), s))) {
      error = "speed: value must be 'max' or a number >= 0";
      return false;
    }
    out.value = s;
  } else if (out.cmd == Cmd::seek) {
    const json v = cmd.value("t", json());
    if (!v.is_number()) {
      error = "seek: t must be a number";
      return false;
    }
    out.value = v.get<double>();
  }
  return true;
}

struct StreamServer::Impl {
  struct Client {
    std::shared_ptr<Run> run;
    bool opened = false, paused = false, ended = false;
    double speed = 0.0;        // 0: as fast as the client reads (the default)
    std::size_t cursor = 0;    // next recorded frame
    long last_index = -1;      // index of the last frame sent
    double last_t = 0.0;       // its time
    double anchor_t = 0.0;     // playback clock: simulated time anchor_t at wall anchor_wall
    Clock::time_point anchor_wall;
    std::uint64_t sent = 0, dropped = 0, reported = 0;
    Clock::time_point last_notice;
  };

  StreamOptions options;
  RunManager& runs;
  LiveStarter live;
  WsServer ws;
  std::unique_ptr<asio::steady_timer> timer;
  std::map<Hdl, Client, std::owner_less<Hdl>> clients;  // I/O thread only
  std::atomic<std::size_t> count{0};
  bool stopping = false;

  Impl(const StreamOptions& o, RunManager& r, LiveStarter l)
      : options(o), runs(r), live(std::move(l)) {
    ws.clear_access_channels(websocketpp::log::alevel::all);
    ws.clear_error_channels(websocketpp::log::elevel::all);
    ws.init_asio();
    ws.set_reuse_addr(true);
    // Frames are small and sent in bursts: without TCP_NODELAY, Nagle's algorithm and delayed
    // ACKs stall a stream for ~40 ms every few dozen kB (measured: bench/stream).
    ws.set_tcp_post_init_handler([this](Hdl h) {
      websocketpp::lib::error_code ec;
      WsServer::connection_ptr con = ws.get_con_from_hdl(h, ec);
      asio::error_code aec;
      if (!ec) con->get_socket().set_option(asio::ip::tcp::no_delay(true), aec);
    });
    ws.set_validate_handler([this](Hdl h) { return validate(h); });
    ws.set_open_handler([this](Hdl h) { open(h); });
    ws.set_close_handler([this](Hdl h) { close(h); });
    ws.set_fail_handler([this](Hdl h) { close(h); });
    ws.set_message_handler([this](Hdl h, WsServer::message_ptr m) { message(h, m); });
    timer = std::make_unique<asio::steady_timer>(ws.get_io_service());
  }

  void sendText(Hdl h, const json& j) {
    websocketpp::lib::error_code ec;
    ws.send(h, j.dump(-1, ' ', false, json::error_handler_t::replace), websocketpp::frame::opcode::text, ec);
  }

  bool refuse(WsServer::connection_ptr con, websocketpp::http::status_code::value code,
              const std::string& why) {
    con->set_status(code);
    con->set_body(json{{"error", why}}.dump(-1, ' ', false, json::error_handler_t::replace));
    con->replace_header("Content-Type", "application/json");
    return false;
  }

  bool validate(Hdl h) {
    WsServer::connection_ptr con = ws.get_con_from_hdl(h);
    std::string path;
    const auto q = query(con->get_resource(), path);
    using websocketpp::http::status_code::value;
    namespace sc = websocketpp::http::status_code;
    if (stopping) return refuse(con, sc::service_unavailable, "the server is shutting down");
    if (!options.token.empty()) {
      std::string given = bearerToken(con->get_request_header("Authorization"));
      if (given.empty() && q.count("token")) given = q.at("token");
      if (!sameToken(given, options.token))
        return refuse(con, sc::unauthorized, "this server needs its access token: /stream?token=TOKEN&...");
    }
    if (path != "/stream")
      return refuse(con, sc::not_found, "no such stream: " + path + " (use /stream?run=ID)");
    if (clients.size() >= options.max_clients)
      return refuse(con, sc::service_unavailable,
                    "too many stream clients (limit " + std::to_string(options.max_clients) + ")");
    Client c;
    if (q.count("speed") && !parseSpeed(q.at("speed"), c.speed))
      return refuse(con, sc::bad_request, "speed: must be 'max' or a number >= 0");
    if (q.count("run")) {
      c.run = runs.find(q.at("run"));
      if (!c.run) return refuse(con, sc::not_found, "no run '" + q.at("run") + "'");
    } else if (q.count("model")) {
      int status = 400;
      std::string error;
      c.run = live ? live(q.at("model"), status, error) : nullptr;
      if (!c.run)
        return refuse(con, static_cast<value>(status), error.empty() ? "cannot start" : error);
    } else {
      return refuse(con, sc::bad_request, "say which run: /stream?run=ID or /stream?model=NAME");
    }
    clients[h] = std::move(c);
    ++count;
    return true;
  }

  void open(Hdl h) {
    const auto it = clients.find(h);
    if (it == clients.end()) return;
    Client& c = it->second;
    c.opened = true;
    c.anchor_wall = Clock::now();
    websocketpp::lib::error_code ec;
    ws.send(h, c.run->scene(), websocketpp::frame::opcode::text, ec);
  }

  void close(Hdl h) {
    const auto it = clients.find(h);
    if (it == clients.end()) return;
    const std::shared_ptr<Run> run = it->second.run;
    clients.erase(it);
    --count;
    // A live run nobody watches any more is cancelled.
    if (run->live() &&
        std::none_of(clients.begin(), clients.end(), [&](const auto& kv) { return kv.second.run == run; }))
      run->cancel();
  }

  void reanchor(Client& c) {
    c.anchor_t = c.last_index >= 0 ? c.last_t : 0.0;
    c.anchor_wall = Clock::now();
  }

  json statusOf(const Client& c) {
    return {{"type", "status"},   {"paused", c.paused},  {"speed", speedJson(c.speed)},
            {"cursor", c.cursor}, {"t", c.last_t},       {"sent", c.sent},
            {"dropped", c.dropped}, {"run", c.run->id()}, {"run_status", toString(c.run->status().status)}};
  }

  void message(Hdl h, WsServer::message_ptr m) {
    const auto it = clients.find(h);
    if (it == clients.end()) return;
    Client& c = it->second;
    Control cmd;
    std::string error;
    if (!parseControl(m->get_payload(), cmd, error))
      return sendText(h, {{"type", "error"}, {"message", error}});
    using Cmd = Control::Cmd;
    if (cmd.cmd == Cmd::pause) {
      c.paused = true;
    } else if (cmd.cmd == Cmd::resume) {
      c.paused = false;
      reanchor(c);
    } else if (cmd.cmd == Cmd::restart) {
      c.cursor = 0;
      c.last_index = -1;
      c.last_t = 0.0;
      c.ended = false;
      c.paused = false;
      reanchor(c);
    } else if (cmd.cmd == Cmd::speed) {
      c.speed = cmd.value;
      reanchor(c);
    } else if (cmd.cmd == Cmd::seek) {
      // The first recorded frame at or after t.
      std::size_t lo = 0, hi = c.run->frameCount();
      Frame f;
      while (lo < hi) {
        const std::size_t mid = (lo + hi) / 2;
        if (c.run->frame(mid, f) && f.t < cmd.value) lo = mid + 1;
        else hi = mid;
      }
      c.cursor = lo;
      c.ended = false;
      c.last_index = static_cast<long>(lo) - 1;
      c.last_t = cmd.value;
      reanchor(c);
    }
    sendText(h, statusOf(c));
  }

  // Sends the frames due to one client.
  void pump(Hdl h, Client& c, Clock::time_point now) {
    if (!c.opened || c.paused || c.ended) return;
    websocketpp::lib::error_code ec;
    WsServer::connection_ptr con = ws.get_con_from_hdl(h, ec);
    if (ec || con->get_state() != websocketpp::session::state::open) return;
    const bool finished = c.run->finished();  // before counting: then the count is final
    const std::size_t n = c.run->frameCount();
    const double allowed =
        c.speed > 0 ? c.anchor_t + c.speed * std::chrono::duration<double>(now - c.anchor_wall).count()
                    : std::numeric_limits<double>::infinity();
    auto sendFrame = [&](const Frame& f) {
      ws.send(h, f.bytes->data(), f.bytes->size(), websocketpp::frame::opcode::binary, ec);
      c.last_index = f.index;
      c.last_t = f.t;
      ++c.sent;
    };
    Frame f;
    while (c.cursor < n && c.run->frame(c.cursor, f) && f.t <= allowed) {
      ++c.cursor;
      if (con->get_buffered_amount() >= options.max_queue_bytes) {
        if (c.speed == 0) {  // as fast as it reads: wait for it
          --c.cursor;
          break;
        }
        ++c.dropped;  // paced: a due frame that does not fit is dropped
        c.last_index = f.index;
        c.last_t = f.t;
        continue;
      }
      sendFrame(f);
    }
    // Past the recording limit the latest frame is sent live; the ones in between are lost.
    Frame latest;
    bool more_live = false;
    // (A frame recorded since n was read is sent from the record on the next tick.)
    if (c.cursor >= n && c.run->latestFrame(latest) && latest.index >= c.run->frameCount() &&
        static_cast<long>(latest.index) > c.last_index) {
      more_live = true;
      if (latest.t <= allowed && con->get_buffered_amount() < options.max_queue_bytes) {
        c.dropped += latest.index - static_cast<std::uint64_t>(std::max<long>(c.last_index, n - 1)) - 1;
        sendFrame(latest);
        more_live = false;
      }
    }
    // Waiting for the solver: the clock does not run ahead of the frames.
    if (c.cursor >= n && !finished && c.speed > 0 && !more_live) {
      c.anchor_t = c.last_t;
      c.anchor_wall = now;
    }
    if (c.dropped > c.reported &&
        now - c.last_notice > std::chrono::milliseconds(250)) {
      sendText(h, {{"type", "dropped"}, {"count", c.dropped - c.reported}, {"total", c.dropped},
                   {"reason", "the client did not keep up: its queue was full"}});
      c.reported = c.dropped;
      c.last_notice = now;
    }
    if (finished && c.cursor >= n && !more_live) {
      const RunStatus st = c.run->status();
      sendText(h, {{"type", "end"}, {"status", toString(st.status)},
                   {"error", st.error.empty() ? json(nullptr) : json(st.error)},
                   {"t", st.t}, {"frames", n}, {"sent", c.sent}, {"dropped", c.dropped},
                   {"frames_truncated", st.frames_truncated}});
      c.ended = true;
    }
  }

  void tick() {
    if (stopping) return;
    const auto now = Clock::now();
    for (auto& kv : clients) pump(kv.first, kv.second, now);
    timer->expires_after(std::chrono::microseconds(static_cast<long>(options.tick_s * 1e6)));
    timer->async_wait([this](const asio::error_code& ec) {
      if (!ec) tick();
    });
  }
};

StreamServer::LiveStarter StreamServer::storedModels(const ModelStore& store, RunManager& runs) {
  return [&store, &runs](const std::string& name, int& status, std::string& error) {
    std::shared_ptr<Run> none;
    std::string why;
    if (!validModelName(name, why)) {
      status = 400;
      error = "invalid model name '" + name + "': " + why;
      return none;
    }
    const auto text = store.read(name);
    if (!text) {
      status = 404;
      error = "no model '" + name + "'";
      return none;
    }
    std::vector<spec::Issue> issues;
    auto run = runs.prepare(*text, store.folder(), name, issues, true);
    if (!run) {
      status = 400;
      error = name + " is invalid: " + (issues.empty() ? "" : issues[0].path + ": " + issues[0].message);
      return none;
    }
    try {
      runs.enqueue({run});
    } catch (const RunRefused& e) {
      status = e.httpStatus();
      error = e.what();
      return none;
    }
    return run;
  };
}

StreamServer::StreamServer(const StreamOptions& options, RunManager& runs, LiveStarter live)
    : impl_(std::make_unique<Impl>(options, runs, std::move(live))) {}

StreamServer::~StreamServer() = default;

int StreamServer::bind() {
  asio::error_code aec;
  const auto address = asio::ip::make_address(impl_->options.bind, aec);
  if (aec) return -1;
  websocketpp::lib::error_code ec;
  impl_->ws.listen(asio::ip::tcp::endpoint(address, static_cast<unsigned short>(impl_->options.port)), ec);
  if (ec) return -1;
  impl_->ws.start_accept(ec);
  if (ec) return -1;
  const auto local = impl_->ws.get_local_endpoint(aec);
  return aec ? -1 : local.port();
}

void StreamServer::serve() {
  impl_->tick();
  impl_->ws.run();
}

void StreamServer::stop() {
  asio::post(impl_->ws.get_io_service(), [this] {
    Impl& s = *impl_;
    if (s.stopping) return;
    s.stopping = true;
    s.timer->cancel();
    websocketpp::lib::error_code ec;
    s.ws.stop_listening(ec);
    for (auto& kv : s.clients) s.ws.close(kv.first, websocketpp::close::status::going_away, "server stopping", ec);
    // Clients that do not answer the close handshake do not hold the server.
    s.timer->expires_after(std::chrono::milliseconds(500));
    s.timer->async_wait([this](const asio::error_code&) { impl_->ws.stop(); });
  });
}

std::size_t StreamServer::clients() const { return impl_->count.load(); }

}  // namespace flexmbd::server
