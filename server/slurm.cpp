#include "slurm.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace flexmbd::server {

namespace fs = std::filesystem;

// ---- commands -------------------------------------------------------------------------------

CommandResult runCommand(const std::vector<std::string>& argv, double timeout_s) {
  CommandResult r;
  if (argv.empty()) {
    r.error = "no command";
    return r;
  }
  int out[2], err[2];
  if (pipe2(out, O_CLOEXEC) != 0) {
    r.error = std::strerror(errno);
    return r;
  }
  if (pipe2(err, O_CLOEXEC) != 0) {
    r.error = std::strerror(errno);
    close(out[0]), close(out[1]);
    return r;
  }
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    r.error = std::strerror(errno);
    for (int fd : {out[0], out[1], err[0], err[1]}) close(fd);
    return r;
  }
  if (pid == 0) {  // the child: only async-signal-safe calls until exec
    dup2(out[1], STDOUT_FILENO);
    dup2(err[1], STDERR_FILENO);
    const int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, STDIN_FILENO);
    execvp(args[0], args.data());
    _exit(127);
  }
  close(out[1]);
  close(err[1]);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  pollfd fds[2] = {{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
  int open_fds = 2;
  bool killed = false;
  char buffer[4096];
  while (open_fds > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      kill(pid, SIGKILL);
      killed = true;
      break;
    }
    const int n = ::poll(fds, 2, static_cast<int>(std::min<long long>(left, 1000)));
    if (n < 0 && errno != EINTR) break;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t got = read(fds[i].fd, buffer, sizeof buffer);
      if (got > 0) {
        (i == 0 ? r.out : r.err).append(buffer, static_cast<std::size_t>(got));
      } else if (got == 0 || errno != EINTR) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  for (auto& f : fds)
    if (f.fd >= 0) close(f.fd);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (killed) {
    std::ostringstream limit;
    limit << timeout_s;
    r.error = argv[0] + " did not answer within " + limit.str() + " s";
  } else if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
    if (r.exit_code == 127) r.error = "cannot run " + argv[0] + " (not installed, or not on PATH)";
  } else if (WIFSIGNALED(status)) {
    r.error = argv[0] + " was killed by signal " + std::to_string(WTERMSIG(status));
  }
  return r;
}

// ---- what Slurm says ------------------------------------------------------------------------

SlurmTaskState parseScontrol(const std::string& line) {
  SlurmTaskState s;
  std::istringstream words(line);
  for (std::string w; words >> w;) {
    const auto eq = w.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = w.substr(0, eq), value = w.substr(eq + 1);
    if (key == "JobState") s.state = value;
    else if (key == "Reason") s.reason = value;
    else if (key == "ExitCode") s.exit_code = value;
  }
  return s;
}

std::string describeEnd(const SlurmTaskState& s) {
  if (s.state.empty()) return "Slurm no longer knows the task";
  std::string what;
  const auto colon = s.exit_code.find(':');
  const std::string code = s.exit_code.substr(0, colon);
  const std::string signal = colon == std::string::npos ? "0" : s.exit_code.substr(colon + 1);
  if (signal != "0" && !signal.empty()) what = "killed by signal " + signal;
  else if (!code.empty() && code != "0") what = "exit code " + code;
  else what = "ended";
  what += " (Slurm: " + s.state;
  if (!s.reason.empty() && s.reason != "None") what += ", " + s.reason;
  return what + ")";
}

namespace {

std::string selfPath() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("flexmbd") : p.string();
}

// "0-15", "3,7,9": the indices as sbatch's --array takes them.
std::string indexList(const std::vector<int>& indices) {
  std::string s;
  const bool contiguous = !indices.empty() && indices.back() - indices.front() + 1 == static_cast<int>(indices.size());
  if (contiguous) return std::to_string(indices.front()) + "-" + std::to_string(indices.back());
  for (std::size_t i = 0; i < indices.size(); ++i) s += (i ? "," : "") + std::to_string(indices[i]);
  return s;
}

