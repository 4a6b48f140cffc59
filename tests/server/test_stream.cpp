// The WebSocket stream of `flexmbd serve` against a real server on loopback
// (interfaces.md section 4, docs/streaming.md): the scene message first, then binary frames
// with increasing t whose coordinates are the run's own (checked against its sensor results),
// live following and replay, playback control, a stalled client that stalls nobody, live
// model runs, and handshake errors.
#include "live_server.h"
#include "test_models.h"

#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>

#include <cmath>
#include <nlohmann/json.hpp>

namespace flexmbd::server {
namespace {

using nlohmann::json;
using testing::decodeFrame;
using testing::LiveServer;
using testing::StreamClient;

const std::string kPendulum = testing::pendulum();

// One body of each formulation: a rigid ball, a modal beam, an ANCF cable and an ANCF plate.
const char* kMixed = R"J({"name": "mixed",
  "bodies": [
    {"name": "ball", "type": "rigid", "mass": 1, "inertia": [0.01, 0.01, 0.01], "position": [0, 0, -1],
     "shape": {"type": "box", "size": [0.1, 0.2, 0.3]}},
    {"name": "arm", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0],
     "section": {"shape": "rectangle", "width": 0.02, "height": 0.01},
     "material": {"density": 7800, "youngs_modulus": 2e11},
     "formulation": {"type": "modal", "modes": 3, "fe_elements": 8}},
    {"name": "rope", "type": "beam", "from": [0, 1, 0], "to": [2, 1, 0],
     "section": {"shape": "circle", "diameter": 0.01},
     "material": {"density": 7800, "youngs_modulus": 2e11},
     "formulation": {"type": "ancf-cable", "elements": 4}},
    {"name": "sheet", "type": "plate", "origin": [0, 2, 0], "u": [0.4, 0, 0], "v": [0, 0.3, 0],
     "thickness": 0.002, "material": {"density": 7800, "youngs_modulus": 2e11},
     "formulation": {"type": "ancf-plate", "elements": [2, 3]}}],
  "joints": [
    {"name": "hang", "type": "spherical", "a": {"body": "ball"}, "b": {"body": "ground"}},
    {"name": "root", "type": "fixed", "a": {"body": "arm", "s": 0}, "b": {"body": "ground"}},
    {"name": "tie", "type": "spherical", "a": {"body": "rope", "s": 0}, "b": {"body": "ground"}},
    {"name": "pin", "type": "spherical", "a": {"body": "sheet", "uv": [0, 0]}, "b": {"body": "ground"}}],
  "solver": {"t_end": 0.01, "integrator": "hht", "step": 1e-3}})J";

// A cable of 200 elements: 1206 coordinates, 4840-byte frames, 2001 of them.
std::string bigCable() {
  return R"J({"name": "cable",
  "bodies": [{"name": "rope", "type": "beam", "from": [0, 0, 0], "to": [2, 0, 0],
     "section": {"shape": "circle", "diameter": 0.01},
     "material": {"density": 7800, "youngs_modulus": 2e9},
     "formulation": {"type": "ancf-cable", "elements": 200}}],
  "joints": [{"name": "tie", "type": "spherical", "a": {"body": "rope", "s": 0}, "b": {"body": "ground"}}],
  "solver": {"t_end": 2.0, "integrator": "hht", "step": 1e-3}})J";
}

std::string startRun(httplib::Client& c, const json& body) {
  auto r = c.Post("/api/runs", body.dump(), "application/json");
  EXPECT_TRUE(r && r->status == 202) << (r ? r->body : "no reply");
  return r && r->status == 202 ? json::parse(r->body)["id"].get<std::string>() : "";
}

std::string runStatus(httplib::Client& c, const std::string& id) {
  auto r = c.Get(("/api/runs/" + id).c_str());
  return r ? json::parse(r->body)["status"].get<std::string>() : "";
}

