#include "tradeoff_jobs.h"

#include <algorithm>

namespace flexmbd::server {

TradeoffJob::TradeoffJob(std::string id, std::string model, std::shared_ptr<PreparedTradeoff> prepared)
    : Job(std::move(id)), model_(std::move(model)), prepared_(std::move(prepared)) {
  total_ = tradeoffRuns(*prepared_);
}

TradeoffSnapshot TradeoffJob::snapshot() const {
  TradeoffSnapshot out;
  out.status = state();  // first: once it is final, so is the record below
  std::lock_guard<std::mutex> lock(m_);
  out.id = id();
  out.model = model_;
  out.running = running_;
  out.done = out.status == JobStatus::done ? total_ : done_;
  out.total = total_;
  out.errors = errors_;
  if (out.status == JobStatus::done || out.status == JobStatus::cancelled)
    out.report = std::make_shared<const TradeoffReport>(report_);
  return out;
}

JobStatus TradeoffJob::execute(const std::atomic<bool>& cancel) {
  std::shared_ptr<PreparedTradeoff> prepared;
  {
    std::lock_guard<std::mutex> lock(m_);
    prepared = std::move(prepared_);  // the model texts are not needed after the run
  }
  TradeoffReport report;
  std::vector<spec::Issue> errors;
  const bool ok = executeTradeoff(
      *prepared, report, errors,
      [&](int done, int total, const std::string& running) {
        std::lock_guard<std::mutex> lock(m_);
        done_ = done;
        total_ = std::max(total, done);
        running_ = running;
      },
      &cancel);
  std::lock_guard<std::mutex> lock(m_);
  report_ = std::move(report);
  errors_ = std::move(errors);
  running_.clear();
  return cancel ? JobStatus::cancelled : ok ? JobStatus::done : JobStatus::failed;
}

TradeoffJobs::TradeoffJobs(size_t max_queued, size_t keep)
    : queue_("trade-offs", "T", QueueLimits{max_queued, keep}, std::make_unique<LocalPool>(1)) {}

TradeoffJobs::~TradeoffJobs() { shutdown(); }

std::string TradeoffJobs::submit(std::shared_ptr<PreparedTradeoff> prepared,
                                 const std::string& model) {
  auto job = std::make_shared<TradeoffJob>(queue_.newId(), model, std::move(prepared));
  queue_.submit({job});
  return job->id();
}

// The queue holds only trade-offs (submit is its one way in).
bool TradeoffJobs::snapshot(const std::string& id, TradeoffSnapshot& out) const {
  const auto job = queue_.find(id);
  if (!job) return false;
  out = std::static_pointer_cast<TradeoffJob>(job)->snapshot();
  return true;
}

bool TradeoffJobs::cancel(const std::string& id) {
  const auto job = queue_.find(id);
  if (!job) return false;
  job->cancel();
  return true;
}

}  // namespace flexmbd::server
