// The run manager of `flexmbd serve` without HTTP: runs recorded (rows and frames, one frame
// per row), finished runs forgotten past the count and memory limits (oldest first, a batch
// keeping their last row), and shutdown cancelling what runs.
#include "runs.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace flexmbd::server {
namespace {

const char* kPendulum = R"J({"name": "pend",
  "bodies": [{"name": "ball", "type": "rigid", "mass": 1, "inertia": [0.001, 0.001, 0.001],
              "position": [1, 0, 0]}],
  "joints": [{"name": "pivot", "type": "revolute", "axis": [0, 1, 0],
              "a": {"body": "ball", "point": [-1, 0, 0]}, "b": {"body": "ground"}}],
  "sensors": [{"name": "ball", "type": "position", "at": {"body": "ball"}}],
  "solver": {"t_end": 0.1, "integrator": "hht", "step": 1e-3, "output_step": 1e-3}})J";

std::shared_ptr<Run> start(RunManager& m, const std::string& text = kPendulum) {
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
  // 101 rows of t + 3 columns, and 101 frames of 7 coordinates (44 bytes).
  EXPECT_EQ(r->bytes(), 101 * 4 * sizeof(double) + 101 * 44u);
  Frame f;
  ASSERT_TRUE(r->frame(100, f));
  EXPECT_DOUBLE_EQ(f.t, 0.1);
  EXPECT_EQ(f.index, 100u);
  EXPECT_FALSE(r->frame(101, f));
  EXPECT_EQ(r->lastRow().size(), 4u);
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
  EXPECT_EQ(runs[0]->lastRow().size(), 4u);
  EXPECT_EQ(runs[0]->frameCount(), 0u);

  // Memory: one run holds 101 * 32 + 101 * 44 = 7676 bytes; a budget of 20000 keeps two.
  RunLimits tight;
  tight.workers = 1;
  tight.max_kept_bytes = 20000;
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
  std::string longer = kPendulum;
  longer.replace(longer.find("\"t_end\": 0.1"), 12, "\"t_end\": 1e4");
  longer.replace(longer.find("\"output_step\": 1e-3"), 19, "\"output_step\": 1");
  const auto running = start(m, longer), queued = start(m, longer);
  for (int i = 0; i < 200 && running->status().status != "running"; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  m.shutdown();
  EXPECT_EQ(running->status().status, "cancelled");
  EXPECT_LT(running->status().t, 1e4);
  EXPECT_EQ(queued->status().status, "cancelled");
  std::vector<spec::Issue> issues;
  auto late = m.prepare(kPendulum, ".", "pend", issues);
  ASSERT_TRUE(late);
  try {
    m.enqueue({late});
    ADD_FAILURE() << "queued after shutdown";
  } catch (const RunRefused& e) {
    EXPECT_EQ(e.httpStatus(), 503);
  }
}

}  // namespace
}  // namespace flexmbd::server
