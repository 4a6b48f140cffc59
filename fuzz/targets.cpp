// Core headers (Eigen) come before the server's: glibc's <resolv.h> defines _res (DEVELOPERS.md).
#include "targets.h"

#include "bodies/modal/modes_file.h"
#include "io/csv.h"
#include "io/frd_io.h"
#include "io/model_io_reader.h"
#include "io/model_writer.h"
#include "io/modes_file_io.h"
#include "math/expression.h"
#include "model_loader.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "rest.h"
#include "runs.h"
#include "stream.h"

namespace flexmbd::fuzz {

namespace {

std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

void require(bool ok, const std::string& what) {
  if (!ok) throw Violation(what);
}

std::string firstIssue(const std::vector<spec::Issue>& issues) {
  if (issues.empty()) return "";
  return issues[0].path + ": " + issues[0].message;
}

// Equal as numbers read back: the same value, or both NaN.
bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

}  // namespace

Outcome model(const std::uint8_t* data, std::size_t size) {
  // 32 MB: enough for every seed model, small enough that an input cannot exhaust memory.
  const SizeLimits limits{32e6, "the fuzz harness"};
  LoadedModel loaded = loadModel(text(data, size), FLEXMBD_MODELS_DIR, {}, Compile::Yes, limits);
  if (!loaded.ok()) return {false, firstIssue(loaded.issues)};
  require(loaded.sim != nullptr, "a model that loaded has no simulation");
  // parseModel(writeModel(m)) gives m back (model_writer.h): the text written must load.
  const std::string written = io::writeModel(loaded.spec);
  const LoadedModel again = loadModel(written, FLEXMBD_MODELS_DIR, {}, Compile::No, limits);
  require(again.ok(), "the model written back does not load: " + firstIssue(again.issues));
  return {true, ""};
}

Outcome modes(const std::uint8_t* data, std::size_t size) {
  spec::ModesData d;
  const std::vector<spec::Issue> issues = io::parseModesFile(text(data, size), d);
  if (!issues.empty()) return {false, firstIssue(issues)};
  try {
    basisFromModesData(d, 2);
  } catch (const std::invalid_argument& e) {
    return {false, std::string("basis: ") + e.what()};
  }
  return {true, ""};
}

Outcome frd(const std::uint8_t* data, std::size_t size) {
  spec::ModesData d;
  const std::vector<spec::Issue> issues = io::modesDataFromFrd(text(data, size), "fuzz.frd", 7850, {}, d);
  if (!issues.empty()) return {false, firstIssue(issues)};
  try {
    const ModalBasis b = basisFromModesData(
        d, 1, [](double s, double) { return Eigen::Vector3d(s - 0.5, 0, 0); });
    b.at(0.0, -1);
  } catch (const std::invalid_argument& e) {
    return {false, std::string("basis: ") + e.what()};
  }
  return {true, ""};
}

Outcome expression(const std::uint8_t* data, std::size_t size) {
  if (size > io::detail::kMaxExpressionLength) return {false, "longer than the reader accepts"};
  const std::string source = text(data, size);
  const std::string problem = Expression::check(source);
  if (!problem.empty()) {
    // Refused: the constructor throws, or the value at t = 0 is not finite.
    bool refused = false;
    try {
      Expression e(source);
      refused = !std::isfinite(e(0.0));
    } catch (const std::invalid_argument&) {
      refused = true;
    }
    require(refused, "check() refused '" + source + "' but it compiles to a finite value");
    return {false, problem};
  }
  Expression e(source);
  Expression copy(e);
  Expression assigned("0");
  assigned = e;
  // Each copy evaluates on its own parser: the same text gives the same values.
  for (const double t : {0.0, 1e-3, 0.5, -2.0, 1e6}) {
    const double v = e(t);
    require(same(v, copy(t)) && same(v, assigned(t)), "a copy of '" + source + "' differs");
    e.dt(t);
    e.dt2(t);
  }
  return {true, ""};
}

Outcome csv(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> columns;
  std::vector<double> t;
  std::vector<std::vector<double>> rows;
  std::string problem;
  if (!io::readCsv(text(data, size), columns, t, rows, problem)) return {false, problem};
  require(rows.size() == t.size(), "not one time per row");
  for (const auto& r : rows) require(r.size() == columns.size(), "a row has the wrong size");
  // What CsvWriter writes reads back to the same numbers.
  std::ostringstream out;
  io::CsvWriter writer(out);
  writer.header(columns);
  for (std::size_t i = 0; i < rows.size(); ++i) writer.row(t[i], rows[i]);
  std::vector<std::string> columns2;
  std::vector<double> t2;
  std::vector<std::vector<double>> rows2;
  require(io::readCsv(out.str(), columns2, t2, rows2, problem), "written CSV does not read: " + problem);
  require(columns2 == columns && t2.size() == t.size(), "written CSV reads back differently");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    require(same(t2[i], t[i]), "a time reads back differently");
    for (std::size_t j = 0; j < columns.size(); ++j)
      require(same(rows2[i][j], rows[i][j]), "a value reads back differently");
  }
  return {true, ""};
}

Outcome stream(const std::uint8_t* data, std::size_t size) {
  server::Control c;
  std::string error;
  if (!server::parseControl(text(data, size), c, error)) {
    require(!error.empty(), "a refused command without a message");
    return {false, error};
  }
  using Cmd = server::Control::Cmd;
  if (c.cmd == Cmd::speed) require(c.value >= 0 && !std::isnan(c.value), "a speed below 0 or NaN");
  if (c.cmd == Cmd::seek) require(!std::isnan(c.value), "a seek time that is NaN");
  return {true, ""};
}

