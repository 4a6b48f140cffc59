// A load test of `flexmbd serve` on loopback, bounded in count and time: 8 threads sending a
// mix of 400 REST requests (model writes and reads, runs, status and result polls, schema,
// bad requests) while 8 stream clients follow one run and 8 more replay another. Checked:
// every request answered with its expected status, every run done, every stream client got
// every frame in order, the models folder holds exactly the last complete write of each
// model, and the process's memory grew by a bounded amount.
#include "live_server.h"
#include "test_models.h"

#include <gtest/gtest.h>

#include <httplib.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

namespace flexmbd::server {
namespace {

using nlohmann::json;
using testing::decodeFrame;
using testing::LiveServer;
using testing::StreamClient;

const std::string kPendulum = testing::pendulum(0.2);

long rssKb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

TEST(Load, ManyRequestsAndSixteenStreamClientsLoseNothing) {
  ServerOptions o;
  o.runs.workers = 2;
  o.max_requests_per_client = 16;  // 8 threads and the admin, all from 127.0.0.1
  LiveServer s(o);
  s.writeModel("pend", kPendulum);
  httplib::Client admin("127.0.0.1", s.port);
  const long rss0 = rssKb();
  const auto wall0 = std::chrono::steady_clock::now();

  // A run followed live (long enough to be running while the clients join) and a finished
  // one replayed.
  auto start = [&](double t_end) {
    json body{{"model", "pend"}, {"set", {{"solver.t_end", t_end}, {"solver.output_step", 1e-3}}}};
    auto r = admin.Post("/api/runs", body.dump(), "application/json");
    EXPECT_EQ(r->status, 202);
    return json::parse(r->body)["id"].get<std::string>();
  };
  const std::string replayed = start(1.0);
  const std::string followed = start(6.0);
  std::vector<std::unique_ptr<StreamClient>> clients;
  const std::string ws = "ws://127.0.0.1:" + std::to_string(s.ws_port) + "/stream?speed=max&run=";
  for (int i = 0; i < 8; ++i) clients.push_back(std::make_unique<StreamClient>(ws + followed));

  // 8 threads x 50 requests.
  std::atomic<int> unexpected{0}, answered{0};
  std::vector<std::string> run_ids[8];
  std::vector<std::thread> threads;
  for (int k = 0; k < 8; ++k)
    threads.emplace_back([&, k] {
      httplib::Client c("127.0.0.1", s.port);
      const std::string mine = "model-" + std::to_string(k);
      for (int i = 0; i < 50; ++i) {
        int expect = 200;
        httplib::Result r = [&]() -> httplib::Result {
          switch (i % 10) {
            case 0: {  // a run of the shared model
              expect = 202;
              auto res = c.Post("/api/runs", R"({"model": "pend", "set": {"solver.t_end": 0.05}})",
                                "application/json");
              if (res && res->status == 202) run_ids[k].push_back(json::parse(res->body)["id"]);
              return res;
            }
            case 1: {  // this thread's model, rewritten: version i
              std::string text = kPendulum;
              text.replace(text.find("\"pend\""), 6, "\"v" + std::to_string(i) + "\"");
              expect = i == 1 ? 201 : 200;
              return c.Put(("/api/models/" + mine).c_str(), text, "application/json");
            }
            case 2: return c.Get("/api/models");
            case 3: return c.Get("/api/models/pend");
            case 4: return c.Get("/api/schema");
            case 5: return c.Get("/api/runs");
            case 6: return c.Get(("/api/runs/" + replayed).c_str());
            case 7: return c.Get(("/api/runs/" + followed + "/result?format=csv").c_str());
            case 8:
              expect = 400;
              return c.Post("/api/runs", "{broken", "application/json");
            default:
              expect = 400;
              return c.Put("/api/models/pend", R"({"bodies": 3})", "application/json");
          }
        }();
        ++answered;
        if (!r || r->status != expect) {
          ++unexpected;
          ADD_FAILURE() << "request " << i << " of thread " << k << ": "
                        << (r ? std::to_string(r->status) + " " + r->body : "no answer");
        }
      }
    });
  // Meanwhile 8 more clients replay the first run once it has finished.
  for (int i = 0; i < 300; ++i) {
    if (json::parse(admin.Get(("/api/runs/" + replayed).c_str())->body)["status"] == "done") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (int i = 0; i < 8; ++i) clients.push_back(std::make_unique<StreamClient>(ws + replayed));
  for (auto& t : threads) t.join();
  EXPECT_EQ(answered.load(), 400);
  EXPECT_EQ(unexpected.load(), 0);

  // Every stream client: the scene, every frame in order, the end.
  for (std::size_t i = 0; i < clients.size(); ++i) {
    StreamClient& c = *clients[i];
    ASSERT_TRUE(c.waitFor([&] { return c.hasText("end"); }, 120)) << "client " << i;
    const auto frames = c.frames();
    EXPECT_EQ(frames.size(), i < 8 ? 6001u : 1001u) << "client " << i;
    for (std::size_t j = 0; j < frames.size(); ++j)
      if (decodeFrame(frames[j]).index != j) {
        ADD_FAILURE() << "client " << i << " frame " << j << " out of order";
        break;
      }
  }
  // Every queued run ended done.
  for (const auto& ids : run_ids)
    for (const auto& id : ids) {
      std::string st;
      for (int i = 0; i < 500; ++i) {
        st = json::parse(admin.Get(("/api/runs/" + id).c_str())->body)["status"];
        if (st != "queued" && st != "running") break;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      EXPECT_EQ(st, "done") << id;
    }
  // Each thread's model is its last complete write; the shared one was never overwritten.
  for (int k = 0; k < 8; ++k) {
    const json m = json::parse(s.file("model-" + std::to_string(k) + ".json"));
    EXPECT_EQ(m["name"], "v41") << k;
  }
  EXPECT_EQ(s.file("pend.json"), kPendulum);
  // Memory: 42 small runs, two recorded runs of 1001 and 6001 frames, 16 clients. The bound
  // is generous (the allocator keeps freed pages); a leak per frame or per request would
  // pass it by far.
  clients.clear();
  const long grown = rssKb() - rss0;
  RecordProperty("rss_growth_kb", std::to_string(grown));
  std::printf("load: 400 requests, 42 runs, 16 stream clients (8 x 6001 + 8 x 1001 frames) in %.2f s; "
              "RSS grew by %ld kB\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(), grown);
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  // Not under a sanitizer: its shadow memory and allocator caches grow RSS by hundreds of MB.
  (void)grown;
#else
  EXPECT_LT(grown, 200 * 1024) << grown << " kB";
#endif
}

}  // namespace
}  // namespace flexmbd::server