// Slurm's answer for a job it no longer lists (or never had).
bool forgotten(const CommandResult& r) {
  // squeue says it on stderr; scontrol says "Job 12_3 not found" on stdout.
  for (const std::string* s : {&r.err, &r.out})
    if (s->find("Invalid job id") != std::string::npos || s->find("not found") != std::string::npos) return true;
  return false;
}

// How task `index` of array job `job` ended, from `scontrol -o show job JOB`: its own record,
// else the array's record of the tasks never started (ArrayTaskId not a number: Slurm keeps
// one record for them). Empty when Slurm knows neither.
bool arrayTaskEnd(const std::string& job, int index, SlurmTaskState& out) {
  const CommandResult r = runCommand({"scontrol", "-o", "show", "job", job}, 30);
  if (r.exit_code != 0) {
    out = {};
    return forgotten(r);
  }
  SlurmTaskState rest;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    const auto at = line.find("ArrayTaskId=");
    if (at == std::string::npos) continue;
    const std::string id = line.substr(at + 12, line.find(' ', at) - at - 12);
    if (id == std::to_string(index)) {
      out = parseScontrol(line);
      return true;
    }
    if (id.find_first_not_of("0123456789") != std::string::npos || id == "4294967294") rest = parseScontrol(line);
  }
  out = rest;
  return true;
}

// squeue's tasks of the given job ids: "1234_5" -> state ("PENDING", "RUNNING", ...).
// False when squeue could not answer (the controller is unreachable): nothing is known.
bool queued(const std::set<std::string>& jobs, std::map<std::string, std::string>& states) {
  // One job id at a time: squeue refuses a list with one it no longer knows. One line per
  // task (-r), without a header: "1234_5|RUNNING".
  for (const auto& j : jobs) {
    const CommandResult r = runCommand({"squeue", "-h", "-r", "-j", j, "-o", "%i|%T"}, 30);
    if (r.exit_code != 0 && !forgotten(r)) return false;
    std::istringstream lines(r.out);
    for (std::string line; std::getline(lines, line);) {
      const auto bar = line.find('|');
      if (bar != std::string::npos) states[line.substr(0, bar)] = line.substr(bar + 1);
    }
  }
  return true;
}

// The job id part of "1234_5".
std::string arrayJob(const std::string& task) { return task.substr(0, task.find('_')); }

}  // namespace

// ---- the executor ---------------------------------------------------------------------------

SlurmExecutor::SlurmExecutor(SlurmOptions options)
    : options_([&] {
        if (options.binary.empty()) options.binary = selfPath();
        if (!fs::path(options.binary).is_absolute())
          throw std::runtime_error("the flexmbd binary on the nodes must be an absolute path: " + options.binary);
        if (options.throttle < 1) throw std::runtime_error("the array throttle must be at least 1");
        if (options.retries < 0) throw std::runtime_error("retries must be 0 or more");
        if (!(options.poll_s > 0)) options.poll_s = 0.5;
        return options;
      }()),
      spool_(options_.spool, options_.spool_quota_bytes, options_.max_kept) {
  monitor_ = std::thread([this] { monitor(); });
}

SlurmExecutor::~SlurmExecutor() { stop(); }

std::string SlurmExecutor::submit(const Array& a, const std::vector<int>& indices, std::string& why) const {
  const std::string dir = spool_.folder(a.group);
  std::vector<std::string> argv{"sbatch", "--parsable", "--job-name=flexmbd-" + a.group,
                                "--array=" + indexList(indices) + "%" + std::to_string(options_.throttle),
                                "--output=" + dir + "/slurm-%a.out", "--chdir=" + dir};
  if (!options_.partition.empty()) argv.push_back("--partition=" + options_.partition);
  if (!options_.account.empty()) argv.push_back("--account=" + options_.account);
  if (!options_.time_limit.empty()) argv.push_back("--time=" + options_.time_limit);
  argv.insert(argv.end(), options_.sbatch_args.begin(), options_.sbatch_args.end());
  argv.insert(argv.end(), {dir + "/task.sh", options_.binary, dir});
  const CommandResult r = runCommand(argv, 60);
  std::string id = r.out.substr(0, r.out.find_first_of(";\n"));
  if (r.exit_code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    std::string said = r.err.empty() ? r.out : r.err;
    while (!said.empty() && (said.back() == '\n' || said.back() == ' ')) said.pop_back();
    why = "sbatch refused the array: " + (r.error.empty() ? said : r.error);
    return "";
  }
  return id;
}

