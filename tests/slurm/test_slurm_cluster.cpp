// Batches on a real Slurm cluster (docs/slurm.md): the one-node cluster of scripts/slurm-local
// (SLURM_CONF in the environment), a real `flexmbd serve --spool DIR` over loopback and the
// `flexmbd batch` CLI. The reference of every table is the same plan run by the local executor
// (the same binary and model: the same numbers to the last digit, the CPU time aside); the
// reference of every task state is what Slurm reports (squeue, scontrol; docs/slurm.md
// "What the one-node cluster reports"). Without a cluster the tests skip, unless
// FLEXMBD_SLURM_REQUIRED=1 (CI) makes that a failure.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

// Last: glibc's <resolv.h>, pulled in by httplib, breaks Eigen headers included after it.
#include <httplib.h>

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const std::string kModels = FLEXMBD_MODELS_DIR;

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string tempPath(const std::string& name) {
  // Normalized: the spool names its files by its absolute normal path.
  return (fs::path(::testing::TempDir()) / ("slurm_" + std::to_string(getpid()) + "_" + name)).lexically_normal().string();
}

// A shell command's standard output and exit code.
std::pair<int, std::string> shell(const std::string& cmd) {
  const std::string out = tempPath("shell_out.txt");
  const int st = std::system((cmd + " >" + out + " 2>&1").c_str());
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(out)};
}

bool clusterUp() { return std::getenv("SLURM_CONF") && shell("sinfo -h -o %T").second.find("idle") != std::string::npos; }

#define REQUIRE_CLUSTER()                                                             \
  do {                                                                                \
    if (!clusterUp()) {                                                               \
      if (std::getenv("FLEXMBD_SLURM_REQUIRED")) FAIL() << "no Slurm cluster (SLURM_CONF)"; \
      GTEST_SKIP() << "no Slurm cluster: scripts/slurm-local up";                    \
    }                                                                                 \
  } while (0)

// A `flexmbd serve` of its own: ephemeral ports, the spool given, no results folder.
struct Server {
  std::string pid, text;
  int port = -1;
};

Server startServe(const std::string& tag, const std::string& spool, const std::string& more = "") {
  const std::string out = tempPath(tag + "_serve.txt"), pidfile = tempPath(tag + ".pid");
  std::system((std::string(FLEXMBD_BINARY) + " serve --port 0 --ws-port 0 --models " + kModels +
               " --no-results --spool " + spool + " --poll-seconds 0.2 " + more + " >" + out +
               " 2>&1 & echo $! >" + pidfile)
                  .c_str());
  Server s;
  for (int i = 0; i < 200 && s.text.find("http://") == std::string::npos; ++i) {
    usleep(50000);
    s.text = slurp(out);
  }
  s.pid = slurp(pidfile);
  while (!s.pid.empty() && s.pid.back() == '\n') s.pid.pop_back();
  const auto at = s.text.find("http://127.0.0.1:");
  if (at != std::string::npos) s.port = std::stoi(s.text.substr(at + 17));
  return s;
}

void stopServe(const Server& s) {
  std::system(("kill -TERM " + s.pid).c_str());
  for (int i = 0; i < 100 && shell("ps -o stat= -p " + s.pid + " | grep -qv Z").first == 0; ++i) usleep(50000);
}

json getJson(httplib::Client& c, const std::string& path) {
  const auto r = c.Get(path.c_str());
  if (!r) return json();
  return json::parse(r->body, nullptr, false);
}

// Polls GET /api/batch/{id} until it is no longer running (at most `seconds`).
json waitBatch(httplib::Client& c, const std::string& id, double seconds) {
  json b;
  for (int i = 0; i < seconds / 0.1; ++i) {
    b = getJson(c, "/api/batch/" + id);
    if (b.is_object() && b.value("status", "") != "running") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return b;
}

// The fields of a CSV line (RFC 4180 quoting).
std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> f(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '"' && quoted && i + 1 < line.size() && line[i + 1] == '"') f.back() += '"', ++i;
    else if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) f.emplace_back();
    else f.back() += c;
  }
  return f;
}

