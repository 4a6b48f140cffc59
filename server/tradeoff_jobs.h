// Trade-off jobs of the server (POST /api/tradeoff): validated on the request's thread, then
// jobs of a job queue (jobs.h) of their own with one worker, so that they run one at a time
// and their CPU times compare; kept for reading until newer ones push them out. With a results
// folder (results_store.h) each is recorded when it starts and when it ends, and the recorded
// ones are listed again when the server starts. No HTTP here.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "jobs.h"
#include "tradeoff.h"

namespace flexmbd::server {

class ResultsStore;
class SlurmExecutor;
struct TradeoffRecord;

// A trade-off report as the server serves it: JSON, the table (CSV) and the plot (SVG).
struct TradeoffOutputs {
  nlohmann::ordered_json report;
  std::string csv, svg;
};

// A copy of a trade-off's state, safe to read without a lock.
struct TradeoffSnapshot {
  std::string id, model, running;  // running: the run in progress
  JobStatus status = JobStatus::queued;
  int done = 0, total = 0;
  std::vector<spec::Issue> errors;               // why it failed (the reference run)
  std::shared_ptr<const TradeoffReport> report;  // once it is done or cancelled (not recovered)
  std::shared_ptr<const TradeoffOutputs> outputs;  // the same report as served, recovered too
};

class TradeoffJob final : public Job {
 public:
  // `results`: where it is recorded (nullptr: nowhere).
  // `runner`: where its runs run (empty: on the job's thread).
  TradeoffJob(std::string id, std::string model, std::shared_ptr<PreparedTradeoff> prepared,
              std::shared_ptr<ResultsStore> results = nullptr, TradeoffRunner runner = {});
  // A recorded trade-off (final; one recorded before it ended is interrupted).
  explicit TradeoffJob(const TradeoffRecord& recovered);
  TradeoffSnapshot snapshot() const;
  // What the results folder keeps of it.
  TradeoffRecord record() const;

 protected:
  JobStatus execute(const std::atomic<bool>& cancel) override;
  void cancelledWhileQueued() override;
  void changed() override;

 private:
  // The report and what is served of it, with m_ held.
  void keep(TradeoffReport report);

  const std::string model_;
  const std::shared_ptr<ResultsStore> results_;
  const TradeoffRunner runner_;
  bool started_ = false;  // it has run (with m_)
  mutable std::mutex m_;
  std::shared_ptr<PreparedTradeoff> prepared_;  // released when it has run
  int done_ = 0, total_ = 0;
  std::string running_;
  std::vector<spec::Issue> errors_;
  std::shared_ptr<const TradeoffReport> report_;
  std::shared_ptr<const TradeoffOutputs> outputs_;
};

class TradeoffJobs {
 public:
  // At most `max_queued` jobs wait; the `keep` newest ended jobs are kept (ids T1, T2, ...).
  // With `results`, the trade-offs recorded there are listed first (ids continue after them).
  // With `slurm`, a trade-off may run its runs there (submit's executor "slurm").
  explicit TradeoffJobs(size_t max_queued = 4, size_t keep = 16,
                        std::shared_ptr<ResultsStore> results = nullptr,
                        std::shared_ptr<SlurmExecutor> slurm = nullptr);
  ~TradeoffJobs();  // shutdown()

  // The new job's id. Throws JobRefused when the queue is full (429) or stopping (503).
  // `executor`: "local" (this process, one trade-off at a time) or "slurm" (its reference,
  // then its grid as one array; std::invalid_argument without a Slurm executor).
  std::string submit(std::shared_ptr<PreparedTradeoff> prepared, const std::string& model,
                     const std::string& executor = "local");
  bool hasSlurm() const { return slurm_ != nullptr; }
  // False for an unknown id.
  bool snapshot(const std::string& id, TradeoffSnapshot& out) const;
  // Cancels a queued or running job; false for an unknown id.
  bool cancel(const std::string& id);
  // Cancels every job and joins the worker.
  void shutdown() { queue_.shutdown(); }

 private:
  JobQueue queue_;
  std::shared_ptr<ResultsStore> results_;
  std::shared_ptr<SlurmExecutor> slurm_;
};

}  // namespace flexmbd::server
