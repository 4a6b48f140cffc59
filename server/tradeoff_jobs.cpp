#include "tradeoff_jobs.h"

#include <algorithm>

#include "results_store.h"
#include "slurm.h"

namespace flexmbd::server {

TradeoffJob::TradeoffJob(std::string id, std::string model, std::shared_ptr<PreparedTradeoff> prepared,
                         std::shared_ptr<ResultsStore> results, TradeoffRunner runner)
    : Job(std::move(id)), model_(std::move(model)), results_(std::move(results)),
      runner_(std::move(runner)), prepared_(std::move(prepared)) {
  total_ = tradeoffRuns(*prepared_);
}

TradeoffJob::TradeoffJob(const TradeoffRecord& r)
    : Job(r.id, r.status), model_(r.model), done_(r.done), total_(r.total), errors_(r.errors),
      outputs_(r.outputs) {
  if (!isFinal(r.status))
    errors_.push_back({"", "interrupted: the server stopped before the trade-off ended"});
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
  if (out.status == JobStatus::done || out.status == JobStatus::cancelled) {
    out.report = report_;
    out.outputs = outputs_;
  } else if (out.status == JobStatus::interrupted) {
    out.outputs = outputs_;  // recovered: the report of a trade-off interrupted at shutdown
  }
  return out;
}

TradeoffRecord TradeoffJob::record() const {
  const TradeoffSnapshot s = snapshot();
  TradeoffRecord r{s.id, s.model, s.status, s.done, s.total, s.errors, s.outputs};
  // Cancelled by the server's shutdown, not by a client.
  if (s.status == JobStatus::cancelled && interrupted()) {
    r.status = JobStatus::interrupted;
    r.errors.push_back({"", "interrupted: the server stopped before the trade-off ended"});
  }
  return r;
}

void TradeoffJob::changed() {
  if (!results_) return;
  const JobStatus s = state();
  {
    std::lock_guard<std::mutex> lock(m_);
    if (s == JobStatus::running) {
      if (started_) return;  // a cancel asked of it changes nothing to record yet
      started_ = true;
    }
    // One that never started and was stopped by the shutdown leaves nothing to keep.
    if (isFinal(s) && !started_ && interrupted()) return;
  }
  if (s == JobStatus::running || isFinal(s)) results_->save(record());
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
      &cancel, runner_);
  const JobStatus end = cancel ? JobStatus::cancelled : ok ? JobStatus::done : JobStatus::failed;
  std::lock_guard<std::mutex> lock(m_);
  if (end != JobStatus::failed) keep(std::move(report));
  errors_ = std::move(errors);
  running_.clear();
  return end;
}

void TradeoffJob::cancelledWhileQueued() {
  std::lock_guard<std::mutex> lock(m_);
  keep(TradeoffReport{});  // an empty report, as for any cancelled one
}

// Rendered once: what GET /api/tradeoff/{id} serves, and the results folder keeps.
void TradeoffJob::keep(TradeoffReport report) {
  outputs_ = std::make_shared<const TradeoffOutputs>(
      TradeoffOutputs{tradeoffJson(report), tradeoffCsv(report), workPrecisionSvg(report)});
  report_ = std::make_shared<const TradeoffReport>(std::move(report));
}

TradeoffJobs::TradeoffJobs(size_t max_queued, size_t keep, std::shared_ptr<ResultsStore> results,
                           std::shared_ptr<SlurmExecutor> slurm)
    : queue_("trade-offs", "T", QueueLimits{max_queued, keep}, std::make_unique<LocalPool>(1)),
      results_(std::move(results)), slurm_(std::move(slurm)) {
  if (!results_) return;
  std::vector<std::shared_ptr<Job>> recovered;
  for (const TradeoffRecord& r : results_->takeTradeoffs()) {
    auto job = std::make_shared<TradeoffJob>(r);
    // Recorded before it ended: recorded again as interrupted, so that the quota may remove it.
    if (!isFinal(r.status)) results_->save(job->record());
    recovered.push_back(std::move(job));
  }
  queue_.adopt(recovered);
}

TradeoffJobs::~TradeoffJobs() { shutdown(); }

std::string TradeoffJobs::submit(std::shared_ptr<PreparedTradeoff> prepared,
                                 const std::string& model, const std::string& executor) {
  if (executor != "local" && (executor != "slurm" || !slurm_))
    throw std::invalid_argument("no executor '" + executor + "' for trade-offs");
  const std::string id = queue_.newId();
  // On Slurm the job itself only waits for its arrays (one trade-off at a time still).
  auto job = std::make_shared<TradeoffJob>(id, model, std::move(prepared), results_,
                                           executor == "slurm" ? slurm_->tradeoffRunner(id) : TradeoffRunner{});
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