void SlurmExecutor::stage(const std::string& group, const std::vector<std::shared_ptr<Job>>& jobs) {
  std::vector<std::string> models;
  for (const auto& j : jobs) models.push_back(j->taskModel());
  if (std::any_of(models.begin(), models.end(), [](const std::string& m) { return m.empty(); }))
    throw std::invalid_argument("a job without a model file cannot run on Slurm");
  std::lock_guard<std::mutex> lock(submit_m_);
  spool_.create(group, models);
  staged_.insert(group);
}

void SlurmExecutor::unstage(const std::string& group) {
  std::lock_guard<std::mutex> lock(submit_m_);
  if (!staged_.erase(group)) return;
  std::error_code ec;
  fs::remove_all(spool_.folder(group), ec);
}

void SlurmExecutor::start(const std::vector<std::shared_ptr<Job>>& jobs, const std::string& group,
                          std::function<void()> ended) {
  auto a = std::make_shared<Array>();
  a->group = group;
  a->ended = ended;
  std::vector<std::string> models;
  for (const auto& j : jobs) {
    Task t;
    t.job = j;
    a->tasks.push_back(std::move(t));
    models.push_back(j->taskModel());
  }
  std::lock_guard<std::mutex> lock(submit_m_);
  std::string why;
  std::string id;
  try {
    if (std::any_of(models.begin(), models.end(), [](const std::string& m) { return m.empty(); }))
      throw std::runtime_error("a job without a model file cannot run on Slurm");
    if (!staged_.erase(group)) spool_.create(group, models);
    std::vector<int> all(jobs.size());
    for (std::size_t k = 0; k < all.size(); ++k) all[k] = static_cast<int>(k);
    id = submit(*a, all, why);
  } catch (const std::exception& e) {
    why = e.what();
  }
  for (std::size_t k = 0; k < a->tasks.size(); ++k) {
    Task& t = a->tasks[k];
    // A job cancelled before it was submitted stays cancelled; poll() scancels its task.
    t.job->begin();
    // Refused: the monitor ends it (never here: the queue's lock is held while we start, and
    // `ended` takes it).
    if (id.empty()) {
      TaskInfo info;
      info.executor = "slurm";
      info.state = "NOT SUBMITTED";
      t.job->setTask(info);
      continue;
    }
    t.slurm_id = id + "_" + std::to_string(k);
    t.attempts = 1;
    TaskInfo info;
    info.executor = "slurm";
    info.job = t.slurm_id;
    info.state = "PENDING";
    info.attempts = 1;
    t.job->setTask(info);
  }
  if (id.empty()) a->refused = why.empty() ? "sbatch refused the array" : why;
  else record(*a);
  {
    std::lock_guard<std::mutex> l(m_);
    arrays_.push_back(a);
  }
  cv_.notify_all();
}

