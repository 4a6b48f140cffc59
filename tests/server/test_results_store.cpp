// The results folder (server/results_store.h, docs/server.md "Results folder"): records read
// back bit for bit, corrupt and foreign files skipped, the quota removing the oldest finished
// records first and never a running one's marker, ids checked before they name a file; and
// over REST against real servers on loopback, one stopped and a new one started on the same
// folder: runs, batches and trade-offs served as before with the same ids (the reference is
// what the first server answered), and a run the server stopped comes back interrupted.
#include "live_server.h"
#include "results_store.h"
#include "test_models.h"

#include <gtest/gtest.h>

#include <httplib.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <thread>

namespace flexmbd::server {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::LiveServer;

std::string freshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/results_" + std::to_string(getpid()) + "_" + name;
  fs::remove_all(dir);
  return dir;
}

RunRecord runRecord(const std::string& id, JobStatus status, std::vector<double> rows) {
  RunRecord r;
  r.status.id = id;
  r.status.model = "m";
  r.status.status = status;
  r.status.t = rows.empty() ? 0.0 : rows[rows.size() - 2];
  r.status.rows = rows.size() / 2;
  r.scene = R"({"type":"scene"})";
  r.columns = {"x.x"};
  r.rows = std::move(rows);
  return r;
}

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, 8);
  return b;
}

TEST(ResultsStore, ARunRecordIsReadBackBitForBit) {
  // Reference: the doubles written, compared as IEEE-754 bit patterns (NaN, infinities,
  // -0, a subnormal and 0.1 included).
  const std::string dir = freshDir("bits");
  const std::vector<double> rows{0.0, 0.1, 1e-3, -0.0, 2e-3, std::numeric_limits<double>::quiet_NaN(),
                                 3e-3, std::numeric_limits<double>::infinity(), 4e-3,
                                 std::numeric_limits<double>::denorm_min(), 5e-3, -1.0 / 3.0};
  {
    ResultsStore store(dir, 1 << 20);
    RunRecord r = runRecord("r7", JobStatus::done, rows);
    r.status.warnings = {"w"};
    r.status.cpu_s = 0.125;
    EXPECT_TRUE(store.save(r));
  }  // written when the store closes
  ResultsStore again(dir, 1 << 20);
  EXPECT_TRUE(again.warnings().empty());
  const auto runs = again.takeRuns();
  ASSERT_EQ(runs.size(), 1u);
  const RunRecord& r = runs[0];
  EXPECT_EQ(r.status.id, "r7");
  EXPECT_EQ(r.status.status, JobStatus::done);
  EXPECT_EQ(r.status.warnings, std::vector<std::string>{"w"});
  EXPECT_EQ(r.status.cpu_s, 0.125);
  EXPECT_EQ(r.scene, R"({"type":"scene"})");
  ASSERT_EQ(r.rows.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(bits(r.rows[i]), bits(rows[i])) << i;
  EXPECT_EQ(again.bytes(), fs::file_size(dir + "/r7.run"));
}

TEST(ResultsStore, CorruptAndForeignFilesAreSkippedWithAWarningAndLeftAlone) {
  const std::string dir = freshDir("corrupt");
  {
    ResultsStore store(dir, 1 << 20);
    store.save(runRecord("r1", JobStatus::done, {0.0, 1.0}));
    store.save(runRecord("r2", JobStatus::done, {0.0, 2.0}));
  }
  // r2 cut short (as a disk might), r3 random bytes, a record under another id's name, a
  // foreign file, a folder, and a write cut short (its temporary file).
  std::string r2;
  {
    std::ifstream in(dir + "/r2.run", std::ios::binary);
    r2.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::ofstream(dir + "/r2.run", std::ios::binary) << r2.substr(0, r2.size() - 3);
  std::ofstream(dir + "/r3.run", std::ios::binary) << "\x89PNG\r\n garbage \xff\xfe";
  fs::copy_file(dir + "/r1.run", dir + "/r4.run");
  std::ofstream(dir + "/notes.txt") << "mine";
  fs::create_directory(dir + "/r5.run");
  std::ofstream(dir + "/.r6.run.tmp") << "flexmbd-results 1\n";
  ResultsStore again(dir, 1 << 20);
  const auto runs = again.takeRuns();
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].status.id, "r1");
  EXPECT_EQ(again.warnings().size(), 5u);  // r2, r3, r4, notes.txt, r5.run
  EXPECT_TRUE(fs::exists(dir + "/notes.txt"));
  EXPECT_TRUE(fs::exists(dir + "/r3.run"));
  EXPECT_FALSE(fs::exists(dir + "/.r6.run.tmp"));  // ours, never a record
}