// The CSV table without the columns that differ between two runs of one plan: the run ids
// (r1.. and r17.. on one server) and cpu_s.
std::string comparable(const std::string& csv) {
  std::istringstream lines(csv);
  std::string out;
  int cpu = -1;
  for (std::string line; std::getline(lines, line);) {
    const std::vector<std::string> f = csvFields(line);
    if (cpu < 0)
      for (std::size_t k = 0; k < f.size(); ++k)
        if (f[k] == "cpu_s") cpu = static_cast<int>(k);
    for (std::size_t k = 1; k < f.size(); ++k)
      if (static_cast<int>(k) != cpu) out += f[k] + "|";
    out += "\n";
  }
  return out;
}

// The Slurm job id of a batch's tasks ("12" of "12_3").
std::string arrayJob(const json& batch) {
  const std::string job = batch["rows"][0]["task"].value("job", "");
  return job.substr(0, job.find('_'));
}

// Tasks of a job still in squeue.
std::string squeue(const std::string& job) { return shell("squeue -h -r -j " + job + " -o %i").second; }

// The pid of the `flexmbd run` of a task (its model file's path on the command line).
int taskPid(const std::string& model_file) {
  for (const auto& p : fs::directory_iterator("/proc")) {
    const std::string name = p.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmd = slurp(p.path().string() + "/cmdline");
    for (char& c : cmd)
      if (c == '\0') c = ' ';
    if (cmd.find(" run " + model_file) != std::string::npos) return std::stoi(name);
  }
  return -1;
}

// taskPid once the task has started (at most 30 s), else -1.
int waitTaskPid(const std::string& model_file) {
  int pid = -1;
  for (int i = 0; i < 300 && pid < 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    pid = taskPid(model_file);
  }
  return pid;
}

// A 16-run sweep of the pendulum (step x mass x initial angle).
const std::string kSweep16 = R"({"model": "pendulum", "set": {"solver.t_end": 0.5},
  "sweep": {"solver.step": [0.001, 0.002], "bodies.ball.mass": [1, 2], "solver.integrator": ["hht", "generalized-alpha"],
            "bodies.ball.velocity": [[0, 0, 0], [0.1, 0, 0]]}})";

// A pendulum that runs for seconds (a million steps).
const std::string kLong = R"("pendulum", "set": {"solver.t_end": 2000, "solver.step": 0.001, "solver.output_step": 10})";