bool SlurmExecutor::resume(const std::vector<std::shared_ptr<Job>>& jobs, const std::string& group,
                           std::function<void()> ended) {
  const auto recorded = spool_.readArrays(group);
  if (!recorded || recorded->job_of.size() != jobs.size()) return false;
  auto a = std::make_shared<Array>();
  a->group = group;
  a->ended = ended;
  a->retry = !recorded->finished;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    Task t;
    t.job = jobs[k];
    t.slurm_id = recorded->job_of[k];
    t.attempts = recorded->attempts[k];
    jobs[k]->begin();
    TaskInfo info;
    info.executor = "slurm";
    info.job = t.slurm_id;
    info.state = "UNKNOWN";
    info.attempts = t.attempts;
    jobs[k]->setTask(info);
    a->tasks.push_back(std::move(t));
  }
  {
    std::lock_guard<std::mutex> l(m_);
    if (stopping_) return false;
    arrays_.push_back(a);
  }
  cv_.notify_all();
  return true;
}

void SlurmExecutor::record(const Array& a) const {
  SpoolArrays r;
  bool finished = true;
  for (const Task& t : a.tasks) {
    r.job_of.push_back(t.slurm_id);
    r.attempts.push_back(t.attempts);
    finished = finished && t.settled;
  }
  r.finished = finished;
  try {
    spool_.writeArrays(a.group, r);
  } catch (const std::exception&) {
    // The spool refused a write: the tasks go on; a restart may then not take them up.
  }
}

void SlurmExecutor::settle(Array& a, Task& t, const TaskOutcome& o) {
  TaskInfo info = t.job->task();
  info.exit_code = o.exit_code;
  t.job->setTask(info);
  t.job->endTask(o);
  if (!t.settled && a.ended) a.ended();
  t.settled = true;
}

