// A real `flexmbd serve` in the test process, on ephemeral loopback ports: the run manager,
// the REST server and the stream server, each on its own threads, with a models folder and a
// web folder of their own, and the results folder the options name (none by default). And a WebSocket client (websocketpp) that records what it gets.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "model_store.h"
#include "rest.h"
#include "results_store.h"
#include "stream.h"

namespace flexmbd::server::testing {

struct LiveServer {
  std::string dir;
  std::unique_ptr<ModelStore> store;
  std::shared_ptr<ResultsStore> results;
  std::unique_ptr<RunManager> runs;
  std::unique_ptr<RestServer> rest;
  std::unique_ptr<StreamServer> stream;
  std::thread http_thread, ws_thread;
  int port = -1, ws_port = -1;

  explicit LiveServer(ServerOptions o = {}, StreamOptions so = {}) {
    static int serial = 0;
    dir = ::testing::TempDir() + "/live_" + std::to_string(getpid()) + "_" + std::to_string(serial++);
    std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "/models' '" + dir + "/web'").c_str());
    std::ofstream(dir + "/web/index.html") << "<html>flexmbd</html>";
    o.port = 0;
    o.models = dir + "/models";
    o.web = dir + "/web";
    results = ResultsStore::open(o.results, o.results_quota_bytes);
    runs = std::make_unique<RunManager>(o.runs, results);
    so.port = 0;
    store = std::make_unique<ModelStore>(o.models);
    stream = std::make_unique<StreamServer>(so, *runs, StreamServer::storedModels(*store, *runs));
    ws_port = stream->bind();
    o.ws_port = ws_port;
    rest = std::make_unique<RestServer>(o, *runs);
    port = rest->bind();
    http_thread = std::thread([this] { rest->serve(); });
    ws_thread = std::thread([this] { stream->serve(); });
  }
  ~LiveServer() {
    runs->shutdown();
    stream->stop();
    rest->stop();
    http_thread.join();
    ws_thread.join();
  }
  void writeModel(const std::string& name, const std::string& text) const {
    std::ofstream(dir + "/models/" + name + ".json") << text;
  }
  std::string file(const std::string& name) const {
    std::ifstream in(dir + "/models/" + name);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
};

// A WebSocket client on its own I/O thread that records every message.
class StreamClient {
 public:
  using Ws = websocketpp::client<websocketpp::config::asio_client>;

  explicit StreamClient(const std::string& uri) {
    ws_.clear_access_channels(websocketpp::log::alevel::all);
    ws_.clear_error_channels(websocketpp::log::elevel::all);
    ws_.init_asio();
    ws_.set_open_handler([this](websocketpp::connection_hdl) { set([this] { open_ = true; }); });
    ws_.set_fail_handler([this](websocketpp::connection_hdl h) {
      auto con = ws_.get_con_from_hdl(h);
      const int code = con->get_response().get_status_code();
      const std::string body = con->get_response().get_body();
      set([&] {
        failed_ = true;
        http_status_ = code;
        fail_body_ = body;
      });
    });
    ws_.set_close_handler([this](websocketpp::connection_hdl) { set([this] { closed_ = true; }); });
    ws_.set_message_handler([this](websocketpp::connection_hdl, Ws::message_ptr m) {
      const bool binary = m->get_opcode() == websocketpp::frame::opcode::binary;
      std::string payload = m->get_payload();
      set([&] {
        if (binary) frames_.push_back(std::move(payload));
        else texts_.push_back(std::move(payload));
        order_.push_back(binary);
      });
    });
    websocketpp::lib::error_code ec;
    con_ = ws_.get_connection(uri, ec);
    if (ec) {
      failed_ = true;
      return;
    }
    ws_.connect(con_);
    thread_ = std::thread([this] { ws_.run(); });
  }
  ~StreamClient() {
    close();
    if (thread_.joinable()) thread_.join();
  }
  void send(const std::string& text) {
    websocketpp::lib::error_code ec;
    ws_.send(con_->get_handle(), text, websocketpp::frame::opcode::text, ec);
  }
  void close() {
    websocketpp::lib::error_code ec;
    bool was_open = false;
    {
      std::lock_guard<std::mutex> l(m_);
      was_open = open_ && !closed_;
    }
    if (was_open) ws_.close(con_->get_handle(), websocketpp::close::status::normal, "bye", ec);
  }
  // Waits until `done` holds (checked under the lock) or the timeout passes.
  bool waitFor(const std::function<bool()>& done, double seconds = 20) {
    std::unique_lock<std::mutex> l(m_);
    return cv_.wait_for(l, std::chrono::duration<double>(seconds), done);
  }
  bool hasText(const std::string& type) const {
    for (const auto& t : texts_)
      if (t.find("\"type\":\"" + type + "\"") != std::string::npos) return true;
    return false;
  }
  // Copies, under the lock.
  std::vector<std::string> texts() {
    std::lock_guard<std::mutex> l(m_);
    return texts_;
  }
  std::vector<std::string> frames() {
    std::lock_guard<std::mutex> l(m_);
    return frames_;
  }
  std::vector<bool> order() {
    std::lock_guard<std::mutex> l(m_);
    return order_;
  }
  std::size_t frameCount() {
    std::lock_guard<std::mutex> l(m_);
    return frames_.size();
  }
  bool failed() {
    std::lock_guard<std::mutex> l(m_);
    return failed_;
  }
  int httpStatus() {
    std::lock_guard<std::mutex> l(m_);
    return http_status_;
  }
  std::string failBody() {
    std::lock_guard<std::mutex> l(m_);
    return fail_body_;
  }

  // Guarded state for waitFor predicates (read them only inside one).
  bool open_ = false, closed_ = false, failed_ = false;
  int http_status_ = 0;
  std::string fail_body_;
  std::vector<std::string> texts_, frames_;
  std::vector<bool> order_;  // per message: true = binary

 private:
  template <class F>
  void set(F f) {
    {
      std::lock_guard<std::mutex> l(m_);
      f();
    }
    cv_.notify_all();
  }
  Ws ws_;
  Ws::connection_ptr con_;
  std::thread thread_;
  std::mutex m_;
  std::condition_variable cv_;
};

// The header and coordinates of a binary frame (docs/streaming.md).
struct DecodedFrame {
  std::uint32_t kind = 0, index = 0;
  double t = 0;
  std::vector<float> q;
};
inline DecodedFrame decodeFrame(const std::string& b) {
  DecodedFrame f;
  std::memcpy(&f.kind, b.data(), 4);
  std::memcpy(&f.index, b.data() + 4, 4);
  std::memcpy(&f.t, b.data() + 8, 8);
  f.q.resize((b.size() - 16) / 4);
  std::memcpy(f.q.data(), b.data() + 16, 4 * f.q.size());
  return f;
}

}  // namespace flexmbd::server::testing
