// server/access.cpp and its use by `flexmbd serve` (docs/server.md, "Access"): which
// addresses are loopback, tokens (generated, compared, read from a header), the count of
// requests in flight per client; against a real server on loopback: /api/ needs the token
// when one is set (static files do not), the WebSocket upgrade too, and a client above its
// limit gets 429 while another client is served and every answered request frees its place.
#include "access.h"

#include "live_server.h"
#include "test_models.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

namespace flexmbd::server {
namespace {

using nlohmann::json;
using testing::LiveServer;
using testing::StreamClient;

const std::string kToken = "0123456789abcdef0123456789abcdef";

// A raw HTTP connection from a chosen loopback source address (the server tells clients
// apart by address: 127.0.0.2 is another client than 127.0.0.1).
class RawClient {
 public:
  RawClient(int port, const char* from = "127.0.0.1") {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in src{};
    src.sin_family = AF_INET;
    inet_pton(AF_INET, from, &src.sin_addr);
    sockaddr_in dst{};
    dst.sin_family = AF_INET;
    dst.sin_port = htons(static_cast<unsigned short>(port));
    inet_pton(AF_INET, "127.0.0.1", &dst.sin_addr);
    ok_ = ::bind(fd_, reinterpret_cast<sockaddr*>(&src), sizeof src) == 0 &&
          ::connect(fd_, reinterpret_cast<sockaddr*>(&dst), sizeof dst) == 0;
  }
  ~RawClient() { ::close(fd_); }
  bool ok() const { return ok_; }
  void send(const std::string& bytes) {
    EXPECT_EQ(::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL), (ssize_t)bytes.size());
  }
  // One response: its headers and the Content-Length bytes of its body (or what came until
  // the server closed the connection), waiting at most 30 s.
  std::string response() {
    std::string out;
    char buf[4096];
    pollfd p{fd_, POLLIN, 0};
    while (::poll(&p, 1, 30000) > 0) {
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) break;
      out.append(buf, static_cast<std::size_t>(n));
      const auto end = out.find("\r\n\r\n");
      const auto length = out.find("Content-Length: ");
      if (end != std::string::npos && length != std::string::npos && length < end &&
          out.size() >= end + 4 + std::stoul(out.substr(length + 16)))
        break;
    }
    return out;
  }

 private:
  int fd_ = -1;
  bool ok_ = false;
};

int statusOf(const std::string& response) {
  return response.size() > 12 ? std::atoi(response.c_str() + 9) : 0;
}
std::string bodyOf(const std::string& response) {
  const auto at = response.find("\r\n\r\n");
  return at == std::string::npos ? "" : response.substr(at + 4);
}
std::string get(const std::string& path) {
  return "GET " + path + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n";
}

TEST(Access, LoopbackIsTheWhole127RangeIpv6LoopbackAndLocalhostOnly) {
  // Reference: RFC 1122 3.2.1.3 (127.0.0.0/8), RFC 4291 2.5.3 (::1) and 2.5.5.2 (IPv4-mapped).
  for (const char* a : {"127.0.0.1", "127.1.2.3", "127.255.255.255", "::1", "[::1]",
                        "::ffff:127.0.0.1", "localhost", "LocalHost"})
    EXPECT_TRUE(isLoopback(a)) << a;
  for (const char* a : {"0.0.0.0", "::", "128.0.0.1", "10.0.0.1", "192.168.1.2", "::ffff:10.0.0.1",
                        "example.org", "", "127.0.0.1.evil", "fe80::1"})
    EXPECT_FALSE(isLoopback(a)) << a;
}

TEST(Access, GeneratedTokensAreThirtyTwoHexCharactersAndDiffer) {
  // Reference: 16 bytes of /dev/urandom, hex-encoded; 20 draws of 128 bits never repeat.
  std::set<std::string> seen;
  for (int i = 0; i < 20; ++i) {
    const std::string t = generateToken();
    EXPECT_EQ(t.size(), 32u);
    EXPECT_EQ(t.find_first_not_of("0123456789abcdef"), std::string::npos) << t;
    seen.insert(t);
  }
  EXPECT_EQ(seen.size(), 20u);
}

