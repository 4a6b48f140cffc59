#include "jobs.h"

#include "util/stop.h"

#include <algorithm>
#include <ostream>

namespace flexmbd::server {

const char* toString(JobStatus s) {
  switch (s) {
    case JobStatus::queued: return "queued";
    case JobStatus::running: return "running";
    case JobStatus::done: return "done";
    case JobStatus::failed: return "failed";
    case JobStatus::cancelled: return "cancelled";
    case JobStatus::interrupted: return "interrupted";
  }
  return "failed";
}

bool fromString(std::string_view name, JobStatus& out) {
  for (JobStatus s : {JobStatus::queued, JobStatus::running, JobStatus::done, JobStatus::failed,
                      JobStatus::cancelled, JobStatus::interrupted})
    if (name == toString(s)) {
      out = s;
      return true;
    }
  return false;
}

bool isFinal(JobStatus s) { return s != JobStatus::queued && s != JobStatus::running; }

bool operator==(JobStatus s, std::string_view name) { return name == toString(s); }
bool operator!=(JobStatus s, std::string_view name) { return !(s == name); }
std::ostream& operator<<(std::ostream& out, JobStatus s) { return out << toString(s); }

// ---- Job ------------------------------------------------------------------------------------

Job::Job(std::string id, JobStatus recovered) : id_(std::move(id)), state_(recovered) {
  if (!isFinal(recovered)) state_ = JobStatus::interrupted;
}

JobStatus Job::state() const {
  std::lock_guard<std::mutex> lock(m_);
  return state_;
}

bool Job::cancel() {
  {
    std::lock_guard<std::mutex> lock(m_);
    if (isFinal(state_)) return false;
    cancel_ = true;
    if (state_ == JobStatus::queued) {
      state_ = JobStatus::cancelled;
      // Under the lock: a reader of state() then sees the job's own record of it too.
      cancelledWhileQueued();
    }
  }
  changed();
  return true;
}

bool Job::interrupt() {
  {
    std::lock_guard<std::mutex> lock(m_);
    if (isFinal(state_)) return false;
    if (!cancel_) interrupted_ = true;  // a client's cancel came first: it stays theirs
  }
  return cancel();
}

bool Job::begin() {
  {
    std::lock_guard<std::mutex> lock(m_);
    if (state_ != JobStatus::queued) return false;  // cancelled while it waited
    state_ = JobStatus::running;
  }
  changed();
  return true;
}

bool Job::finish(JobStatus end) {
  if (!isFinal(end)) end = JobStatus::failed;
  {
    std::lock_guard<std::mutex> lock(m_);
    if (isFinal(state_)) return false;
    // Stopped by the process-wide shutdown (util/stop.h) before the queue's interrupt()
    // reached it, and no client asked: the server interrupted it.
    if (end == JobStatus::cancelled && !cancel_ && shutdownRequested()) interrupted_ = true;
    state_ = end;
  }
  changed();
  return true;
}

void Job::run() {
  if (!begin()) return;
  JobStatus end = JobStatus::failed;
  try {
    end = execute(cancel_);
  } catch (const std::exception&) {  // a job records its own errors; this is the last guard
    end = JobStatus::failed;
  }
  finish(end);
}

JobStatus Job::absorb(const TaskOutcome& outcome) {
  return outcome.status == "ok" ? JobStatus::done
         : outcome.status == "cancelled" ? JobStatus::cancelled
                                         : JobStatus::failed;
}

void Job::endTask(const TaskOutcome& outcome) {
  if (finished()) return;
  JobStatus end = JobStatus::failed;
  try {
    end = absorb(outcome);
  } catch (const std::exception&) {
    end = JobStatus::failed;
  }
  finish(end);
}

TaskInfo Job::task() const {
  std::lock_guard<std::mutex> lock(m_);
  return task_;
}

void Job::setTask(const TaskInfo& info) {
  std::lock_guard<std::mutex> lock(m_);
  task_ = info;
}

// ---- LocalPool ------------------------------------------------------------------------------

LocalPool::LocalPool(int threads) {
  slots_ = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int i = 0; i < slots_; ++i) threads_.emplace_back([this] { work(); });
}

LocalPool::~LocalPool() { stop(); }

void LocalPool::start(const std::vector<std::shared_ptr<Job>>& jobs, const std::string&,
                      std::function<void()> ended) {
  {
    std::lock_guard<std::mutex> lock(m_);
    if (stopping_) return;
    for (const auto& job : jobs) pending_.emplace_back(job, ended);
  }
  cv_.notify_all();
}

void LocalPool::work() {
  for (;;) {
    std::pair<std::shared_ptr<Job>, std::function<void()>> next;
    {
      std::unique_lock<std::mutex> lock(m_);
      cv_.wait(lock, [this] { return stopping_ || !pending_.empty(); });
      if (stopping_) return;
      next = std::move(pending_.front());
      pending_.pop_front();
    }
    next.first->run();
    if (next.second) next.second();
  }
}

