// The run manager of `flexmbd serve` without HTTP: runs recorded (rows and frames, one frame
// per row), finished runs forgotten past the count and memory limits (oldest first, a batch
// keeping their last row), and shutdown cancelling what runs.
#include "runs.h"

#include "test_models.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace flexmbd::server {
namespace {

using testing::pendulum;

std::shared_ptr<Run> start(RunManager& m, const std::string& text = pendulum(0.1, 1e-3)) {
  std::vector<spec::Issue> issues;
  auto run = m.prepare(text, ".", "pend", issues);
  EXPECT_TRUE(run) << (issues.empty() ? "" : issues[0].path + ": " + issues[0].message);
  if (run) m.enqueue({run});
  return run;
}

void waitEnd(const Run& r) {
  for (int i = 0; i < 2000 && !r.finished(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(r.finished());
}

TEST(Runs, ARunRecordsOneFramePerRowAndItsBytes) {
  RunManager m(RunLimits{1});
  const auto r = start(m);
  waitEnd(*r);
  const RunStatus st = r->status();
  EXPECT_EQ(st.status, "done");
  EXPECT_EQ(st.rows, 101u);
  EXPECT_EQ(st.frames, 101u);
  Frame f;
  // 101 rows of t + 7 columns, and 101 frames of 7 coordinates (44 bytes) with their 7
  // velocities (float32: 28 bytes).
  EXPECT_EQ(r->bytes(), 101 * 8 * sizeof(double) + 101 * (44u + 28u));
  ASSERT_TRUE(r->frame(0, f));
  ASSERT_TRUE(f.v);
  EXPECT_EQ(f.v->size(), 7u);
  ASSERT_TRUE(r->frame(100, f));
  EXPECT_DOUBLE_EQ(f.t, 0.1);
  EXPECT_EQ(f.index, 100u);
  EXPECT_FALSE(r->frame(101, f));
  EXPECT_EQ(r->lastRow().size(), 8u);
}

TEST(Runs, FinishedRunsAreForgottenPastTheCountAndMemoryLimitsOldestFirst) {
  RunLimits limits;
  limits.workers = 1;
  limits.max_kept = 3;
  RunManager m(limits);
  std::vector<std::shared_ptr<server::Run>> runs;
  for (int i = 0; i < 5; ++i) {
    runs.push_back(start(m));
    waitEnd(*runs.back());
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the worker's bookkeeping
  EXPECT_EQ(m.find(runs[0]->id()), nullptr);
  EXPECT_EQ(m.find(runs[1]->id()), nullptr);
  EXPECT_NE(m.find(runs[4]->id()), nullptr);
  EXPECT_EQ(m.list().size(), 3u);
  // A forgotten run keeps its last row (for batch tables) and frees the rest.
  EXPECT_EQ(runs[0]->lastRow().size(), 8u);
  EXPECT_EQ(runs[0]->frameCount(), 0u);

  // Memory: one run holds 101 * 64 + 101 * (44 + 28) = 13736 bytes; a budget of 30000 keeps
  // two.
  RunLimits tight;
  tight.workers = 1;
  tight.max_kept_bytes = 30000;
  RunManager small(tight);
  std::vector<std::shared_ptr<server::Run>> more;
  for (int i = 0; i < 4; ++i) {
    more.push_back(start(small));
    waitEnd(*more.back());
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(small.list().size(), 2u);
  EXPECT_NE(small.find(more[3]->id()), nullptr);
}

TEST(Runs, ShutdownCancelsRunningAndQueuedRunsAndRefusesNewOnes) {
  RunLimits limits;
  limits.workers = 1;
  RunManager m(limits);
  const std::string longer = pendulum(1e4, 1);
  const auto running = start(m, longer), queued = start(m, longer);
  // Running, with its first row (a run stopped during its initial conditions has none: the
  // stop reaches them too, util/stop.h).
  for (int i = 0; i < 2000 && running->status().rows == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(running->status().status, "running");
  // Shutdown cancels within a step: the run ends at most one status refresh (an output
  // step of 1 s, or 1000 steps of 1 ms) after the time it had reached, far short of 1e4 s,
  // and keeps its rows.
  const double t_before = running->status().t;
  m.shutdown();
  EXPECT_EQ(running->status().status, "cancelled");
  EXPECT_LE(running->status().t, t_before + 2.0 + 1e-9);
  EXPECT_GE(running->status().rows, 1u);
  EXPECT_EQ(queued->status().status, "cancelled");
  std::vector<spec::Issue> issues;
  auto late = m.prepare(pendulum(), ".", "pend", issues);
  ASSERT_TRUE(late);
  try {
    m.enqueue({late});
    ADD_FAILURE() << "queued after shutdown";
  } catch (const RunRefused& e) {
    EXPECT_EQ(e.httpStatus(), 503);
  }
}

TEST(Runs, ARunOverItsCpuOrWallClockLimitEndsFailedWithTheReasonAndKeepsItsRows) {
  // 1e4 s of pendulum at h = 1 ms is seconds of CPU; the limits stop it within a step of
  // reaching them (util/stop.h), with the time it had reached.
  for (const bool cpu : {true, false}) {
    RunLimits limits;
    limits.workers = 1;
    (cpu ? limits.max_run_cpu_s : limits.max_run_wall_s) = 0.1;
    RunManager m(limits);
    const auto r = start(m, pendulum(1e4, 0.1));
    waitEnd(*r);
    const RunStatus st = r->status();
    EXPECT_EQ(st.status, "failed");
    EXPECT_NE(st.error.find(cpu ? "CPU-time limit of 0.1 s" : "wall-clock limit of 0.1 s"),
              std::string::npos)
        << st.error;
    EXPECT_GE(st.rows, 2u);
    EXPECT_LT(st.t, 1e4);
    std::vector<std::string> columns;
    std::vector<double> rows;
    r->results(columns, rows);
    // The last row is the last output step before it stopped.
    const double last = rows[rows.size() - columns.size() - 1];
    EXPECT_LE(last, st.t);
    EXPECT_GT(last, st.t - 0.1 - 1e-9);
  }
}

}  // namespace
}  // namespace flexmbd::server