bool SlurmExecutor::poll(Array& a) {
  if (!a.refused.empty()) {
    TaskOutcome o;
    o.status = "failed";
    o.error = a.refused;
    for (Task& t : a.tasks)
      if (!t.settled) settle(a, t, o);
    record(a);  // finished: the spool may remove it
    return true;
  }
  // Submissions to look for in squeue: those of the tasks not settled.
  std::set<std::string> jobs;
  for (const Task& t : a.tasks)
    if (!t.settled && !t.slurm_id.empty()) jobs.insert(arrayJob(t.slurm_id));
  std::map<std::string, std::string> states;
  const bool known = queued(jobs, states);
  std::vector<int> again;  // tasks to submit again
  bool changed = false;
  // A client's cancel (not the server's stop): scancel the task, then wait for it to leave.
  std::vector<std::string> to_cancel;
  for (Task& t : a.tasks)
    if (!t.settled && !t.scancelled && t.job->cancelRequested() && !t.job->interrupted()) {
      to_cancel.push_back(t.slurm_id);
      t.scancelled = true;
    }
  if (!to_cancel.empty()) {
    std::vector<std::string> argv{"scancel"};
    argv.insert(argv.end(), to_cancel.begin(), to_cancel.end());
    runCommand(argv, 30);
  }
  for (std::size_t k = 0; k < a.tasks.size(); ++k) {
    Task& t = a.tasks[k];
    if (t.settled) continue;
    TaskOutcome o;
    // Done: its summary is complete (whatever squeue says while it exits).
    if (spool_.outcome(a.group, static_cast<int>(k), o)) {
      TaskInfo info = t.job->task();
      info.state = o.status == "ok" ? "COMPLETED" : "FAILED";
      t.job->setTask(info);
      settle(a, t, o);
      changed = true;
      continue;
    }
    if (t.slurm_id.empty()) {  // taken up from a spool whose submission sbatch refused
      o.status = "failed";
      o.error = "its task was never submitted to Slurm";
      settle(a, t, o);
      changed = true;
      continue;
    }
    const auto s = states.find(t.slurm_id);
    if (s != states.end()) {
      t.unseen = 0;
      TaskInfo info = t.job->task();
      if (info.state != s->second) {
        info.state = s->second;
        t.job->setTask(info);
      }
      continue;
    }
    // Neither queued nor done: look once more (the summary may just be renamed), then ask
    // scontrol how it ended. Nothing is concluded while Slurm does not answer.
    if (!known || ++t.unseen < 2) continue;
    const CommandResult r = runCommand({"scontrol", "-o", "show", "job", t.slurm_id}, 30);
    if (r.exit_code != 0 && !forgotten(r)) continue;
    SlurmTaskState st = parseScontrol(r.exit_code == 0 ? r.out : "");
    const auto bar = t.slurm_id.find('_');
    if (st.state.empty() && bar != std::string::npos &&
        !arrayTaskEnd(t.slurm_id.substr(0, bar), std::stoi(t.slurm_id.substr(bar + 1)), st))
      continue;
    if (st.state == "PENDING" || st.state == "RUNNING" || st.state == "CONFIGURING" ||
        st.state == "COMPLETING" || st.state == "SUSPENDED") {
      t.unseen = 0;  // squeue missed it; it still runs
      continue;
    }
    TaskInfo info = t.job->task();
    info.state = st.state.empty() ? "UNKNOWN" : st.state;
    info.reason = st.reason;
    t.job->setTask(info);
    if (t.scancelled || st.state == "CANCELLED") {
      o.status = "cancelled";
      o.error = "cancelled: " + describeEnd(st);
      settle(a, t, o);
      changed = true;
      continue;
    }
    if (a.retry && t.attempts <= options_.retries) {
      again.push_back(static_cast<int>(k));
      continue;
    }
    o.status = "lost";
    o.error = "the task " + t.slurm_id + " ended without its summary: " + describeEnd(st);
    if (t.attempts > 1) o.error += ", after " + std::to_string(t.attempts) + " attempts";
    // The exit status when it exited; -1 (unknown) when a signal ended it.
    const auto colon = st.exit_code.find(':');
    const std::string signal = colon == std::string::npos ? "0" : st.exit_code.substr(colon + 1);
    if (!st.exit_code.empty() && signal == "0") {
      try {
        o.exit_code = std::stoi(st.exit_code.substr(0, colon));
      } catch (const std::exception&) {
      }
    }
    settle(a, t, o);
    changed = true;
  }
  if (!again.empty()) {
    for (int k : again) spool_.clearTask(a.group, k);
    std::string why;
    const std::string id = submit(a, again, why);
    for (int k : again) {
      Task& t = a.tasks[k];
      if (id.empty()) {
        TaskOutcome o;
        o.status = "failed";
        o.error = "the task " + t.slurm_id + " ended without its summary and could not be submitted again: " + why;
        settle(a, t, o);
        continue;
      }
      t.slurm_id = id + "_" + std::to_string(k);
      ++t.attempts;
      t.unseen = 0;
      t.scancelled = false;
      TaskInfo info = t.job->task();
      info.job = t.slurm_id;
      info.state = "PENDING";
      info.attempts = t.attempts;
      t.job->setTask(info);
    }
    changed = true;
  }
  const bool all = std::all_of(a.tasks.begin(), a.tasks.end(), [](const Task& t) { return t.settled; });
  if (changed || all) record(a);
  return all;
}

void SlurmExecutor::monitor() {
  std::unique_lock<std::mutex> lock(m_);
  for (;;) {
    cv_.wait_for(lock, std::chrono::duration<double>(options_.poll_s),
                 [this] { return stopping_; });
    if (stopping_) return;
    const auto arrays = arrays_;
    lock.unlock();
    std::vector<std::shared_ptr<Array>> done;
    for (const auto& a : arrays) {
      try {
        if (poll(*a)) done.push_back(a);
      } catch (const std::exception&) {
        // A command or a file failed this time: look again at the next poll.
      }
    }
    lock.lock();
    for (const auto& a : done) arrays_.erase(std::find(arrays_.begin(), arrays_.end(), a));
  }
}

