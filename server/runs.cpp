#include "runs.h"

#include <algorithm>
#include <cmath>

#include "model_loader.h"
#include "results_store.h"
#include "scene.h"
#include "simulation.h"
#include "slurm.h"
#include "spool.h"
#include "util/cpu_clock.h"

namespace flexmbd::server {

Run::Run(std::string id) : Job(std::move(id)) {}

Run::Run(RunRecord r)
    : Job(r.status.id, r.status.status), model_(r.status.model), scene_(std::move(r.scene)),
      live_(r.live), output_step_(r.output_step), st_(r.status), columns_(std::move(r.columns)),
      rows_(std::move(r.rows)) {
  started_ = true;
  if (!isFinal(r.status.status)) {
    st_.status = JobStatus::interrupted;
    st_.error = "interrupted: the server stopped before the run ended (recorded at t = " +
                std::to_string(r.status.t) + " s)";
  }
}

void Run::changed() {
  ++version_;
  // A cancel asked of a running run changes nothing to record yet.
  if (state() == JobStatus::running && started_.exchange(true)) return;
  if (on_change_) on_change_(*this);
}

RunRecord Run::record(Keep keep) const {
  RunRecord r;
  r.status = status();
  if (r.status.status == JobStatus::cancelled && interrupted()) {
    r.status.status = JobStatus::interrupted;
    r.status.error = "interrupted: the server stopped at t = " + std::to_string(r.status.t) + " s";
  }
  r.live = live_;
  r.output_step = output_step_;
  r.columns = columns_;
  if (keep != Keep::last_row) r.scene = scene_;
  if (keep == Keep::all) results(r.columns, r.rows);
  if (keep == Keep::last_row) r.rows = lastRow();
  return r;
}

RunStatus Run::status() const {
  const JobStatus state = this->state();  // first: once it is final, so is the record below
  const bool pending = task().state == "PENDING";  // the Job's lock, before the run's
  std::lock_guard<std::mutex> lock(m_);
  RunStatus s = st_;
  s.status = state;
  // A task its cluster has not started yet is queued there.
  if (state == JobStatus::running && pending) s.status = JobStatus::queued;
  s.rows = columns_.empty() ? 0 : rows_.size() / (columns_.size() + 1);
  s.frames = frames_.size();
  return s;
}

void Run::results(std::vector<std::string>& columns, std::vector<double>& rows) const {
  std::lock_guard<std::mutex> lock(m_);
  columns = columns_;
  rows = rows_;
}

std::vector<double> Run::lastRow() const {
  std::lock_guard<std::mutex> lock(m_);
  const std::size_t w = columns_.size() + 1;
  if (rows_.size() < w) return {};
  return {rows_.end() - static_cast<long>(w), rows_.end()};
}

std::size_t Run::frameCount() const {
  std::lock_guard<std::mutex> lock(m_);
  return frames_.size();
}

bool Run::frame(std::size_t i, Frame& out) const {
  std::lock_guard<std::mutex> lock(m_);
  if (i >= frames_.size()) return false;
  out = frames_[i];
  return true;
}

bool Run::latestFrame(Frame& out) const {
  std::lock_guard<std::mutex> lock(m_);
  if (!latest_.bytes) return false;
  out = latest_;
  return true;
}

bool Run::paraviewInput(std::shared_ptr<const spec::Model>& spec, std::vector<Frame>& frames,
                        std::string& why) const {
  const JobStatus state = this->state();
  std::lock_guard<std::mutex> lock(m_);
  const std::string run = "run " + st_.id;
  const std::size_t rows = rows_.size() / (columns_.size() + 1);
  if (!isFinal(state))
    why = run + " is " + toString(state) + ": ParaView files need a finished run";
  else if (rows == 0)
    why = run + " has no rows";
  else if (!spec_ || (frames_.empty() && frame_bytes_ == 0 && !st_.frames_truncated))
    why = run + " has no recorded frames (recovered after a restart, run by another "
                "executor, or forgotten to make room)";
  else if (st_.frames_truncated)
    why = run + " reached the recording limit: its later frames were not kept";
  else if (frames_.size() < rows)
    why = run + " no longer keeps all its frames";
  else
    why.clear();
  if (!why.empty()) return false;
  spec = spec_;
  frames = frames_;
  return true;
}

std::size_t Run::bytes() const {
  std::lock_guard<std::mutex> lock(m_);
  return rows_.size() * sizeof(double) + frame_bytes_;
}

void Run::release() {
  std::lock_guard<std::mutex> lock(m_);
  const std::size_t w = columns_.size() + 1;
  if (rows_.size() > w) rows_.erase(rows_.begin(), rows_.end() - static_cast<long>(w));
  rows_.shrink_to_fit();
  frames_.clear();
  frames_.shrink_to_fit();
  frame_bytes_ = 0;
  latest_ = Frame{};
  spec_.reset();  // (its modes files' matrices too)
}

JobStatus Run::absorb(const TaskOutcome& o) {
  std::lock_guard<std::mutex> lock(m_);
  if (!o.columns.empty() || columns_.empty()) columns_ = o.columns;
  rows_ = o.rows;
  st_.t = o.t;
  st_.steps = o.steps;
  st_.cpu_s = o.cpu_s;
  st_.warnings = o.warnings;
  st_.newton_iterations = o.newton_iterations;
  st_.factorizations = o.factorizations;
  st_.rejected = o.rejected;
  st_.error = o.error;
  if (o.status == "cancelled" && st_.error.empty()) st_.error = "cancelled at t = " + std::to_string(o.t) + " s";
  if (o.status != "ok" && o.status != "cancelled" && st_.error.empty())
    st_.error = "the task ended " + o.status + " (exit code " + std::to_string(o.exit_code) + ")";
  if (o.status == "failed" && o.exit_code > 0) st_.error += " (exit code " + std::to_string(o.exit_code) + ")";
  return o.status == "ok"          ? JobStatus::done
         : o.status == "cancelled" ? JobStatus::cancelled
                                   : JobStatus::failed;
}

void Run::cancelledWhileQueued() {
  std::lock_guard<std::mutex> lock(m_);
  st_.error = "cancelled before it started";
  sim_.reset();
}

JobStatus Run::execute(const std::atomic<bool>& cancel) {
  std::unique_ptr<Simulation> sim;
  {
    std::lock_guard<std::mutex> lock(m_);
    sim = std::move(sim_);
  }
  const double cpu0 = threadCpuSeconds();
  const double h = sim->model().solver.step;
  std::string bytes;
  std::uint32_t index = 0;
  auto onRow = [&](double t, const std::vector<double>& values) {
    encodeFrame(index, t, sim->state().q, bytes);
    const Eigen::VectorXd& v = sim->state().v;
    Frame f{t, index++, std::make_shared<const std::string>(bytes),
            std::make_shared<const std::vector<float>>(v.data(), v.data() + v.size())};
    const std::size_t size = f.bytes->size() + 4 * f.v->size();
    {
      std::lock_guard<std::mutex> lock(m_);
      rows_.push_back(t);
      rows_.insert(rows_.end(), values.begin(), values.end());
      st_.t = t;
      st_.steps = h > 0 ? std::lround(t / h) : 0;
      st_.cpu_s = threadCpuSeconds() - cpu0;
      latest_ = f;
      if (frame_bytes_ + size <= max_frame_bytes_) {
        frame_bytes_ += size;
        frames_.push_back(std::move(f));
      } else {
        st_.frames_truncated = true;
      }
    }
    ++version_;
  };
  auto progress = [&](double t, long steps) {
    std::lock_guard<std::mutex> lock(m_);
    st_.t = t;
    st_.steps = steps;
    st_.cpu_s = threadCpuSeconds() - cpu0;
  };
  RunResult r;
  try {
    r = sim->run(onRow, progress, &cancel, StopLimits{max_wall_s_, max_cpu_s_});
  } catch (const std::exception& e) {  // a bug, not a model problem: the run fails with it
    r.status = "failed";
    r.error = std::string("internal error: ") + e.what();
  }
  sim.reset();
  const JobStatus end = r.status == "ok"          ? JobStatus::done
                        : r.status == "cancelled" ? JobStatus::cancelled
                                                  : JobStatus::failed;
  {
    std::lock_guard<std::mutex> lock(m_);
    st_.error = r.error;
    if (r.status == "cancelled" && st_.error.empty())
      st_.error = "cancelled at t = " + std::to_string(r.t) + " s";
    st_.t = r.t;
    st_.steps = r.stats.steps;
    st_.cpu_s = r.cpu_s;
    st_.warnings = r.warnings;
    st_.newton_iterations = r.stats.newton_iterations;
    st_.factorizations = r.stats.factorizations;
    st_.rejected = r.stats.rejected;
  }
  return end;
}

std::size_t Batch::finished() const {
  return static_cast<std::size_t>(
      std::count_if(runs.begin(), runs.end(), [](const auto& r) { return r->finished(); }));
}

RunManager::RunManager(const RunLimits& limits, std::shared_ptr<ResultsStore> results)
    : limits_(limits), results_(std::move(results)),
      queue_("runs", "r", QueueLimits{limits.max_queued, limits.max_kept, limits.max_kept_bytes},
             std::make_unique<LocalPool>(limits.workers)) {
  if (results_) recover();
}

// The recorded runs and batches, in id order. One recorded before it ended (the server died)
// comes back interrupted, and is recorded again so (final: the quota may remove it).
void RunManager::recover() {
  std::map<std::string, std::shared_ptr<Run>> by_id;
  std::vector<std::shared_ptr<Job>> jobs;
  for (RunRecord& r : results_->takeRuns()) {
    const bool final = isFinal(r.status.status);
    auto run = std::shared_ptr<Run>(new Run(std::move(r)));
    if (!final) results_->save(run->record(Run::Keep::all));
    by_id[run->id()] = run;
    jobs.push_back(run);
  }
  queue_.adopt(jobs);
  std::lock_guard<std::mutex> lock(m_);
  for (const BatchRecord& r : results_->takeBatches()) {
    auto b = std::make_shared<Batch>(Batch{r.id, r.model, "local", r.paths, r.values, r.columns, {}});
    for (const RunRecord& rr : r.runs) {
      queue_.reserve(rr.status.id);  // a run forgotten or never started keeps its id
      const auto it = by_id.find(rr.status.id);
      b->runs.push_back(it != by_id.end() ? it->second : std::shared_ptr<Run>(new Run(rr)));
    }
    next_batch_ = std::max(next_batch_, std::stol(r.id.substr(1)) + 1);
    keepBatch(b);
    if (!r.final) recordBatch(*b);
  }
}

void RunManager::keepBatch(std::shared_ptr<Batch> b) {
  for (const auto& run : b->runs) batch_of_[run->id()] = b->id;
  batches_[b->id] = b;
  batch_order_.push_back(b->id);
  while (batch_order_.size() > limits_.max_batches_kept) {
    for (const auto& run : batches_[batch_order_.front()]->runs) batch_of_.erase(run->id());
    batches_.erase(batch_order_.front());
    batch_order_.pop_front();
  }
}

// Under m_: the record of the batch's last change is the last one saved.
void RunManager::recordBatch(const Batch& b) {
  BatchRecord r{b.id, b.model, b.paths, b.values, b.columns, {}, b.finished() == b.runs.size()};
  for (const auto& run : b.runs) r.runs.push_back(run->record(Run::Keep::last_row));
  results_->save(std::move(r));
}

void RunManager::persist(const Run& run) {
  const JobStatus s = run.state();
  if (s == JobStatus::running) {
    results_->save(run.record(Run::Keep::marker));
    return;
  }
  if (!isFinal(s)) return;
  // A run the shutdown stopped before it started has nothing to keep (its batch lists it).
  if (run.started() || !run.interrupted()) results_->save(run.record(Run::Keep::all));
  std::lock_guard<std::mutex> lock(m_);
  const auto of = batch_of_.find(run.id());
  if (of == batch_of_.end()) return;
  const auto& b = batches_.at(of->second);
  if (b->finished() == b->runs.size()) recordBatch(*b);
}

RunManager::~RunManager() { shutdown(); }

std::shared_ptr<Run> RunManager::prepare(const std::string& text, const std::string& base_dir,
                                         const std::string& model_name,
                                         std::vector<spec::Issue>& issues, bool live) {
  return prepare(loadModel(text, base_dir), model_name, issues, live);
}

std::shared_ptr<Run> RunManager::prepare(LoadedModel loaded, const std::string& model_name,
                                         std::vector<spec::Issue>& issues, bool live,
                                         const std::optional<std::string>& task_base_dir) {
  issues = std::move(loaded.issues);
  if (!issues.empty() || !loaded.sim) return nullptr;
  const spec::Model& model = loaded.spec;
  const spec::Solver& so = model.solver;
  std::unique_ptr<Simulation> sim = std::move(loaded.sim);
  if (so.analysis != "static") {
    const double rows = std::floor(so.t_end / std::max(so.output_step.value_or(so.step), so.step)) + 2;
    const double width = static_cast<double>(sim->columns().size() + 1);
    if (rows * width > static_cast<double>(limits_.max_result_values)) {
      issues.push_back({"solver.output_step",
                        "the run would record " + std::to_string(std::lround(rows)) + " rows of " +
                            std::to_string(std::lround(width)) + " values, above the server's limit of " +
                            std::to_string(limits_.max_result_values) +
                            " values per run: raise output_step or shorten t_end"});
      return nullptr;
    }
  }
  auto run = std::shared_ptr<Run>(new Run(queue_.newId()));
  run->model_ = model_name.empty() ? model.name : model_name;
  run->live_ = live;
  run->output_step_ = so.output_step.value_or(so.step);
  run->max_frame_bytes_ = limits_.max_frame_bytes;
  run->max_wall_s_ = limits_.max_run_wall_s;
  run->max_cpu_s_ = limits_.max_run_cpu_s;
  run->columns_ = sim->columns();
  run->scene_ = sceneMessage(*sim, run->id(), run->model_);
  run->st_.id = run->id();
  run->st_.model = run->model_;
  run->st_.t_end = so.analysis == "static" ? 1.0 : so.t_end;
  run->spec_ = std::make_shared<const spec::Model>(model);
  run->sim_ = std::move(sim);
  if (task_base_dir) run->task_model_ = taskModelText(model, *task_base_dir);
  if (results_) run->on_change_ = [this](const Run& r) { persist(r); };
  return run;
}

void RunManager::enqueue(const std::vector<std::shared_ptr<Run>>& runs) {
  queue_.submit({runs.begin(), runs.end()});
}

std::shared_ptr<Batch> RunManager::submitBatch(Batch batch) {
  std::lock_guard<std::mutex> lock(m_);
  const std::string id = "b" + std::to_string(next_batch_);
  const bool remote = batch.executor != "local";
  if (remote) {
    // Its record is the spool (written before the array is submitted), not the results folder.
    for (const auto& run : batch.runs) run->on_change_ = nullptr;
    if (!slurm_ || batch.executor != "slurm") throw std::invalid_argument("no executor '" + batch.executor + "'");
    slurm_->stage(id, {batch.runs.begin(), batch.runs.end()});  // JobRefused: no room in the spool
    // The batch's record before its array is submitted: a restart lists it whenever it stops.
    SpoolBatch sb{id, batch.model, batch.paths, batch.values, batch.columns, {}};
    for (const auto& run : batch.runs)
      sb.runs.push_back({run->id(), run->model(), run->columns(), run->status().t_end});
    try {
      slurm_->spool().writeBatch(sb);
    } catch (const std::exception&) {
      // The array runs; only a restart cannot list the batch again.
    }
  }
  try {
    queue_.submit({batch.runs.begin(), batch.runs.end()}, batch.executor, id);
  } catch (const std::exception&) {
    if (remote) slurm_->unstage(id);
    throw;
  }
  ++next_batch_;
  batch.id = id;
  auto b = std::make_shared<Batch>(std::move(batch));
  keepBatch(b);
  if (!remote && results_) recordBatch(*b);
  return b;
}

void RunManager::useSlurm(std::shared_ptr<SlurmExecutor> slurm) {
  slurm_ = slurm;
  queue_.addExecutor("slurm", slurm);
  // The spool's batches, oldest first: each again with its runs, followed to their end.
  for (const std::string& name : slurm->spool().list()) {
    const auto sb = slurm->spool().readBatch(name);
    // A batch's folder is "b" and its serial number; anything else is not one of ours.
    if (!sb || sb->id.size() < 2 || sb->id.size() > 16 || sb->id[0] != 'b' ||
        sb->id.find_first_not_of("0123456789", 1) != std::string::npos)
      continue;
    auto b = std::make_shared<Batch>(Batch{sb->id, sb->model, "slurm", sb->paths, sb->values, sb->columns, {}});
    std::vector<std::shared_ptr<Job>> jobs;
    for (const auto& entry : sb->runs) {
      auto run = std::shared_ptr<Run>(new Run(entry.id));
      run->model_ = entry.model;
      run->columns_ = entry.columns;
      run->st_.id = entry.id;
      run->st_.model = entry.model;
      run->st_.t_end = entry.t_end;
      b->runs.push_back(run);
      jobs.push_back(run);
    }
    {
      std::lock_guard<std::mutex> lock(m_);
      next_batch_ = std::max(next_batch_, std::stol(sb->id.substr(1)) + 1);
      keepBatch(b);
    }
    queue_.resume(jobs, "slurm", sb->id);
  }
}

// The queue holds only runs (enqueue is its one way in).
std::shared_ptr<Run> RunManager::find(const std::string& id) const {
  return std::static_pointer_cast<Run>(queue_.find(id));
}

std::shared_ptr<Batch> RunManager::findBatch(const std::string& id) const {
  std::lock_guard<std::mutex> lock(m_);
  const auto it = batches_.find(id);
  return it == batches_.end() ? nullptr : it->second;
}

std::vector<std::shared_ptr<Run>> RunManager::list() const {
  std::vector<std::shared_ptr<Run>> out;
  for (const auto& j : queue_.list()) out.push_back(std::static_pointer_cast<Run>(j));
  return out;
}

}  // namespace flexmbd::server