bool waitDone(httplib::Client& c, const std::string& id) {
  for (int i = 0; i < 3000; ++i) {
    const std::string s = runStatus(c, id);
    if (s == "done" || s == "failed" || s == "cancelled") return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

std::string uri(const LiveServer& s, const std::string& query) {
  return "ws://127.0.0.1:" + std::to_string(s.ws_port) + "/stream?" + query;
}

json lastOf(const std::vector<std::string>& texts, const std::string& type) {
  for (auto it = texts.rbegin(); it != texts.rend(); ++it) {
    const json j = json::parse(*it);
    if (j["type"] == type) return j;
  }
  return json();
}

TEST(Stream, SceneFirstThenEveryFrameWithIncreasingTimeAndTheRunsCoordinates) {
  LiveServer s;
  s.writeModel("pend", kPendulum);
  httplib::Client c("127.0.0.1", s.port);
  const std::string id = startRun(c, {{"model", "pend"}});
  ASSERT_TRUE(waitDone(c, id));
  // Connected after the run ended: the scene, then its recorded frames (replay), by default
  // as fast as the client reads.
  StreamClient client(uri(s, "run=" + id));
  ASSERT_TRUE(client.waitFor([&] { return client.hasText("end"); })) << "no end message";
  const auto order = client.order();
  ASSERT_FALSE(order.empty());
  EXPECT_FALSE(order[0]) << "the first message is the scene (text)";
  const auto texts = client.texts();
  const json scene = json::parse(texts[0]);
  EXPECT_EQ(scene["type"], "scene");
  EXPECT_EQ(scene["run"], id);
  ASSERT_EQ(scene["bodies"].size(), 1u);
  const json& ball = scene["bodies"][0];
  EXPECT_EQ(ball["formulation"], "rigid");
  EXPECT_EQ(ball["shape"]["type"], "sphere");
  const int at = ball["pose"]["position"], qat = ball["pose"]["quaternion"];
  EXPECT_EQ(scene["frame"]["coordinates"], 7);
  EXPECT_EQ(scene["frame"]["bytes"], 16 + 4 * 7);  // the wire size of a frame

  // Reference: the run's own sensor results (the ball's centre), row by row.
  const json result = json::parse(c.Get(("/api/runs/" + id + "/result").c_str())->body);
  const auto& tx = result["t"];
  const auto frames = client.frames();
  ASSERT_EQ(frames.size(), tx.size());
  double last_t = -1;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    ASSERT_EQ(frames[i].size(), 44u);
    const auto f = decodeFrame(frames[i]);
    EXPECT_EQ(f.kind, 1u);
    EXPECT_EQ(f.index, i);
    EXPECT_GT(f.t, last_t);
    last_t = f.t;
    EXPECT_DOUBLE_EQ(f.t, tx[i].get<double>());
    EXPECT_NEAR(f.q[at], result["ball.x"][i].get<double>(), 1e-6);
    EXPECT_NEAR(f.q[at + 2], result["ball.z"][i].get<double>(), 1e-6);
    const double qn = std::sqrt(f.q[qat] * f.q[qat] + f.q[qat + 1] * f.q[qat + 1] +
                                f.q[qat + 2] * f.q[qat + 2] + f.q[qat + 3] * f.q[qat + 3]);
    EXPECT_NEAR(qn, 1.0, 1e-6);
  }
  const json end = lastOf(client.texts(), "end");
  EXPECT_EQ(end["status"], "done");
  EXPECT_EQ(end["sent"], frames.size());
  EXPECT_EQ(end["dropped"], 0);
  client.send(R"({"cmd": "status"})");
  ASSERT_TRUE(client.waitFor([&] { return client.hasText("status"); }));
  EXPECT_EQ(lastOf(client.texts(), "status")["speed"], "max");
}

TEST(Stream, TheSceneDescribesEveryFormulationAndTheFirstFrameIsTheReferenceShape) {
  LiveServer s;
  httplib::Client c("127.0.0.1", s.port);
  const std::string id = startRun(c, {{"model", json::parse(kMixed)}});
  ASSERT_TRUE(waitDone(c, id));
  EXPECT_EQ(runStatus(c, id), "done");
  StreamClient client(uri(s, "run=" + id + "&speed=max"));
  ASSERT_TRUE(client.waitFor([&] { return client.hasText("end"); }));
  const json scene = json::parse(client.texts()[0]);
  std::map<std::string, json> bodies;
  int total = 0;
  for (const auto& b : scene["bodies"]) {
    EXPECT_EQ(b["offset"], total) << b["name"];  // the bodies tile q in order
    total += b["size"].get<int>();
    bodies[b["name"]] = b;
  }
  EXPECT_EQ(scene["frame"]["coordinates"], total);
  const auto f0 = decodeFrame(client.frames().at(0));
  ASSERT_EQ(static_cast<int>(f0.q.size()), total);

  EXPECT_EQ(bodies["ball"]["shape"]["type"], "box");
  // Modal beam: pose, 3 modes at 9 display nodes, in order along the beam; at t = 0 the
  // nodes (frame pose + u0, modal coordinates zero) lie on the beam's line from (0,0,0) to (1,0,0).
  const json& arm = bodies["arm"];
  EXPECT_EQ(arm["formulation"], "modal");
  EXPECT_EQ(arm["modes"], 3);
  const std::size_t nodes = arm["nodes"].size();
  EXPECT_EQ(nodes, 9u);
  ASSERT_EQ(arm["phi"].size(), 3u);
  EXPECT_EQ(arm["phi"][0].size(), 3 * nodes);
  EXPECT_EQ(arm["line"].size(), nodes);
  const int pa = arm["pose"]["position"], qa = arm["pose"]["quaternion"], ma = arm["modal_coordinates"];
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(f0.q[ma + k], 0.0, 1e-6);
  const double w = f0.q[qa], x = f0.q[qa + 1], y = f0.q[qa + 2], z = f0.q[qa + 3];
  const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  double first = 1e9, last = -1e9;
  for (const auto& n : arm["nodes"]) {
    double p[3];
    for (int i = 0; i < 3; ++i)
      p[i] = f0.q[pa + i] + R[i][0] * n[0].get<double>() + R[i][1] * n[1].get<double>() +
             R[i][2] * n[2].get<double>();
    EXPECT_NEAR(p[1], 0.0, 1e-6);
    EXPECT_NEAR(p[2], 0.0, 1e-6);
    first = std::min(first, p[0]);
    last = std::max(last, p[0]);
  }
  EXPECT_NEAR(first, 0.0, 1e-6);
  EXPECT_NEAR(last, 1.0, 1e-6);
  // ANCF cable: 5 nodes of [r, r_x], node k at (0.5 k, 1, 0), tangent (1, 0, 0).
  const json& rope = bodies["rope"];
  EXPECT_EQ(rope["nodes"], 5);
  EXPECT_EQ(rope["coordinates_per_node"], 6);
  EXPECT_DOUBLE_EQ(rope["element_length"].get<double>(), 0.5);
  const int ro = rope["offset"];
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(f0.q[ro + 6 * k], 0.5 * k, 1e-6);
    EXPECT_NEAR(f0.q[ro + 6 * k + 1], 1.0, 1e-6);
    EXPECT_NEAR(f0.q[ro + 6 * k + 3], 1.0, 1e-6);
  }
  // ANCF plate: a 3 x 4 grid of 12-coordinate nodes, u fastest.
  const json& sheet = bodies["sheet"];
  EXPECT_EQ(sheet["grid"], json::array({3, 4}));
  EXPECT_EQ(sheet["size"], 12 * 12);
  const int so = sheet["offset"];
  EXPECT_NEAR(f0.q[so + 12 * 1], 0.2, 1e-6);       // node (1, 0)
  EXPECT_NEAR(f0.q[so + 12 * 3 + 1], 2.1, 1e-6);   // node (0, 1)
}