void LocalPool::stop() {
  {
    std::lock_guard<std::mutex> lock(m_);
    if (stopping_ && threads_.empty()) return;
    stopping_ = true;
    pending_.clear();
  }
  cv_.notify_all();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

// ---- JobQueue -------------------------------------------------------------------------------

JobQueue::JobQueue(std::string noun, std::string id_prefix, const QueueLimits& limits,
                   std::unique_ptr<Executor> executor)
    : noun_(std::move(noun)), prefix_(std::move(id_prefix)), limits_(limits),
      executors_{{"local", std::shared_ptr<Executor>(std::move(executor))}} {}

void JobQueue::addExecutor(const std::string& name, std::shared_ptr<Executor> executor) {
  std::lock_guard<std::mutex> lock(m_);
  executors_[name] = std::move(executor);
}

JobQueue::~JobQueue() { shutdown(); }

std::string JobQueue::newId() {
  std::lock_guard<std::mutex> lock(m_);
  return prefix_ + std::to_string(next_id_++);
}

void JobQueue::submit(const std::vector<std::shared_ptr<Job>>& jobs, const std::string& executor,
                      const std::string& group) {
  std::lock_guard<std::mutex> lock(m_);
  const auto ex = executors_.find(executor);
  if (ex == executors_.end()) throw std::invalid_argument("no executor '" + executor + "'");
  if (stopping_) throw JobRefused(503, "the server is shutting down");
  const std::size_t queued = static_cast<std::size_t>(std::count_if(
      jobs_.begin(), jobs_.end(), [](const auto& kv) { return kv.second->state() == JobStatus::queued; }));
  if (queued + jobs.size() > limits_.max_queued)
    throw JobRefused(429, std::to_string(queued) + " " + noun_ + " are queued and " +
                              std::to_string(jobs.size()) + " more do not fit (limit " +
                              std::to_string(limits_.max_queued) +
                              "): retry when some have finished");
  for (const auto& j : jobs) {
    jobs_[j->id()] = j;
    order_.push_back(j->id());
  }
  forgetOld();
  // In order, under the lock: jobs of concurrent submissions do not interleave.
  ex->second->start(jobs, group, [this] {
    std::lock_guard<std::mutex> ended(m_);
    forgetOld();
  });
}

void JobQueue::resume(const std::vector<std::shared_ptr<Job>>& jobs, const std::string& executor,
                      const std::string& group) {
  std::shared_ptr<Executor> ex;
  {
    std::lock_guard<std::mutex> lock(m_);
    addLocked(jobs);
    const auto it = executors_.find(executor);
    if (it != executors_.end() && !stopping_) ex = it->second;
  }
  const auto ended = [this] {
    std::lock_guard<std::mutex> lock(m_);
    forgetOld();
  };
  if (ex && ex->resume(jobs, group, ended)) return;
  TaskOutcome lost;
  lost.error = "interrupted: the server stopped and its " + executor + " executor cannot take the run up";
  for (const auto& j : jobs) {
    j->interrupt();
    j->endTask(lost);
  }
}

void JobQueue::forgetOld() {
  // Finished jobs beyond the count or memory limit, oldest first; unfinished ones are always
  // kept (their memory is bounded per job).
  std::size_t finished = 0, bytes = 0;
  for (const auto& id : order_) {
    const auto& j = jobs_[id];
    if (j->finished()) ++finished, bytes += j->bytes();
  }
  for (auto it = order_.begin();
       it != order_.end() && (finished > limits_.max_kept || bytes > limits_.max_kept_bytes);) {
    const auto& j = jobs_[*it];
    if (j->finished()) {
      --finished;
      bytes -= std::min(bytes, j->bytes());
      j->release();  // others (a batch) may still hold it
      jobs_.erase(*it);
      it = order_.erase(it);
    } else {
      ++it;
    }
  }
}

void JobQueue::addLocked(const std::vector<std::shared_ptr<Job>>& jobs) {
  for (const auto& j : jobs) {
    reserveLocked(j->id());
    if (jobs_.count(j->id())) continue;
    jobs_[j->id()] = j;
    order_.push_back(j->id());
  }
}

void JobQueue::adopt(const std::vector<std::shared_ptr<Job>>& jobs) {
  std::lock_guard<std::mutex> lock(m_);
  addLocked(jobs);
  forgetOld();
}

void JobQueue::reserve(const std::string& id) {
  std::lock_guard<std::mutex> lock(m_);
  reserveLocked(id);
}

void JobQueue::reserveLocked(const std::string& id) {
  if (id.size() <= prefix_.size() || id.compare(0, prefix_.size(), prefix_) != 0) return;
  const std::string digits = id.substr(prefix_.size());
  if (digits.size() > 15 || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return;
  next_id_ = std::max(next_id_, std::stol(digits) + 1);
}

std::shared_ptr<Job> JobQueue::find(const std::string& id) const {
  std::lock_guard<std::mutex> lock(m_);
  const auto it = jobs_.find(id);
  return it == jobs_.end() ? nullptr : it->second;
}

std::vector<std::shared_ptr<Job>> JobQueue::list() const {
  std::lock_guard<std::mutex> lock(m_);
  std::vector<std::shared_ptr<Job>> out;
  for (const auto& id : order_) out.push_back(jobs_.at(id));
  return out;
}

void JobQueue::shutdown() {
  std::vector<std::shared_ptr<Job>> all;
  {
    std::lock_guard<std::mutex> lock(m_);
    stopping_ = true;
    for (const auto& kv : jobs_) all.push_back(kv.second);
  }
  for (const auto& j : all) j->interrupt();
  for (const auto& [name, ex] : executors_) ex->stop();  // without m_: a worker's `ended` takes it
}

}  // namespace flexmbd::server