void SlurmExecutor::stop() {
  {
    std::lock_guard<std::mutex> lock(m_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (monitor_.joinable()) monitor_.join();
}

bool SlurmExecutor::stopping() const {
  std::lock_guard<std::mutex> lock(m_);
  return stopping_;
}

namespace {

// One task of a trade-off's array: its model file, and what it reported.
class ArrayTask final : public Job {
 public:
  ArrayTask(std::string id, std::string model) : Job(std::move(id)), model_(std::move(model)) {}
  std::string taskModel() const override { return model_; }
  TaskOutcome outcome() const {
    std::lock_guard<std::mutex> lock(m_);
    return outcome_;
  }

 protected:
  JobStatus execute(const std::atomic<bool>&) override { return JobStatus::failed; }  // never here
  JobStatus absorb(const TaskOutcome& o) override {
    std::lock_guard<std::mutex> lock(m_);
    outcome_ = o;
    return Job::absorb(o);
  }

 private:
  const std::string model_;
  mutable std::mutex m_;
  TaskOutcome outcome_;
};

TradeoffOutcome tradeoffOutcome(const TaskOutcome& o) {
  TradeoffOutcome out;
  out.result.status = o.status == "ok" || o.status == "cancelled" ? o.status : "failed";
  out.result.error = o.error;
  out.result.t = o.t;
  out.result.cpu_s = o.cpu_s;
  out.result.stats.steps = o.steps;
  out.result.stats.rejected = o.rejected;
  out.result.stats.newton_iterations = o.newton_iterations;
  out.result.stats.factorizations = o.factorizations;
  out.result.warnings = o.warnings;
  out.series.columns = o.columns;
  const std::size_t w = o.columns.size() + 1;
  for (std::size_t i = 0; i + w <= o.rows.size(); i += w) {
    out.series.t.push_back(o.rows[i]);
    out.series.rows.emplace_back(o.rows.begin() + static_cast<long>(i + 1), o.rows.begin() + static_cast<long>(i + w));
  }
  return out;
}

}  // namespace

TradeoffRunner SlurmExecutor::tradeoffRunner(const std::string& group) {
  auto serial = std::make_shared<std::atomic<int>>(0);
  return [this, group, serial](const std::vector<TradeoffTask>& tasks, int repeat,
                               const std::atomic<bool>* cancel) {
    repeat = std::max(1, repeat);
    const std::string name = group + "-" + std::to_string(++*serial);
    std::vector<std::shared_ptr<ArrayTask>> runs;
    std::vector<std::shared_ptr<Job>> jobs;
    for (std::size_t k = 0; k < tasks.size(); ++k)
      for (int r = 0; r < repeat; ++r) {
        runs.push_back(std::make_shared<ArrayTask>(name + "." + std::to_string(jobs.size()),
                                                   taskModelText(*tasks[k].model, tasks[k].base_dir)));
        jobs.push_back(runs.back());
      }
    auto ended = std::make_shared<std::atomic<std::size_t>>(0);
    start(jobs, name, [ended] { ++*ended; });
    // Until every task has ended; a cancel scancels them (the monitor does), a stopping
    // executor cancels them itself.
    bool cancelled = false;
    while (*ended < jobs.size()) {
      if (cancel && cancel->load() && !cancelled) {
        for (const auto& j : jobs) j->cancel();
        cancelled = true;
      }
      if (stopping()) {
        std::vector<std::string> argv{"scancel"};
        for (const auto& j : jobs)
          if (!j->finished() && !j->task().job.empty()) argv.push_back(j->task().job);
        if (argv.size() > 1) runCommand(argv, 30);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    // Per task, the repeat of least CPU time among those that ran to the end.
    std::vector<TradeoffOutcome> out;
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      TaskOutcome best;
      bool have = false;
      for (int r = 0; r < repeat; ++r) {
        const auto& job = runs[k * repeat + r];
        TaskOutcome o = job->finished() ? job->outcome() : TaskOutcome{};
        if (!job->finished()) o.status = "cancelled", o.error = "the server stopped";
        if (!have || (o.status == "ok" && (best.status != "ok" || o.cpu_s < best.cpu_s))) best = std::move(o);
        have = true;
      }
      out.push_back(tradeoffOutcome(best));
    }
    return out;
  };
}

}  // namespace flexmbd::server