TEST(Stream, AClientFollowsARunningRunLiveAndIsToldWhenItEnds) {
  LiveServer s;
  s.writeModel("pend", kPendulum);
  httplib::Client c("127.0.0.1", s.port);
  const std::string id =
      startRun(c, {{"model", "pend"}, {"set", {{"solver.t_end", 1e4}, {"solver.output_step", 1e-2}}}});
  StreamClient client(uri(s, "run=" + id + "&speed=max"));
  ASSERT_TRUE(client.waitFor([&] { return client.frames_.size() >= 20; }));
  EXPECT_EQ(runStatus(c, id), "running");
  EXPECT_FALSE(client.hasText("end"));
  ASSERT_EQ(c.Delete(("/api/runs/" + id).c_str())->status, 200);
  ASSERT_TRUE(client.waitFor([&] { return client.hasText("end"); }));
  const json end = lastOf(client.texts(), "end");
  EXPECT_EQ(end["status"], "cancelled");
  // Every recorded frame reached it, in order.
  const auto frames = client.frames();
  EXPECT_EQ(end["frames"], frames.size());
  for (std::size_t i = 1; i < frames.size(); ++i)
    EXPECT_EQ(decodeFrame(frames[i]).index, decodeFrame(frames[i - 1]).index + 1);
}