TEST(ResultsStore, TheQuotaRemovesTheOldestFinishedRecordsFirstAndNeverAMarker) {
  const std::string dir = freshDir("quota");
  const std::vector<double> rows(2 * 500, 1.0);  // 8 kB of numbers per record
  std::uint64_t one = 0;
  {
    ResultsStore probe(freshDir("quota_probe"), 1 << 20);
    probe.save(runRecord("r1", JobStatus::done, rows));
    probe.flush();
    one = probe.bytes();
  }
  // Room for three records: a marker (r1, running) and finished r2, r3 fill it, r4 and r5
  // push out r2 then r3.
  ResultsStore store(dir, 3 * one + one / 2);
  store.save(runRecord("r1", JobStatus::running, rows));
  for (const char* id : {"r2", "r3", "r4"}) store.save(runRecord(id, JobStatus::done, rows));
  store.flush();
  EXPECT_TRUE(fs::exists(dir + "/r1.run"));
  EXPECT_FALSE(fs::exists(dir + "/r2.run"));
  EXPECT_TRUE(fs::exists(dir + "/r3.run"));
  store.save(runRecord("r5", JobStatus::done, rows));
  store.flush();
  EXPECT_TRUE(fs::exists(dir + "/r1.run"));
  EXPECT_FALSE(fs::exists(dir + "/r3.run"));
  EXPECT_TRUE(fs::exists(dir + "/r4.run"));
  EXPECT_TRUE(fs::exists(dir + "/r5.run"));
  EXPECT_LE(store.bytes(), store.quota());
  // A record larger than the whole quota keeps its status, not its rows.
  store.save(runRecord("r6", JobStatus::done, std::vector<double>(2 * 5000, 1.0)));
  store.flush();
  EXPECT_LT(fs::file_size(dir + "/r6.run"), one);
  ResultsStore reopened(dir + "/", 0);  // a quota of 0 removes every finished record...
  EXPECT_TRUE(fs::exists(dir + "/r1.run"));  // ...but not the marker
  EXPECT_EQ(fs::directory_iterator(dir)->path().filename(), "r1.run");
}

TEST(ResultsStore, IdsThatAreNotTheServersNameNoFile) {
  const std::string dir = freshDir("ids");
  ResultsStore store(dir, 1 << 20);
  for (const char* id : {"../r1", "r0", "r01", "b1", "r1/x", "", "r", "r12345678901234567"})
    EXPECT_FALSE(store.save(runRecord(id, JobStatus::done, {0.0, 1.0}))) << id;
  BatchRecord b;
  b.id = "r1";
  EXPECT_FALSE(store.save(b));
  TradeoffRecord t;
  t.id = "t1";  // trade-offs are T1, T2, ...
  EXPECT_FALSE(store.save(t));
  store.flush();
  EXPECT_TRUE(fs::is_empty(dir));
  EXPECT_FALSE(fs::exists(dir + "/../r1.run"));
}

// ---- over REST, across a restart ------------------------------------------------------------

json get(httplib::Client& c, const std::string& path) {
  auto r = c.Get(path.c_str());
  EXPECT_TRUE(r) << path;
  if (!r) return json();
  EXPECT_EQ(r->status, 200) << path << ": " << r->body;
  return json::parse(r->body);
}

