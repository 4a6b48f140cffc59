// The job layer of the server (server/jobs.h) without runs: the statuses as the REST API spells
// them, the lifecycle (queued -> running -> final; a queued job cancelled at once and never
// run), a submission accepted whole or refused whole (429), 503 once shut down, and finished
// jobs forgotten past the limit, oldest first; `interrupted`, shutdown's interrupt and jobs
// adopted from the results folder. Reference: docs/server.md, "Jobs".
#include "jobs.h"

#include "util/stop.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <sstream>
#include <thread>

namespace flexmbd::server {
namespace {

// Runs until released (done) or cancelled; counts its executions and releases.
class GateJob final : public Job {
 public:
  using Job::Job;
  GateJob(std::string id, JobStatus recovered) : Job(std::move(id), recovered) {}
  std::atomic<bool> open{false};
  std::atomic<int> executed{0}, released{0};
  std::size_t bytes() const override { return 10; }
  void release() override { ++released; }

 protected:
  JobStatus execute(const std::atomic<bool>& cancel) override {
    ++executed;
    while (!open && !cancel) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return cancel ? JobStatus::cancelled : JobStatus::done;
  }
};

std::shared_ptr<GateJob> gate(JobQueue& q) { return std::make_shared<GateJob>(q.newId()); }

void waitFor(const Job& j, JobStatus s) {
  for (int i = 0; i < 5000 && j.state() != s; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_EQ(j.state(), s);
}

TEST(Jobs, TheStatusesAreSpelledAsTheRestApiReturnsThem) {
  // interfaces.md section 3: "queued|running|done|failed|cancelled".
  EXPECT_STREQ(toString(JobStatus::queued), "queued");
  EXPECT_STREQ(toString(JobStatus::running), "running");
  EXPECT_STREQ(toString(JobStatus::done), "done");
  EXPECT_STREQ(toString(JobStatus::failed), "failed");
  EXPECT_STREQ(toString(JobStatus::cancelled), "cancelled");
  EXPECT_FALSE(isFinal(JobStatus::queued));
  EXPECT_FALSE(isFinal(JobStatus::running));
  EXPECT_TRUE(isFinal(JobStatus::done));
  EXPECT_TRUE(isFinal(JobStatus::failed));
  EXPECT_TRUE(isFinal(JobStatus::cancelled));
  EXPECT_TRUE(JobStatus::done == "done");
  EXPECT_TRUE(JobStatus::done != "failed");
  std::ostringstream out;
  out << JobStatus::cancelled;
  EXPECT_EQ(out.str(), "cancelled");
}

TEST(Jobs, AJobRunsToItsEndAndAQueuedOneIsCancelledAtOnceAndNeverRuns) {
  JobQueue q("jobs", "j", QueueLimits{}, std::make_unique<LocalPool>(1));
  EXPECT_EQ(q.slots(), 1);
  const auto first = gate(q), second = gate(q);
  EXPECT_EQ(first->id(), "j1");
  EXPECT_EQ(second->id(), "j2");
  q.submit({first, second});
  waitFor(*first, JobStatus::running);
  EXPECT_EQ(second->state(), JobStatus::queued);  // one worker
  EXPECT_TRUE(second->cancel());
  EXPECT_EQ(second->state(), JobStatus::cancelled);
  EXPECT_TRUE(second->cancelRequested());
  first->open = true;
  waitFor(*first, JobStatus::done);
  EXPECT_FALSE(first->cancel());  // it has ended: nothing changes
  EXPECT_EQ(first->state(), JobStatus::done);
  q.shutdown();
  EXPECT_EQ(first->executed, 1);
  EXPECT_EQ(second->executed, 0);
  EXPECT_EQ(q.list().size(), 2u);
  EXPECT_EQ(q.find("j2"), second);
  EXPECT_EQ(q.find("j3"), nullptr);
}

TEST(Jobs, ASubmissionIsAcceptedWholeOrRefusedWholeAndAStoppedQueueAnswers503) {
  QueueLimits limits;
  limits.max_queued = 2;
  JobQueue q("jobs", "j", limits, std::make_unique<LocalPool>(1));
  const auto running = gate(q);
  q.submit({running});
  waitFor(*running, JobStatus::running);
  const auto a = gate(q), b = gate(q), c = gate(q);
  try {
    q.submit({a, b, c});  // three do not fit in two places
    ADD_FAILURE() << "accepted past the limit";
  } catch (const JobRefused& e) {
    EXPECT_EQ(e.httpStatus(), 429);
    EXPECT_NE(std::string(e.what()).find("0 jobs are queued and 3 more do not fit (limit 2)"),
              std::string::npos) << e.what();
  }
  EXPECT_EQ(q.find(a->id()), nullptr);  // none of them was taken
  q.submit({a, b});
  EXPECT_EQ(q.list().size(), 3u);
  // Shutdown cancels the running job and the queued ones; later submissions get 503.
  q.shutdown();
  EXPECT_EQ(running->state(), JobStatus::cancelled);
  EXPECT_EQ(a->state(), JobStatus::cancelled);
  EXPECT_EQ(b->state(), JobStatus::cancelled);
  EXPECT_EQ(a->executed, 0);
  try {
    q.submit({c});
    ADD_FAILURE() << "accepted after shutdown";
  } catch (const JobRefused& e) {
    EXPECT_EQ(e.httpStatus(), 503);
  }
}

TEST(Jobs, FinishedJobsPastTheLimitsAreForgottenOldestFirst) {
  QueueLimits limits;
  limits.max_kept = 2;
  JobQueue q("jobs", "j", limits, std::make_unique<LocalPool>(1));
  std::vector<std::shared_ptr<GateJob>> jobs;
  for (int i = 0; i < 4; ++i) {
    jobs.push_back(gate(q));
    jobs.back()->open = true;
    q.submit({jobs.back()});
    waitFor(*jobs.back(), JobStatus::done);
  }
  q.shutdown();  // joins the worker: its bookkeeping after the last job is done
  ASSERT_EQ(q.list().size(), 2u);
  EXPECT_EQ(q.list()[0], jobs[2]);
  EXPECT_EQ(q.find(jobs[0]->id()), nullptr);
  EXPECT_EQ(jobs[0]->released, 1);
  EXPECT_EQ(jobs[1]->released, 1);
  EXPECT_EQ(jobs[3]->released, 0);
  // Bytes: 10 per finished job, a budget of 25 keeps two; an unfinished job (the oldest,
  // blocking one of two workers) is always kept.
  QueueLimits tight;
  tight.max_kept_bytes = 25;
  JobQueue small("jobs", "k", tight, std::make_unique<LocalPool>(2));
  const auto held = gate(small);
  small.submit({held});
  waitFor(*held, JobStatus::running);
  std::vector<std::shared_ptr<GateJob>> quick;
  for (int i = 0; i < 3; ++i) {
    quick.push_back(gate(small));
    quick.back()->open = true;
    small.submit({quick.back()});
    waitFor(*quick.back(), JobStatus::done);
  }
  // 30 bytes finished: the oldest finished job goes, the older unfinished one stays.
  for (int i = 0; i < 5000 && quick[0]->released == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(quick[0]->released, 1);
  EXPECT_EQ(small.find(quick[0]->id()), nullptr);
  EXPECT_EQ(small.find(held->id()), held);
  EXPECT_EQ(held->released, 0);
  // Once it has ended, it is the oldest finished one: 30 bytes again, and it goes.
  held->cancel();
  small.shutdown();
  const auto kept = small.list();
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0], quick[1]);
  EXPECT_EQ(kept[1], quick[2]);
  EXPECT_EQ(held->released, 1);
}

TEST(Jobs, InterruptedIsAFinalStatusAndEverySpellingReadsBack) {
  // docs/server.md, "Jobs": a job whose server stopped before it ended is "interrupted".
  EXPECT_STREQ(toString(JobStatus::interrupted), "interrupted");
  EXPECT_TRUE(isFinal(JobStatus::interrupted));
  for (JobStatus s : {JobStatus::queued, JobStatus::running, JobStatus::done, JobStatus::failed,
                      JobStatus::cancelled, JobStatus::interrupted}) {
    JobStatus back = JobStatus::failed;
    EXPECT_TRUE(fromString(toString(s), back));
    EXPECT_EQ(back, s);
  }
  JobStatus back;
  EXPECT_FALSE(fromString("finished", back));
  EXPECT_FALSE(fromString("", back));
}

TEST(Jobs, ShutdownInterruptsWhatRunsButAClientsCancelStaysTheirs) {
  JobQueue q("jobs", "j", QueueLimits{}, std::make_unique<LocalPool>(2));
  const auto a = gate(q), b = gate(q);
  q.submit({a, b});
  waitFor(*a, JobStatus::running);
  waitFor(*b, JobStatus::running);
  EXPECT_TRUE(b->cancel());  // a client's
  q.shutdown();
  // Both end cancelled (the shutdown's contract); only the one nobody asked to stop says so.
  EXPECT_EQ(a->state(), JobStatus::cancelled);
  EXPECT_EQ(b->state(), JobStatus::cancelled);
  EXPECT_TRUE(a->interrupted());
  EXPECT_FALSE(b->interrupted());
}

// Stops when its thread's checks say so (util/stop.h), as a run does.
class CheckingJob final : public Job {
 public:
  using Job::Job;
  std::size_t bytes() const override { return 10; }