TEST(Stream, PlaybackCanBePacedPausedResumedSpedUpRestartedAndSought) {
  LiveServer s;
  s.writeModel("pend", kPendulum);
  httplib::Client c("127.0.0.1", s.port);
  const std::string id = startRun(c, {{"model", "pend"}, {"set", {{"solver.t_end", 2.0}}}});
  ASSERT_TRUE(waitDone(c, id));
  // Real time: 2 s of motion cannot all arrive within the first 0.3 s.
  StreamClient client(uri(s, "run=" + id + "&speed=1"));
  ASSERT_TRUE(client.waitFor([&] { return client.frames_.size() >= 3; }, 10));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  client.send(R"({"cmd": "pause"})");
  ASSERT_TRUE(client.waitFor([&] { return client.hasText("status"); }));
  json st = lastOf(client.texts(), "status");
  EXPECT_EQ(st["paused"], true);
  EXPECT_EQ(st["speed"], 1.0);
  EXPECT_LT(st["t"].get<double>(), 1.5) << st;
  EXPECT_GT(st["t"].get<double>(), 0.05) << st;
  const std::size_t paused_at = client.frameCount();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(client.frameCount(), paused_at) << "frames arrived while paused";
  // As fast as possible: the rest arrives, then the end.
  client.send(R"({"cmd": "speed", "value": "max"})");
  client.send(R"({"cmd": "resume"})");
  ASSERT_TRUE(client.waitFor([&] { return client.hasText("end"); }));
  EXPECT_EQ(client.frameCount(), 201u);
  // Restart replays from the first frame; seek jumps to t.
  client.send(R"({"cmd": "restart"})");
  ASSERT_TRUE(client.waitFor([&] { return client.frames_.size() >= 402; }));
  EXPECT_EQ(decodeFrame(client.frames()[201]).index, 0u);
  client.send(R"({"cmd": "pause"})");
  client.send(R"({"cmd": "seek", "t": 1.5})");
  client.send(R"({"cmd": "resume"})");
  ASSERT_TRUE(client.waitFor([&] { return client.frames_.size() >= 403; }));
  const auto f = decodeFrame(client.frames()[402]);
  EXPECT_NEAR(f.t, 1.5, 1e-9);
  // Commands it does not know get an error message, not a disconnect.
  client.send(R"({"cmd": "rewind"})");
  client.send("not json");
  client.send(R"({"cmd": "speed", "value": -2})");
  ASSERT_TRUE(client.waitFor([&] {
    int errors = 0;
    for (const auto& t : client.texts_) errors += t.find("\"type\":\"error\"") != std::string::npos;
    return errors == 3;
  }));
  client.send(R"({"cmd": "status"})");
  EXPECT_TRUE(client.waitFor([&] { return client.texts_.back().find("\"status\"") != std::string::npos; }));
}

// A client that completes the handshake and then does not read.
struct StalledClient {
  int fd = -1;
  StalledClient(int port, const std::string& resource) {
    fd = socket(AF_INET, SOCK_STREAM, 0);
    int small = 4096;
    setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return;
    const std::string req = "GET " + resource + " HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\n"
                            "Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                            "Sec-WebSocket-Version: 13\r\n\r\n";
    (void)!write(fd, req.data(), req.size());
    // The 101 response, byte by byte up to its blank line (frames follow it).
    std::string head;
    char ch;
    while (head.find("\r\n\r\n") == std::string::npos && read(fd, &ch, 1) == 1) head += ch;
    upgraded = head.find(" 101 ") != std::string::npos;
  }
  ~StalledClient() {
    if (fd >= 0) ::close(fd);
  }
  bool readAll(std::size_t n, std::string& buf) {
    while (buf.size() < n) {
      pollfd p{fd, POLLIN, 0};
      if (poll(&p, 1, 20000) <= 0) return false;
      char tmp[65536];
      const ssize_t k = read(fd, tmp, sizeof tmp);
      if (k <= 0) return false;
      buf.append(tmp, static_cast<std::size_t>(k));
    }
    return true;
  }
  // Reads messages until the "end" text; counts binary frames, keeps the texts.
  bool drain(std::size_t& binaries, std::vector<std::string>& texts) {
    std::string buf;
    std::size_t at = 0;
    for (;;) {
      if (!readAll(at + 2, buf)) return false;
      const int op = buf[at] & 0x0f;
      std::size_t len = static_cast<unsigned char>(buf[at + 1]) & 0x7f, hdr = 2;
      if (len == 126) {
        if (!readAll(at + 4, buf)) return false;
        len = (static_cast<unsigned char>(buf[at + 2]) << 8) | static_cast<unsigned char>(buf[at + 3]);
        hdr = 4;
      } else if (len == 127) {
        if (!readAll(at + 10, buf)) return false;
        len = 0;
        for (int i = 0; i < 8; ++i) len = (len << 8) | static_cast<unsigned char>(buf[at + 2 + i]);
        hdr = 10;
      }
      if (!readAll(at + hdr + len, buf)) return false;
      if (op == 2) ++binaries;
      if (op == 1) {
        texts.push_back(buf.substr(at + hdr, len));
        if (texts.back().find("\"type\":\"end\"") != std::string::npos) return true;
      }
      at += hdr + len;
    }
  }
  bool upgraded = false;
};

