// Trade-off jobs of the server (POST /api/tradeoff): validated on the request's thread, then
// jobs of a job queue (jobs.h) of their own with one worker, so that they run one at a time
// and their CPU times compare; kept for reading until newer ones push them out. No HTTP here.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "jobs.h"
#include "tradeoff.h"

namespace flexmbd::server {

// A copy of a trade-off's state, safe to read without a lock.
struct TradeoffSnapshot {
  std::string id, model, running;  // running: the run in progress
  JobStatus status = JobStatus::queued;
  int done = 0, total = 0;
  std::vector<spec::Issue> errors;               // why it failed (the reference run)
  std::shared_ptr<const TradeoffReport> report;  // once it is done or cancelled
};

class TradeoffJob final : public Job {
 public:
  TradeoffJob(std::string id, std::string model, std::shared_ptr<PreparedTradeoff> prepared);
  TradeoffSnapshot snapshot() const;

 protected:
  JobStatus execute(const std::atomic<bool>& cancel) override;

 private:
  const std::string model_;
  mutable std::mutex m_;
  std::shared_ptr<PreparedTradeoff> prepared_;  // released when it has run
  int done_ = 0, total_ = 0;
  std::string running_;
  std::vector<spec::Issue> errors_;
  TradeoffReport report_;
};

class TradeoffJobs {
 public:
  // At most `max_queued` jobs wait; the `keep` newest ended jobs are kept (ids T1, T2, ...).
  explicit TradeoffJobs(size_t max_queued = 4, size_t keep = 16);
  ~TradeoffJobs();  // shutdown()

  // The new job's id. Throws JobRefused when the queue is full (429) or stopping (503).
  std::string submit(std::shared_ptr<PreparedTradeoff> prepared, const std::string& model);
  // False for an unknown id.
  bool snapshot(const std::string& id, TradeoffSnapshot& out) const;
  // Cancels a queued or running job; false for an unknown id.
  bool cancel(const std::string& id);
  // Cancels every job and joins the worker.
  void shutdown() { queue_.shutdown(); }

 private:
  JobQueue queue_;
};

}  // namespace flexmbd::server