 protected:
  JobStatus execute(const std::atomic<bool>& cancel) override {
    StopScope scope(&cancel);
    while (stopRequested() == StopReason::none) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return JobStatus::cancelled;
  }
};

TEST(JobsDeathTest, AJobTheProcessWideShutdownStopsBeforeTheQueuesInterruptIsInterrupted) {
  // serve's SIGTERM: requestShutdown() first (every check sees it), the queue's shutdown
  // after. A job that stops in between is the server's doing, not a client's cancel: it
  // is interrupted (seen in CI as a run recorded "cancelled"). In a child process: the
  // shutdown is process-wide and for good.
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        JobQueue q("jobs", "j", QueueLimits{}, std::make_unique<LocalPool>(1));
        const auto a = std::make_shared<CheckingJob>(q.newId());
        q.submit({a});
        for (int i = 0; i < 5000 && a->state() != JobStatus::running; ++i)
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        requestShutdown();
        for (int i = 0; i < 5000 && !isFinal(a->state()); ++i)
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        const bool ok = a->state() == JobStatus::cancelled && a->interrupted();
        q.shutdown();
        std::_Exit(ok ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST(Jobs, AdoptedJobsAreListedInTheirFinalStateAndNewIdsContinueAfterThem) {
  JobQueue q("jobs", "j", QueueLimits{}, std::make_unique<LocalPool>(1));
  const auto done = std::make_shared<GateJob>("j3", JobStatus::done);
  const auto cut = std::make_shared<GateJob>("j12", JobStatus::running);  // recorded unfinished
  q.adopt({done, cut});
  EXPECT_EQ(cut->state(), JobStatus::interrupted);  // never listed as running or done
  EXPECT_EQ(q.list().size(), 2u);
  EXPECT_EQ(q.find("j12"), cut);
  q.reserve("j20");
  q.reserve("x99");    // another queue's: ignored
  q.reserve("j0x7");   // not a serial: ignored
  EXPECT_EQ(q.newId(), "j21");
  EXPECT_EQ(done->executed, 0);
}

}  // namespace
}  // namespace flexmbd::server