TEST(Stream, AStalledClientLosesFramesItIsToldAboutAndStallsNobody) {
  StreamOptions so;
  so.max_queue_bytes = 64 << 10;
  LiveServer s({}, so);
  httplib::Client c("127.0.0.1", s.port);
  const std::string id = startRun(c, {{"model", json::parse(bigCable())}});
  // Paced 100x real time, and never reading while the run goes on.
  StalledClient stalled(s.ws_port, "/stream?run=" + id + "&speed=100");
  ASSERT_TRUE(stalled.upgraded);
  // A second client, as fast as it reads, gets every frame and the end meanwhile.
  StreamClient fast(uri(s, "run=" + id + "&speed=max"));
  ASSERT_TRUE(fast.waitFor([&] { return fast.hasText("end"); }, 120));
  EXPECT_EQ(fast.frameCount(), 2001u);
  EXPECT_EQ(lastOf(fast.texts(), "end")["dropped"], 0);
  EXPECT_EQ(runStatus(c, id), "done");  // the solver finished while one client stalled
  // Now it reads: the frames it got and the ones it was told it lost add up to the run's.
  std::size_t binaries = 0;
  std::vector<std::string> texts;
  ASSERT_TRUE(stalled.drain(binaries, texts));
  const json end = json::parse(texts.back());
  EXPECT_EQ(end["frames"], 2001);
  EXPECT_GT(end["dropped"].get<int>(), 0) << "the stalled client lost nothing: the test did not stall it";
  EXPECT_EQ(binaries + end["dropped"].get<std::size_t>(), 2001u);
  EXPECT_EQ(end["sent"], binaries);
  bool told = false;
  for (const auto& t : texts) told = told || t.find("\"type\":\"dropped\"") != std::string::npos;
  EXPECT_TRUE(told) << "no dropped notice";
}

TEST(Stream, AModelCanBeRunLiveForViewingAndStopsWhenItsClientLeaves) {
  LiveServer s;
  s.writeModel("pend", testing::pendulum(1e4));
  httplib::Client c("127.0.0.1", s.port);
  std::string id;
  {
    StreamClient client(uri(s, "model=pend&speed=max"));
    ASSERT_TRUE(client.waitFor([&] { return client.frames_.size() >= 10; }));
    id = json::parse(client.texts()[0])["run"];
    EXPECT_EQ(runStatus(c, id), "running");
  }
  bool cancelled = false;
  for (int i = 0; i < 500 && !cancelled; ++i) {
    cancelled = runStatus(c, id) == "cancelled";
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(cancelled);
}

TEST(Stream, HandshakesThatCannotStreamAreRefusedWithAReason) {
  StreamOptions so;
  so.max_clients = 2;
  LiveServer s({}, so);
  s.writeModel("pend", kPendulum);
  httplib::Client c("127.0.0.1", s.port);
  const std::string id = startRun(c, {{"model", "pend"}});
  ASSERT_TRUE(waitDone(c, id));
  const std::string base = "ws://127.0.0.1:" + std::to_string(s.ws_port);
  struct Case {
    std::string url;
    int status;
  };
  for (const Case& k : {Case{base + "/stream?run=r404", 404}, Case{base + "/elsewhere?run=" + id, 404},
                        Case{base + "/stream", 400}, Case{base + "/stream?run=" + id + "&speed=fast", 400},
                        Case{base + "/stream?model=nothing", 404}}) {
    StreamClient bad(k.url);
    ASSERT_TRUE(bad.waitFor([&] { return bad.failed_ || bad.open_; })) << k.url;
    EXPECT_TRUE(bad.failed()) << k.url;
    EXPECT_EQ(bad.httpStatus(), k.status) << k.url;
    EXPECT_NE(bad.failBody().find("error"), std::string::npos) << k.url;
  }
  // The client limit: the third gets 503 while two are connected.
  StreamClient a(uri(s, "run=" + id)), b(uri(s, "run=" + id));
  ASSERT_TRUE(a.waitFor([&] { return a.open_; }));
  ASSERT_TRUE(b.waitFor([&] { return b.open_; }));
  StreamClient third(uri(s, "run=" + id));
  ASSERT_TRUE(third.waitFor([&] { return third.failed_ || third.open_; }));
  EXPECT_EQ(third.httpStatus(), 503);
  EXPECT_NE(third.failBody().find("too many"), std::string::npos) << third.failBody();
}

}  // namespace
}  // namespace flexmbd::server