TEST(Access, TokensMatchOnlyWholeAndBearerHeadersAreRead) {
  // Reference: RFC 6750 2.1 (the "Bearer" scheme, case-insensitive per RFC 7235).
  EXPECT_TRUE(sameToken(kToken, kToken));
  EXPECT_FALSE(sameToken(kToken.substr(0, 31), kToken));
  EXPECT_FALSE(sameToken(kToken + "0", kToken));
  EXPECT_FALSE(sameToken("", kToken));
  EXPECT_FALSE(sameToken("", ""));
  EXPECT_FALSE(sameToken("1123456789abcdef0123456789abcdef", kToken));
  EXPECT_EQ(bearerToken("Bearer abc"), "abc");
  EXPECT_EQ(bearerToken("bearer  abc "), "abc");
  EXPECT_EQ(bearerToken("Basic abc"), "");
  EXPECT_EQ(bearerToken("Bearer"), "");
  EXPECT_EQ(pageUrl("127.0.0.1", 8080, "t"), "http://127.0.0.1:8080/?token=t");
  EXPECT_EQ(pageUrl("::1", 8080, ""), "http://[::1]:8080/");
}

TEST(Access, TheLimiterCountsEachClientApartAndForgetsIdleOnes) {
  // Reference: the limit's definition (at most N in flight per address).
  auto limiter = std::make_shared<ClientLimiter>(2);
  EXPECT_TRUE(limiter->acquire("a"));
  EXPECT_TRUE(limiter->acquire("a"));
  EXPECT_FALSE(limiter->acquire("a"));
  EXPECT_TRUE(limiter->acquire("b"));
  EXPECT_EQ(limiter->inFlight("a"), 2u);
  limiter->release("a");
  EXPECT_TRUE(limiter->acquire("a"));
  limiter->release("a");
  limiter->release("a");
  limiter->release("b");
  { ClientSlot slot(limiter, "c"); EXPECT_TRUE(limiter->acquire("c")); limiter->release("c"); }
  EXPECT_EQ(limiter->clients(), 0u);
  EXPECT_FALSE(std::make_shared<ClientLimiter>(0)->acquire("a"));
}

TEST(Access, WithATokenTheApiNeedsItAndTheStaticPageDoesNot) {
  // Reference: docs/server.md, "Access" (header or ?token= on /api/; static files free).
  ServerOptions o;
  o.token = kToken;
  LiveServer s(o);
  httplib::Client c("127.0.0.1", s.port);
  auto r = c.Get("/api/config");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 401);
  EXPECT_NE(json::parse(r->body)["error"].get<std::string>().find("access token"), std::string::npos);
  EXPECT_EQ(c.Get("/api/models/../x")->status, 401);
  EXPECT_EQ(c.Get(("/api/config?token=" + kToken.substr(1)).c_str())->status, 401);
  EXPECT_EQ(c.Get("/api/config", {{"Authorization", "Bearer wrong"}})->status, 401);
  EXPECT_EQ(c.Put("/api/models/x", "{}", "application/json")->status, 401);
  EXPECT_EQ(c.Get("/api/config", {{"Authorization", "Bearer " + kToken}})->status, 200);
  EXPECT_EQ(c.Get(("/api/schema?token=" + kToken).c_str())->status, 200);
  r = c.Get("/index.html");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->body, "<html>flexmbd</html>");
  // Without a token (the loopback default) nothing is asked.
  LiveServer open;
  EXPECT_EQ(httplib::Client("127.0.0.1", open.port).Get("/api/config")->status, 200);
}

TEST(Access, WithATokenTheWebSocketUpgradeNeedsIt) {
  // Reference: docs/streaming.md (?token= on /stream; 401 at the handshake otherwise).
  ServerOptions o;
  o.token = kToken;
  StreamOptions so;
  so.token = kToken;
  LiveServer s(o, so);
  s.writeModel("pend", testing::pendulum(0.05));
  const std::string base = "ws://127.0.0.1:" + std::to_string(s.ws_port) + "/stream?model=pend";
  for (const std::string& bad : {base, base + "&token=", base + "&token=" + kToken + "x"}) {
    StreamClient client(bad);
    ASSERT_TRUE(client.waitFor([&] { return client.failed_; })) << bad;
    EXPECT_EQ(client.httpStatus(), 401) << bad;
    EXPECT_NE(client.failBody().find("access token"), std::string::npos);
  }
  StreamClient client(base + "&token=" + kToken);
  ASSERT_TRUE(client.waitFor([&] { return client.hasText("end"); })) << client.failBody();
  EXPECT_NE(client.texts()[0].find("\"type\":\"scene\""), std::string::npos);
}