std::string text(httplib::Client& c, const std::string& path) {
  auto r = c.Get(path.c_str());
  EXPECT_TRUE(r && r->status == 200) << path;
  return r ? r->body : "";
}

json post(httplib::Client& c, const std::string& path, const json& body) {
  auto r = c.Post(path.c_str(), body.dump(), "application/json");
  EXPECT_TRUE(r && r->status == 202) << path << ": " << (r ? r->body : "no answer");
  return r ? json::parse(r->body) : json();
}

// Polls `path` until its "status" is final.
json waitEnded(httplib::Client& c, const std::string& path, double seconds = 120) {
  json st;
  for (int i = 0; i < seconds * 50; ++i) {
    st = get(c, path);
    const std::string s = st.value("status", "");
    if (s == "done" || s == "failed" || s == "cancelled" || s == "interrupted") return st;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ADD_FAILURE() << path << " did not end: " << st.dump();
  return st;
}

ServerOptions withResults(const std::string& dir) {
  ServerOptions o;
  o.results = dir;
  return o;
}

TEST(ResultsStore, RunsBatchesAndTradeoffsAreServedTheSameAfterARestart) {
  const std::string dir = freshDir("restart");
  json run_status, batch, tradeoff;
  std::string run_csv, run_json, batch_csv, tradeoff_csv, tradeoff_svg;
  {
    LiveServer s(withResults(dir));
    s.writeModel("pend", testing::pendulum(0.3, 0.01));
    httplib::Client c("127.0.0.1", s.port);
    const std::string id = post(c, "/api/runs", {{"model", "pend"}})["id"];
    EXPECT_EQ(id, "r1");
    run_status = waitEnded(c, "/api/runs/r1");
    ASSERT_EQ(run_status["status"], "done");
    run_csv = text(c, "/api/runs/r1/result?format=csv");
    run_json = text(c, "/api/runs/r1/result");
    const json b = post(c, "/api/batch", {{"model", "pend"}, {"sweep", {{"solver.step", {1e-3, 2e-3}}}}});
    EXPECT_EQ(b["runs"], json::array({"r2", "r3"}));
    waitEnded(c, "/api/batch/b1");
    batch = get(c, "/api/batch/b1");  // settled: the statuses of its rows are final too
    batch_csv = text(c, "/api/batch/b1?format=csv");
    post(c, "/api/tradeoff", {{"model", "pend"}, {"integrators", {"hht"}}, {"steps", {4e-3}}});
    tradeoff = waitEnded(c, "/api/tradeoff/T1");
    ASSERT_EQ(tradeoff["status"], "done") << tradeoff;
    tradeoff_csv = text(c, "/api/tradeoff/T1?format=csv");
    tradeoff_svg = text(c, "/api/tradeoff/T1/plot.svg");
  }
  LiveServer s(withResults(dir));
  EXPECT_TRUE(s.results->warnings().empty());
  httplib::Client c("127.0.0.1", s.port);
  const json list = get(c, "/api/runs");
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0]["id"], "r1");
  EXPECT_EQ(list[2]["id"], "r3");
  // The same status but the frames (not kept: no replay after a restart).
  json st = get(c, "/api/runs/r1");
  EXPECT_EQ(st["frames"], 0);
  st.erase("frames");
  run_status.erase("frames");
  EXPECT_EQ(st, run_status);
  EXPECT_EQ(text(c, "/api/runs/r1/result?format=csv"), run_csv);
  EXPECT_EQ(text(c, "/api/runs/r1/result"), run_json);
  EXPECT_EQ(get(c, "/api/batch/b1"), batch);
  EXPECT_EQ(text(c, "/api/batch/b1?format=csv"), batch_csv);
  EXPECT_EQ(get(c, "/api/tradeoff/T1"), tradeoff);
  EXPECT_EQ(text(c, "/api/tradeoff/T1?format=csv"), tradeoff_csv);
  EXPECT_EQ(text(c, "/api/tradeoff/T1/plot.svg"), tradeoff_svg);
  // New ids continue after the recovered ones.
  s.writeModel("pend", testing::pendulum(0.05, 0.01));
  EXPECT_EQ(post(c, "/api/runs", {{"model", "pend"}})["id"], "r4");
  EXPECT_EQ(post(c, "/api/batch", {{"model", "pend"}, {"sweep", {{"solver.step", {1e-3}}}}})["id"], "b2");
  const json t = post(c, "/api/tradeoff", {{"model", "pend"}, {"integrators", {"hht"}}, {"steps", {4e-3}}});
  EXPECT_EQ(t["id"], "T2");
}