TEST(Slurm, ASixteenRunSweepOnSlurmEqualsTheLocalTable) {
  REQUIRE_CLUSTER();
  const std::string spool = tempPath("spool16");
  fs::remove_all(spool);
  const Server s = startServe("s16", spool);
  ASSERT_GT(s.port, 0) << s.text;
  httplib::Client c("127.0.0.1", s.port);
  // The server says it has both executors, local the default.
  const json config = getJson(c, "/api/config");
  EXPECT_EQ(config["executors"], json({"local", "slurm"})) << config;
  EXPECT_EQ(config["executor"], "local");
  json plan = json::parse(kSweep16);
  plan["executor"] = "local";
  const auto local = c.Post("/api/batch", plan.dump(), "application/json");
  plan["executor"] = "slurm";
  const auto remote = c.Post("/api/batch", plan.dump(), "application/json");
  ASSERT_TRUE(local && remote);
  ASSERT_EQ(local->status, 202) << local->body;
  ASSERT_EQ(remote->status, 202) << remote->body;
  const std::string lid = json::parse(local->body)["id"], rid = json::parse(remote->body)["id"];
  const json lb = waitBatch(c, lid, 120), rb = waitBatch(c, rid, 120);
  ASSERT_EQ(lb.value("status", ""), "done") << lb.dump(1);
  ASSERT_EQ(rb.value("status", ""), "done") << rb.dump(1);
  EXPECT_EQ(rb["count"], 16);
  EXPECT_EQ(rb["executor"], "slurm");
  for (const auto& row : rb["rows"]) {
    EXPECT_EQ(row["status"], "done") << row.dump();
    EXPECT_EQ(row["task"]["state"], "COMPLETED") << row.dump();
    EXPECT_EQ(row["task"]["exit_code"], 0) << row.dump();
  }
  // Every task of the one array: one Slurm job id.
  std::set<std::string> jobs;
  for (const auto& row : rb["rows"]) jobs.insert(arrayJob(json{{"rows", {row}}}));
  EXPECT_EQ(jobs.size(), 1u);
  // The tables, run ids and cpu_s aside, to the last digit: the CSV (shortest exact
  // decimals) and the JSON rows.
  const std::string lcsv = c.Get(("/api/batch/" + lid + "?format=csv").c_str())->body;
  const std::string rcsv = c.Get(("/api/batch/" + rid + "?format=csv").c_str())->body;
  EXPECT_EQ(comparable(lcsv), comparable(rcsv));
  ASSERT_EQ(lb["rows"].size(), 16u);
  for (std::size_t k = 0; k < 16; ++k) {
    json a = lb["rows"][k], b = rb["rows"][k];
    for (const char* key : {"run", "cpu_s", "task"}) a.erase(key), b.erase(key);
    EXPECT_EQ(a, b) << k;
  }
  EXPECT_EQ(std::count(rcsv.begin(), rcsv.end(), '\n'), 17);
  stopServe(s);
}

TEST(Slurm, TheBatchCliGivesTheSameTableBothWays) {
  REQUIRE_CLUSTER();
  const std::string plan = tempPath("plan16.json"), spool = tempPath("spool_cli");
  std::ofstream(plan) << kSweep16;
  const std::string base = std::string(FLEXMBD_BINARY) + " batch " + plan + " --models " + kModels + " --quiet";
  const auto local = shell(base + " --out " + tempPath("local.csv"));
  const auto remote = shell(base + " --executor slurm --spool " + spool + " --poll-seconds 0.2 --out " + tempPath("slurm.csv"));
  ASSERT_EQ(local.first, 0) << local.second;
  ASSERT_EQ(remote.first, 0) << remote.second;
  const std::string a = slurp(tempPath("local.csv")), b = slurp(tempPath("slurm.csv"));
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 17);
  EXPECT_EQ(comparable(a), comparable(b));
  // Each task's files are complete: no .part left.
  for (const auto& f : fs::recursive_directory_iterator(spool))
    EXPECT_EQ(f.path().string().find(".part"), std::string::npos) << f.path();
}