TEST(Access, AboveItsLimitAClientGets429AndAnotherClientIsStillServed) {
  // Reference: docs/server.md, "Limits" (N in flight per client address, 429 above it).
  ServerOptions o;
  o.max_requests_per_client = 3;
  LiveServer s(o);
  // Three requests held in flight: their bodies are announced and not yet sent.
  const std::string put = "PUT /api/models/slow HTTP/1.1\r\nHost: x\r\nConnection: close\r\n"
                          "Content-Type: application/json\r\nContent-Length: 10\r\n\r\n{";
  std::vector<std::unique_ptr<RawClient>> held;
  for (int i = 0; i < 3; ++i) {
    held.push_back(std::make_unique<RawClient>(s.port));
    ASSERT_TRUE(held.back()->ok());
    held.back()->send(put);
  }
  // Until the server has counted all three, a probe may still pass (and frees its place).
  // For at most 4 s (httplib drops a body not sent within 5 s), pausing between probes so
  // that the server's threads run on a loaded machine (seen under ASan: 2000 back-to-back
  // probes in 2 s all passed).
  std::string refused;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(4);
  while (statusOf(refused) != 429 && std::chrono::steady_clock::now() < until) {
    RawClient probe(s.port);
    probe.send(get("/api/config"));
    refused = probe.response();
    if (statusOf(refused) != 429) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_EQ(statusOf(refused), 429) << refused;
  EXPECT_NE(refused.find("Retry-After: 1"), std::string::npos);
  EXPECT_NE(json::parse(bodyOf(refused))["error"].get<std::string>().find("limit 3"), std::string::npos);
  // k = 2 more from the same client: both refused; another address is served meanwhile.
  for (int k = 0; k < 2; ++k) {
    RawClient more(s.port);
    more.send(get("/api/models"));
    EXPECT_EQ(statusOf(more.response()), 429);
  }
  RawClient other(s.port, "127.0.0.2");
  ASSERT_TRUE(other.ok());
  other.send(get("/api/config"));
  EXPECT_EQ(statusOf(other.response()), 200);
  // The held requests end (a body that is not a model: 400), and free their places.
  for (auto& h : held) {
    h->send("\"bad\":  }");
    EXPECT_EQ(statusOf(h->response()), 400);
  }
  RawClient after(s.port);
  after.send(get("/api/config"));
  EXPECT_EQ(statusOf(after.response()), 200);
}

TEST(Access, EveryAnsweredRequestFreesItsPlaceWhateverItsOutcome) {
  // Reference: httplib 0.11 calls the post-routing handler for every routed request; with a
  // limit of 1, a place not freed would refuse the next request.
  ServerOptions o;
  o.max_requests_per_client = 1;
  o.max_body = 1000;
  o.token = kToken;
  LiveServer s(o);
  const std::string auth = "Authorization: Bearer " + kToken + "\r\n";
  const std::vector<std::pair<std::string, int>> cases = {
      {get("/api/nothing"), 401},                                          // no token
      {"GET /api/nothing HTTP/1.1\r\nHost: x\r\n" + auth + "Connection: close\r\n\r\n", 404},
      {"POST /api/runs HTTP/1.1\r\nHost: x\r\n" + auth +
           "Connection: close\r\nContent-Length: 6\r\n\r\n{broke", 400},   // bad JSON
      {"PUT /api/models/big HTTP/1.1\r\nHost: x\r\n" + auth + "Connection: close\r\n"
           "Content-Length: 2000\r\n\r\n" + std::string(2000, ' '), 413},  // over max_body
      {get("/index.html"), 200},                                           // a static file
      {get("/missing.html"), 404},
      {"GET /" + std::string(10000, 'a') + " HTTP/1.1\r\nConnection: close\r\n\r\n", 414},
      {"NONSENSE\r\n\r\n", 400},
  };
  for (int round = 0; round < 2; ++round)
    for (const auto& [request, status] : cases) {
      RawClient c(s.port);
      c.send(request);
      const std::string answer = c.response();
      EXPECT_EQ(statusOf(answer), status) << request.substr(0, 60);
      if (status >= 400)  // every refusal, httplib's own too, says why in JSON
        EXPECT_TRUE(json::parse(bodyOf(answer)).contains("error")) << answer;
      RawClient next(s.port);
      next.send("GET /api/config HTTP/1.1\r\nHost: x\r\n" + auth + "Connection: close\r\n\r\n");
      EXPECT_EQ(statusOf(next.response()), 200) << "after " << request.substr(0, 60);
    }
}

TEST(Access, ServeRefusesAnEmptyTokenAndALimitAbovePerClientMaximum) {
  // Reference: server/cli.cpp's usage errors (exit 1), checked before anything binds.
  const std::string serve = std::string(FLEXMBD_BINARY) + " serve --port 0 --ws-port 0 ";
  const auto code = [](const std::string& cmd) {
    const int st = std::system((cmd + " >/dev/null 2>&1").c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  };
  EXPECT_EQ(code(serve + "--token ''"), 1);
  EXPECT_EQ(code(serve + "--max-requests-per-client 0"), 1);
  EXPECT_EQ(code(serve + "--max-requests-per-client " + std::to_string(kMaxRequestsPerClientLimit + 1)), 1);
}

}  // namespace
}  // namespace flexmbd::server