// ---- REST: a real server in this process --------------------------------------------------

namespace {

namespace fs = std::filesystem;

// The server, started once: its folders are <root>/outside/{models,web}, so that a path that
// escapes models/ by one or two levels lands inside <root>, where it is seen.
struct LiveRest {
  std::string root, outside, models;
  std::unique_ptr<server::RunManager> runs;
  std::unique_ptr<server::RestServer> rest;
  std::thread thread;
  std::atomic<bool> serving{true};
  int port = -1;
  std::map<std::string, std::string> seed_models;  // file name -> text

  LiveRest() {
    char dir[] = "/tmp/flexmbd-fuzz-rest-XXXXXX";
    require(mkdtemp(dir) != nullptr, "cannot make a temporary folder");
    root = dir;
    outside = root + "/outside";
    models = outside + "/models";
    fs::create_directories(models);
    fs::create_directories(outside + "/web");
    std::ofstream(outside + "/web/index.html") << "<html>flexmbd</html>";
    for (const char* name : {"pendulum.json", "slider-crank.json"}) {
      seed_models[name] = readText(std::string(FLEXMBD_MODELS_DIR) + "/" + name);
    }
    restoreModels();
    // Small limits: one worker, few runs kept, small models (an input cannot exhaust memory).
    server::RunLimits limits;
    limits.workers = 1;
    limits.max_queued = 4;
    limits.max_kept = 8;
    limits.max_batches_kept = 2;
    limits.max_result_values = 1 << 16;
    limits.max_frame_bytes = 1 << 20;
    limits.max_kept_bytes = 16 << 20;
    runs = std::make_unique<server::RunManager>(limits);
    server::ServerOptions o;
    o.port = 0;
    o.ws_port = 0;
    o.models = models;
    o.web = outside + "/web";
    o.max_body = 1 << 20;
    o.max_model_bytes = 32e6;
    o.runs = limits;
    rest = std::make_unique<server::RestServer>(o, *runs);
    port = rest->bind();
    require(port > 0, "the REST server cannot bind");
    thread = std::thread([this] {
      rest->serve();
      serving = false;
    });
  }
  ~LiveRest() {
    runs->shutdown();
    rest->stop();
    thread.join();
    std::error_code ec;
    fs::remove_all(root, ec);
  }

  // Sends `request` and reads the answer: until its headers and Content-Length bytes have
  // come, the server closes, or nothing comes for 1 s (an incomplete request: httplib waits
  // for the rest). No half-close: httplib writes no answer to a peer that has shut down.
  std::string exchange(const std::string& request) const {
    const int s = socket(AF_INET, SOCK_STREAM, 0);
    require(s >= 0, "no socket");
    timeval wait{1, 0};
    setsockopt(s, SOL_SOCKET, SO_RCVTIMEO, &wait, sizeof wait);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<unsigned short>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const bool connected = connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    std::string reply;
    if (connected) {
      std::size_t sent = 0;
      while (sent < request.size()) {
        const ssize_t n = send(s, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
        if (n <= 0) break;  // the server may close early (a bad request line)
        sent += static_cast<std::size_t>(n);
      }
      char buf[65536];
      for (ssize_t n; !complete(reply) && (n = recv(s, buf, sizeof buf, 0)) > 0;)
        reply.append(buf, static_cast<std::size_t>(n));
    }
    close(s);
    require(connected, "the REST server does not accept connections");
    return reply;
  }

  // Headers and as many body bytes as Content-Length says (0 without it).
  static bool complete(const std::string& reply) {
    const auto end = reply.find("\r\n\r\n");
    if (end == std::string::npos) return false;
    std::size_t length = 0;
    const auto at = reply.find("Content-Length: ");
    if (at != std::string::npos && at < end) length = std::strtoul(reply.c_str() + at + 16, nullptr, 10);
    return reply.size() >= end + 4 + length;
  }

  static std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  // Each input starts from the seed models: others removed, changed ones written again.
  void restoreModels() const {
    for (const auto& e : fs::directory_iterator(models))
      if (!seed_models.count(e.path().filename().string())) fs::remove_all(e.path());
    for (const auto& [name, content] : seed_models)
      if (readText(models + "/" + name) != content)
        std::ofstream(models + "/" + name, std::ios::binary) << content;
  }

  // Nothing but outside/ in root, nothing but models/ and web/ in outside/, web/ untouched,
  // only files in models/.
  void checkFolders() const {
    for (const auto& e : fs::directory_iterator(root))
      require(e.path() == outside, "a file appeared outside the models folder: " + e.path().string());
    for (const auto& e : fs::directory_iterator(outside))
      require(e.path().filename() == "models" || e.path().filename() == "web",
              "a file appeared outside the models folder: " + e.path().string());
    for (const auto& e : fs::directory_iterator(outside + "/web"))
      require(e.path().filename() == "index.html", "a file appeared in web/: " + e.path().string());
    for (const auto& e : fs::directory_iterator(models))
      require(e.is_regular_file(), "not a file in models/: " + e.path().string());
  }
};

}  // namespace

Outcome rest(const std::uint8_t* data, std::size_t size) {
  static LiveRest server;
  const std::string reply = server.exchange(text(data, size));
  require(server.serving, "the REST server stopped serving");
  server.checkFolders();
  server.restoreModels();
  const std::string status = reply.substr(0, reply.find("\r\n"));
  // A handler's exception is a 500 (rest.h): bad input must get a 4xx instead.
  require(status.rfind("HTTP/1.1 500", 0) != 0, "a 500 answer: " + reply.substr(0, 2000));
  return {status.rfind("HTTP/1.1 2", 0) == 0, status};
}

}  // namespace flexmbd::fuzz