TEST(Slurm, ATradeoffGridOnSlurmGivesTheLocalReport) {
  REQUIRE_CLUSTER();
  const std::string spool = tempPath("spool_tradeoff");
  const Server s = startServe("tradeoff", spool);
  ASSERT_GT(s.port, 0) << s.text;
  httplib::Client c("127.0.0.1", s.port);
  json plan = json::parse(R"({"model": "pendulum", "set": {"solver.t_end": 1}, "integrators": ["hht", "generalized-alpha"],
                              "steps": [0.004, 0.002], "repeat": 2})");
  std::vector<json> reports;
  for (const char* executor : {"local", "slurm"}) {
    plan["executor"] = executor;
    const auto r = c.Post("/api/tradeoff", plan.dump(), "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 202) << r->body;
    const std::string id = json::parse(r->body)["id"];
    json t;
    for (int i = 0; i < 1200; ++i) {
      t = getJson(c, "/api/tradeoff/" + id);
      if (t.value("status", "") != "queued" && t.value("status", "") != "running") break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ASSERT_EQ(t.value("status", ""), "done") << t.dump(1);
    reports.push_back(t["report"]);
  }
  // The reference (its check included) and every row, to the last digit; the CPU times
  // (and so the verdict, the fastest row) aside.
  EXPECT_EQ(reports[0]["reference"]["how"], reports[1]["reference"]["how"]);
  EXPECT_EQ(reports[0]["reference"]["check"], reports[1]["reference"]["check"]);
  ASSERT_EQ(reports[0]["rows"].size(), 4u);
  ASSERT_EQ(reports[1]["rows"].size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    json a = reports[0]["rows"][k], b = reports[1]["rows"][k];
    EXPECT_GT(b["cpu_s"].get<double>(), 0.0);
    a.erase("cpu_s"), b.erase("cpu_s");
    EXPECT_EQ(a, b) << k;
  }
  EXPECT_EQ(reports[0]["most_accurate"], reports[1]["most_accurate"]);
  // The reference's array, then the grid's: two folders in the spool.
  std::size_t arrays = 0;
  for (const auto& f : fs::directory_iterator(spool)) arrays += f.is_directory();
  EXPECT_EQ(arrays, 2u);
  stopServe(s);
}

TEST(Slurm, TheTradeoffCliGivesTheSameRowsBothWays) {
  REQUIRE_CLUSTER();
  const std::string spool = tempPath("spool_tradeoff_cli");
  const std::string base = std::string(FLEXMBD_BINARY) + " tradeoff " + kModels +
                           "/pendulum.json --t-end 0.5 --integrators hht,generalized-alpha --steps 4e-3,2e-3 --quiet";
  const auto local = shell(base + " --json " + tempPath("to_local.json"));
  const auto remote = shell(base + " --json " + tempPath("to_slurm.json") + " --executor slurm --spool " + spool +
                            " --poll-seconds 0.2");
  ASSERT_EQ(local.first, 0) << local.second;
  ASSERT_EQ(remote.first, 0) << remote.second;
  json a = json::parse(slurp(tempPath("to_local.json"))), b = json::parse(slurp(tempPath("to_slurm.json")));
  ASSERT_EQ(a["rows"].size(), 4u);
  ASSERT_EQ(b["rows"].size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    a["rows"][k].erase("cpu_s"), b["rows"][k].erase("cpu_s");
    EXPECT_EQ(a["rows"][k], b["rows"][k]) << k;
  }
}

TEST(Slurm, CancellingABatchMidArrayLeavesNoTaskRunning) {
  REQUIRE_CLUSTER();
  const std::string spool = tempPath("spool_cancel");
  const Server s = startServe("cancel", spool, "--throttle 2");
  ASSERT_GT(s.port, 0) << s.text;
  httplib::Client c("127.0.0.1", s.port);
  const std::string body = R"({"executor": "slurm", "model": )" + kLong + R"(, "sweep": {"bodies.ball.mass": [1, 2, 3, 4, 5, 6]}})";
  const auto r = c.Post("/api/batch", body, "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const std::string id = json::parse(r->body)["id"];
  // Until two tasks run (the throttle) and the others wait.
  json b;
  int running = 0;
  for (int i = 0; i < 300 && running < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    b = getJson(c, "/api/batch/" + id);
    running = 0;
    for (const auto& row : b["rows"]) running += row["task"]["state"] == "RUNNING";
  }
  ASSERT_EQ(running, 2) << b.dump(1);
  const std::string job = arrayJob(b);
  EXPECT_FALSE(squeue(job).empty());
  const auto del = c.Delete(("/api/batch/" + id).c_str());
  ASSERT_TRUE(del);
  EXPECT_EQ(del->status, 200) << del->body;
  b = waitBatch(c, id, 60);
  ASSERT_EQ(b.value("finished", 0), 6) << b.dump(1);
  for (const auto& row : b["rows"]) EXPECT_EQ(row["status"], "cancelled") << row.dump();
  // Slurm has no task of the array left, and no flexmbd run of it is alive.
  EXPECT_EQ(squeue(job), "");
  for (int k = 0; k < 6; ++k) EXPECT_EQ(taskPid(spool + "/" + id + "/task-" + std::to_string(k) + ".json"), -1);
  stopServe(s);
}

TEST(Slurm, ATaskThatExitsNonZeroAndOneKilledAreBothReportedWithTheirReason) {
  REQUIRE_CLUSTER();
  const std::string spool = tempPath("spool_fail");
  const Server s = startServe("fail", spool);
  ASSERT_GT(s.port, 0) << s.text;
  httplib::Client c("127.0.0.1", s.port);
  // Run 0: abm-pece past its stability limit on a stiff spring (omega h = 1.6: the
  // conservative-energy check stops it early, flexmbd run exits 3). Run 1: HHT, stable at that
  // step, runs for seconds until it is killed with SIGKILL.
  const json plan = json::parse(R"J({"executor": "slurm", "model": {"gravity": [0, 0, 0],
    "bodies": [{"name": "m", "type": "rigid", "mass": 1.0, "inertia": [0.01, 0.01, 0.01], "position": [1.01, 0, 0]}],
    "forces": [{"name": "s", "type": "spring_damper", "a": {"body": "m"}, "b": {"body": "ground"},
                "stiffness": 1e5, "free_length": 1.0}],
    "sensors": [{"name": "p", "type": "position", "at": {"body": "m"}}],
    "solver": {"t_end": 4000, "integrator": "abm-pece", "step": 5e-3, "output_step": 10}},
    "sweep": {"solver.integrator": ["abm-pece", "hht"]}})J");
  const auto r = c.Post("/api/batch", plan.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const std::string id = json::parse(r->body)["id"];
  const std::string killed = spool + "/" + id + "/task-1.json";
  const int pid = waitTaskPid(killed);
  ASSERT_GT(pid, 0) << "task 1 never started";
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  const json b = waitBatch(c, id, 60);
  ASSERT_EQ(b.value("finished", 0), 2) << b.dump(1);
  const json& fails = b["rows"][0];
  const json& dead = b["rows"][1];
  EXPECT_EQ(fails["status"], "failed") << fails.dump();
  EXPECT_EQ(fails["task"]["exit_code"], 3) << fails.dump();
  EXPECT_NE(fails["error"].get<std::string>().find("exit code 3"), std::string::npos) << fails.dump();
  EXPECT_NE(fails["error"].get<std::string>().find("at t = "), std::string::npos) << fails.dump();
  EXPECT_EQ(dead["status"], "failed") << dead.dump();
  EXPECT_NE(dead["error"].get<std::string>().find("killed by signal 9"), std::string::npos) << dead.dump();
  EXPECT_EQ(dead["task"]["state"], "FAILED") << dead.dump();
  stopServe(s);
}

TEST(Slurm, ATaskKilledIsSubmittedAgainWithRetries) {
  REQUIRE_CLUSTER();
  const std::string spool = tempPath("spool_retry");
  const Server s = startServe("retry", spool, "--retries 1");
  ASSERT_GT(s.port, 0) << s.text;
  httplib::Client c("127.0.0.1", s.port);
  // A run of about 2 s: killed once, then run again to its end.
  const std::string body = R"({"executor": "slurm", "model": "pendulum", "set": {"solver.t_end": 400, "solver.output_step": 10},
    "sweep": {"bodies.ball.mass": [1]}})";
  const auto r = c.Post("/api/batch", body, "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const std::string id = json::parse(r->body)["id"];
  const int pid = waitTaskPid(spool + "/" + id + "/task-0.json");
  ASSERT_GT(pid, 0);
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  const json b = waitBatch(c, id, 120);
  const json& row = b["rows"][0];
  EXPECT_EQ(row["status"], "done") << row.dump();
  EXPECT_EQ(row["task"]["attempts"], 2) << row.dump();
  EXPECT_EQ(row["t"], 400) << row.dump();
  stopServe(s);
}

