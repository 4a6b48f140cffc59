// The Slurm executor (docs/slurm.md): each submission of the job queue (a batch, a trade-off's
// reference or grid) becomes one job array. Its jobs' model files are written to the spool
// (spool.h), one `sbatch --array=0-(N-1)%K` submits them, and each task runs `flexmbd run` on
// its file, writing its CSV and summary next to it. A monitor thread follows the tasks through
// their files and `squeue`/`scontrol` (never sacct: it needs slurmdbd), ends each job from its
// files, resubmits tasks that ended without a summary (up to `retries` times) and cancels
// with scancel the tasks whose jobs a client cancelled. The Slurm commands are run with an
// argument vector, never through a shell. When the server stops, the arrays go on: a server
// started again on the same spool takes them up (resume).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "analysis/tradeoff.h"
#include "jobs.h"
#include "spool.h"

namespace flexmbd::server {

struct SlurmOptions {
  std::string spool;       // a folder on the cluster's shared filesystem
  std::string binary;      // flexmbd on the nodes (absolute); empty: this program's own path
  std::string partition;   // sbatch --partition (empty: the cluster's default)
  std::string account;     // sbatch --account
  std::string time_limit;  // per task, sbatch --time ("10", "1:00:00"); empty: the partition's
  int throttle = 8;        // tasks of an array running at once (--array=...%K)
  std::vector<std::string> sbatch_args;  // more sbatch arguments, from the server's own options
  int retries = 0;         // resubmissions of a task that ended without its summary
  double poll_s = 0.5;     // between two looks at the tasks
  std::uint64_t spool_quota_bytes = std::uint64_t(1) << 30;
  std::size_t max_kept = 64;  // submissions kept in the spool (the oldest finished go first)
};

// A command's end: its exit code (-1: it could not start or was killed: `error` says why)
// and what it printed.
struct CommandResult {
  int exit_code = -1;
  std::string out, err, error;
};
// Runs argv[0] (searched on PATH) with the arguments, no shell; kills it after timeout_s.
CommandResult runCommand(const std::vector<std::string>& argv, double timeout_s = 60.0);

// What `scontrol -o show job ID` says of a task: JobState, Reason, ExitCode ("3:0" is exit
// code 3, "0:9" signal 9). Empty when Slurm no longer knows the task.
struct SlurmTaskState {
  std::string state, reason, exit_code;
};
SlurmTaskState parseScontrol(const std::string& line);
// A task's end in words: "exit code 3", "killed by signal 9 (Slurm: FAILED, JobLaunchFailure)".
std::string describeEnd(const SlurmTaskState& s);

class SlurmExecutor final : public Executor {
 public:
  // Throws std::runtime_error when the spool cannot be made or an option is invalid.
  explicit SlurmExecutor(SlurmOptions options);
  ~SlurmExecutor() override;  // stop()

  // Writes a submission's folder in the spool before it is queued: throws JobRefused (507)
  // when the spool's quota has no room for it. start() stages what was not staged.
  void stage(const std::string& group, const std::vector<std::shared_ptr<Job>>& jobs);
  // Removes a staged folder whose jobs were not queued after all.
  void unstage(const std::string& group);
  // Every job must have a taskModel(); one that has none ends failed.
  void start(const std::vector<std::shared_ptr<Job>>& jobs, const std::string& group,
             std::function<void()> ended) override;
  // The group's folder must hold its submissions (arrays.json) and as many tasks as jobs.
  bool resume(const std::vector<std::shared_ptr<Job>>& jobs, const std::string& group,
              std::function<void()> ended) override;
  int slots() const override { return options_.throttle; }
  // Stops following the arrays (they go on running on the cluster).
  void stop() override;

  // A trade-off's runner (analysis/tradeoff.h) on this executor: each call one array in the
  // spool (`group`-1, `group`-2, ...; a task per run and repeat), waited for; a cancel
  // scancels its tasks.
  TradeoffRunner tradeoffRunner(const std::string& group);
  bool stopping() const;

  const SlurmOptions& options() const { return options_; }
  Spool& spool() { return spool_; }

 private:
  struct Task {
    std::shared_ptr<Job> job;
    std::string slurm_id;  // "1234_5"
    int attempts = 0;
    bool settled = false;     // its job has ended and nothing more is to be done
    bool scancelled = false;  // scancel was sent for its current submission
    int unseen = 0;           // polls in a row it was neither in squeue nor done
  };
  struct Array {
    std::string group;
    bool retry = true;  // false for an array taken up after it had finished
    std::string refused;  // why sbatch refused it: the monitor ends its jobs failed
    std::vector<Task> tasks;
    std::function<void()> ended;
  };

  // sbatch of `indices` of an array; the job id, or "" with `why`.
  std::string submit(const Array& a, const std::vector<int>& indices, std::string& why) const;
  void monitor();
  // One look at an array's tasks; true when every task has settled.
  bool poll(Array& a);
  void settle(Array& a, Task& t, const TaskOutcome& o);
  void record(const Array& a) const;

  const SlurmOptions options_;
  Spool spool_;
  std::mutex submit_m_;  // one submission at a time (the spool's room, arrays.json)
  std::set<std::string> staged_;  // with submit_m_
  mutable std::mutex m_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::vector<std::shared_ptr<Array>> arrays_;
  std::thread monitor_;
};

}  // namespace flexmbd::server