TEST(ResultsStore, ARunTheServerStoppedComesBackInterruptedWithItsRows) {
  const std::string dir = freshDir("interrupted");
  ServerOptions o = withResults(dir);
  o.runs.workers = 1;
  std::size_t rows = 0;
  {
    LiveServer s(o);
    s.writeModel("long", testing::pendulum(1000.0, 0.01));
    httplib::Client c("127.0.0.1", s.port);
    // r1 runs, r2 waits for the one worker.
    post(c, "/api/batch", {{"model", "long"}, {"sweep", {{"solver.step", {1e-3, 2e-3}}}}});
    json st = json::object();
    for (int i = 0; i < 3000 && !(st.value("status", "") == "running" && st.value("rows", 0) > 5); ++i) {
      st = get(c, "/api/runs/r1");
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ASSERT_EQ(st["status"], "running");
    // The marker of the running run is on disk.
    s.results->flush();
    std::ifstream in(dir + "/r1.run", std::ios::binary);
    const std::string marker((std::istreambuf_iterator<char>(in)), {});
    EXPECT_NE(marker.find(R"("status":"running")"), std::string::npos);
  }  // the server stops: r1 is cut short, r2 never started
  LiveServer s(o);
  httplib::Client c("127.0.0.1", s.port);
  const json st = get(c, "/api/runs/r1");
  EXPECT_EQ(st["status"], "interrupted") << st;
  EXPECT_NE(st["error"].get<std::string>().find("server stopped"), std::string::npos) << st;
  rows = st["rows"];
  EXPECT_GT(rows, 5u);
  const std::string csv = text(c, "/api/runs/r1/result?format=csv");
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), rows + 1);  // and the header
  const json batch = get(c, "/api/batch/b1");
  EXPECT_EQ(batch["status"], "interrupted") << batch;
  EXPECT_EQ(batch["rows"][0]["status"], "interrupted");
  EXPECT_EQ(batch["rows"][1]["status"], "interrupted");
  s.writeModel("long", testing::pendulum(0.01, 0.01));
  EXPECT_EQ(post(c, "/api/runs", {{"model", "long"}, {"set", {{"solver.t_end", 0.01}}}})["id"], "r3");
}

TEST(ResultsStore, ARunWhoseServerDiedIsListedInterruptedNeverDone) {
  // A server killed mid-run leaves only its marker: written here as the server writes it.
  const std::string dir = freshDir("died");
  {
    ResultsStore store(dir, 1 << 20);
    store.save(runRecord("r9", JobStatus::running, {}));
  }
  {
    LiveServer s(withResults(dir));
    httplib::Client c("127.0.0.1", s.port);
    const json st = get(c, "/api/runs/r9");
    EXPECT_EQ(st["status"], "interrupted") << st;
    EXPECT_EQ(get(c, "/api/runs")[0]["status"], "interrupted");
  }
  // Recorded again as interrupted: the same after a second restart.
  ResultsStore store(dir, 1 << 20);
  const auto runs = store.takeRuns();
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].status.status, JobStatus::interrupted);
}

}  // namespace
}  // namespace flexmbd::server