TEST(Slurm, AServerRestartedMidBatchPicksItUpFromTheSpool) {
  REQUIRE_CLUSTER();
  const std::string spool = tempPath("spool_restart");
  Server s = startServe("restart1", spool);
  ASSERT_GT(s.port, 0) << s.text;
  std::string id, job;
  {
    httplib::Client c("127.0.0.1", s.port);
    const std::string body = R"({"executor": "slurm", "model": "pendulum", "set": {"solver.t_end": 300, "solver.output_step": 10},
      "sweep": {"bodies.ball.mass": [1, 2, 3, 4]}})";
    const auto r = c.Post("/api/batch", body, "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 202) << r->body;
    id = json::parse(r->body)["id"];
    json b;
    for (int i = 0; i < 100 && job.empty(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      b = getJson(c, "/api/batch/" + id);
      if (b.is_object() && b["rows"][0].contains("task")) job = arrayJob(b);
    }
    ASSERT_FALSE(job.empty());
    EXPECT_EQ(b["status"], "running");
  }
  stopServe(s);
  EXPECT_FALSE(squeue(job).empty()) << "the array went on without the server";
  s = startServe("restart2", spool);
  ASSERT_GT(s.port, 0) << s.text;
  httplib::Client c("127.0.0.1", s.port);
  const json b = waitBatch(c, id, 120);
  ASSERT_EQ(b.value("status", ""), "done") << b.dump(1);
  for (const auto& row : b["rows"]) {
    EXPECT_EQ(row["status"], "done") << row.dump();
    EXPECT_EQ(row["t"], 300) << row.dump();
  }
  // New batches continue after the spool's ids.
  const auto next = c.Post("/api/batch", R"({"model": "pendulum", "set": {"solver.t_end": 0.01}, "sweep": {"bodies.ball.mass": [1]}})",
                           "application/json");
  ASSERT_TRUE(next);
  EXPECT_NE(json::parse(next->body)["id"], id);
  stopServe(s);
}

