// The one job layer of `flexmbd serve` (docs/server.md, "Jobs"): runs, the runs of a batch and
// trade-offs share one lifecycle. A job is queued, then running, then ends done, failed or
// cancelled (final: it never changes again); a job recovered from the results folder whose
// server stopped before it ended is `interrupted` (final too). A JobQueue bounds how many
// jobs wait, hands each submission to one of its named Executors (what runs jobs: `local`,
// threads of this process; `slurm`, a job array: slurm.h) and forgets the oldest finished
// jobs past its limits. No JSON and no HTTP here.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <iosfwd>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace flexmbd::server {

enum class JobStatus { queued, running, done, failed, cancelled, interrupted };

// The REST spelling: "queued", "running", "done", "failed", "cancelled", "interrupted".
const char* toString(JobStatus s);
// The status of a REST spelling; false for anything else.
bool fromString(std::string_view name, JobStatus& out);
// done, failed, cancelled and interrupted.
bool isFinal(JobStatus s);
// Compares with the REST spelling (status == "done").
bool operator==(JobStatus s, std::string_view name);
bool operator!=(JobStatus s, std::string_view name);
std::ostream& operator<<(std::ostream& out, JobStatus s);

// A refused submission: the queue is full (429, retry later) or stopping (503).
class JobRefused : public std::runtime_error {
 public:
  JobRefused(int status, const std::string& why) : std::runtime_error(why), status_(status) {}
  int httpStatus() const { return status_; }

 private:
  int status_;
};

// What a task run in another process reports (a Slurm array task: `flexmbd run` on a model
// file of the spool; spool.h reads it from the task's files).
struct TaskOutcome {
  // The run's summary status ("ok", "failed", "cancelled", "invalid"), or "lost": the task
  // ended without a complete summary (killed, out of time, its node failed).
  std::string status = "lost";
  std::string error;   // why it did not end ok: the run's error or the cluster's reason
  int exit_code = -1;  // the task's exit code (-1: unknown)
  double t = 0.0, cpu_s = 0.0;
  long steps = 0, newton_iterations = 0, factorizations = 0, rejected = 0;
  std::vector<std::string> warnings;
  std::vector<std::string> columns;  // sensor columns, without t
  std::vector<double> rows;          // row-major [t, values...]
};

// Where a job runs when not in this process: the executor's name and its own task state.
struct TaskInfo {
  std::string executor = "local";
  std::string job;    // the cluster's id of the task ("1234_5")
  std::string state;  // the cluster's state ("PENDING", "RUNNING", "COMPLETED", "FAILED", ...)
  std::string reason; // the cluster's reason, when it gives one
  int exit_code = -1;
  int attempts = 0;   // submissions (retries included)
};

// One unit of work with its lifecycle. Subclasses hold what the work reads and writes.
class Job {
 public:
  explicit Job(std::string id) : id_(std::move(id)) {}
  // A job recovered in a final state: it never runs.
  Job(std::string id, JobStatus recovered);
  virtual ~Job() = default;
  Job(const Job&) = delete;
  Job& operator=(const Job&) = delete;

  const std::string& id() const { return id_; }
  JobStatus state() const;
  bool finished() const { return isFinal(state()); }
  bool cancelRequested() const { return cancel_.load(); }

  // Asks the job to stop: a queued job is cancelled at once, a running one when its work
  // next polls the flag. False when it has already ended.
  bool cancel();
  // Cancels on the server's behalf (shutdown): the job ends cancelled as with cancel(), and
  // interrupted() then says that no client asked for it. False when it has already ended.
  bool interrupt();
  bool interrupted() const { return interrupted_.load(); }
  // Runs the job on the calling thread (an executor's): queued -> running -> final. Does
  // nothing for a job cancelled while queued.
  void run();

  // For executors that run the work in another process (slurm.h). The model file its task
  // runs (empty: the job runs only in this process).
  virtual std::string taskModel() const { return {}; }
  // queued -> running; false when it had already left the queue (cancelled while it waited).
  bool begin();
  // Its task has ended with `outcome`: the job records it (absorb) and becomes final.
  // Nothing happens when it is final already.
  void endTask(const TaskOutcome& outcome);
  // The task's state as its executor last saw it.
  TaskInfo task() const;
  void setTask(const TaskInfo& info);

  // Memory its results hold (bytes), counted against the queue's limit.
  virtual std::size_t bytes() const { return 0; }
  // The queue has forgotten the job: free what no one can ask for any more.
  virtual void release() {}

 protected:
  // The work. Returns how it ended (done, failed or cancelled); `cancel` turns true when
  // the job is asked to stop.
  virtual JobStatus execute(const std::atomic<bool>& cancel) = 0;
  // A queued job was cancelled: it will never execute. Called with the job's lock held (a
  // reader of state() then sees what it records): it must not call state().
  virtual void cancelledWhileQueued() {}
  // After every change of state().
  virtual void changed() {}
  // Records what a task run elsewhere reports; returns how the job ended (final).
  virtual JobStatus absorb(const TaskOutcome& outcome);

 private:
  const std::string id_;
  std::atomic<bool> cancel_{false}, interrupted_{false};
  mutable std::mutex m_;
  JobStatus state_ = JobStatus::queued;
  TaskInfo task_;
  // Makes it final (with m_ not held); false when it was final already.
  bool finish(JobStatus end);
};

// What runs jobs. The queue gives it every job it accepts, one submission at a time and in
// order (`group` names a submission: a batch's id; it may be empty), and `ended` is to be
// called once per job when it has run (or was skipped, cancelled while it waited).
class Executor {
 public:
  virtual ~Executor() = default;
  virtual void start(const std::vector<std::shared_ptr<Job>>& jobs, const std::string& group,
                     std::function<void()> ended) = 0;
  // Jobs of a submission made before this process started, still queued or running where
  // the executor ran them (a restarted server's Slurm array); false when it cannot take them
  // up (then the caller ends them).
  virtual bool resume(const std::vector<std::shared_ptr<Job>>& jobs, const std::string& group,
                      std::function<void()> ended) {
    (void)jobs, (void)group, (void)ended;
    return false;
  }
  // Jobs that run at once.
  virtual int slots() const = 0;
  // Drops the jobs not started (the queue has cancelled them) and waits for the running ones.
  virtual void stop() = 0;
};

// Threads of this process, each running one job at a time, oldest job first.
class LocalPool final : public Executor {
 public:
  explicit LocalPool(int threads);  // <= 0: one per core
  ~LocalPool() override;            // stop()
  void start(const std::vector<std::shared_ptr<Job>>& jobs, const std::string& group,
             std::function<void()> ended) override;
  int slots() const override { return slots_; }
  void stop() override;

 private:
  void work();

  int slots_ = 0;
  std::mutex m_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::deque<std::pair<std::shared_ptr<Job>, std::function<void()>>> pending_;
  std::vector<std::thread> threads_;
};

struct QueueLimits {
  std::size_t max_queued = 256;  // jobs waiting to start; submissions past it are refused
  std::size_t max_kept = 512;    // finished jobs listed (the oldest are forgotten first)
  std::size_t max_kept_bytes = std::numeric_limits<std::size_t>::max();  // their bytes()
};

class JobQueue {
 public:
  // `noun` names the jobs in messages ("runs"); ids are `id_prefix` and a serial number.
  // `executor` is the queue's "local" one (the default); addExecutor adds others.
  JobQueue(std::string noun, std::string id_prefix, const QueueLimits& limits,
           std::unique_ptr<Executor> executor);
  ~JobQueue();  // shutdown()
  // Before the first submit.
  void addExecutor(const std::string& name, std::shared_ptr<Executor> executor);
  bool hasExecutor(const std::string& name) const { return executors_.count(name) > 0; }

  std::string newId();
  // Accepts every job (queued, ids from newId) or none: throws JobRefused, 429 when they do
  // not fit, 503 once shut down; std::invalid_argument for an executor it does not have.
  // The jobs go to `executor` as one submission named `group`.
  void submit(const std::vector<std::shared_ptr<Job>>& jobs, const std::string& executor = "local",
              const std::string& group = "");
  // Adds jobs recovered unfinished from where `executor` runs them (Executor::resume); they
  // end interrupted when it cannot take them up.
  void resume(const std::vector<std::shared_ptr<Job>>& jobs, const std::string& executor,
              const std::string& group);
  // Adds jobs recovered in a final state (oldest first; they never run). newId() continues
  // after the highest of their ids.
  void adopt(const std::vector<std::shared_ptr<Job>>& jobs);
  // newId() continues after `id` when it is one of this queue's (prefix and serial).
  void reserve(const std::string& id);
  std::shared_ptr<Job> find(const std::string& id) const;
  std::vector<std::shared_ptr<Job>> list() const;  // oldest first
  int slots() const { return executors_.at("local")->slots(); }
  const QueueLimits& limits() const { return limits_; }
  // Interrupts every job and stops the executor. Later submissions get 503.
  void shutdown();

 private:
  void forgetOld();                        // with m_ held
  void reserveLocked(const std::string& id);  // with m_ held
  // Lists jobs made elsewhere (recovered), their ids reserved; with m_ held.
  void addLocked(const std::vector<std::shared_ptr<Job>>& jobs);

  const std::string noun_, prefix_;
  const QueueLimits limits_;
  std::map<std::string, std::shared_ptr<Executor>> executors_;
  mutable std::mutex m_;
  bool stopping_ = false;
  long next_id_ = 1;
  std::map<std::string, std::shared_ptr<Job>> jobs_;
  std::deque<std::string> order_;  // ids, oldest first
};

}  // namespace flexmbd::server