TEST(Slurm, ShellMetacharactersInNamesGetA400AndRunNothing) {
  REQUIRE_CLUSTER();
  const std::string spool = tempPath("spool_meta");
  const Server s = startServe("meta", spool);
  ASSERT_GT(s.port, 0) << s.text;
  httplib::Client c("127.0.0.1", s.port);
  const std::string before = shell("squeue -h -o %i").second;
  for (const std::string model : {"pendulum; touch /tmp/pwned", "$(touch /tmp/pwned)", "../models/pendulum", "`id`"}) {
    const json plan{{"executor", "slurm"}, {"model", model}, {"sweep", {{"bodies.ball.mass", {1}}}}};
    const auto r = c.Post("/api/batch", plan.dump(), "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << model << ": " << r->body;
  }
  // A path with metacharacters names nothing in the model: 400, nothing submitted.
  const json plan{{"executor", "slurm"}, {"model", "pendulum"}, {"sweep", {{"bodies.ball;rm -rf /.mass", {1}}}}};
  const auto r = c.Post("/api/batch", plan.dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400) << r->body;
  EXPECT_EQ(shell("squeue -h -o %i").second, before);
  EXPECT_TRUE(fs::is_empty(spool));
  EXPECT_FALSE(fs::exists("/tmp/pwned"));
  // A spool path Slurm's file patterns or the task script would misread is refused at start.
  const auto bad = shell(std::string(FLEXMBD_BINARY) + " serve --port 0 --ws-port 0 --models " + kModels +
                         " --no-results --spool '" + tempPath("a%jb") + "'");
  EXPECT_EQ(bad.first, 2) << bad.second;
  EXPECT_NE(bad.second.find("spool"), std::string::npos) << bad.second;
  stopServe(s);
}

}  // namespace
