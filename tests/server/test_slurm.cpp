// The Slurm executor (server/slurm.h, docs/slurm.md) without a cluster: runCommand (exit code,
// both streams, a missing program, a timeout, a signal, arguments passed with no shell);
// parseScontrol and describeEnd on the lines `scontrol -o show job` prints (the reference is
// docs/slurm.md's table of what the one-node cluster reported); and SlurmExecutor driven by
// fake sbatch, squeue, scontrol and scancel scripts put first on PATH: what sbatch is given,
// a job ending done from the summary and CSV written into its spool folder, failed with
// Slurm's reason when its task left without a summary, resubmitted up to `retries`, cancelled
// through scancel, nothing concluded while squeue does not answer, sbatch missing or
// refusing, stage/unstage and the quota, and arrays taken up again (resume).
#include "slurm.h"

#include "runs.h"

#include "io/csv.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>
#include <thread>

namespace flexmbd::server {
namespace {

namespace fs = std::filesystem;

std::string freshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/slurm_unit_" + std::to_string(getpid()) + "_" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string readText(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Written whole through a rename: a fake command reading it sees the old text or the new.
void putText(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << text;
  }
  fs::rename(tmp, p);
}

std::vector<std::string> lines(const fs::path& p) {
  std::vector<std::string> out;
  std::istringstream s(readText(p));
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

bool waitUntil(const std::function<bool()>& done, double seconds = 30) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

// A job that runs only as a task elsewhere: its model file is given, and it records every
// outcome it absorbs.
class TaskJob final : public Job {
 public:
  explicit TaskJob(std::string id, std::string model = "{}")
      : Job(std::move(id)), model_(std::move(model)) {}
  std::string taskModel() const override { return model_; }
  std::vector<TaskOutcome> absorbed() const {
    std::lock_guard<std::mutex> lock(mu_);
    return absorbed_;
  }

 protected:
  JobStatus execute(const std::atomic<bool>&) override {
    ADD_FAILURE() << "a Slurm job ran in this process";
    return JobStatus::failed;
  }
  JobStatus absorb(const TaskOutcome& o) override {
    {
      std::lock_guard<std::mutex> lock(mu_);
      absorbed_.push_back(o);
    }
    return Job::absorb(o);
  }

 private:
  const std::string model_;
  mutable std::mutex mu_;
  std::vector<TaskOutcome> absorbed_;
};

std::vector<std::shared_ptr<Job>> jobsOf(const std::vector<std::shared_ptr<TaskJob>>& jobs) {
  return {jobs.begin(), jobs.end()};
}

std::vector<std::shared_ptr<TaskJob>> taskJobs(int n) {
  std::vector<std::shared_ptr<TaskJob>> jobs;
  for (int i = 0; i < n; ++i) jobs.push_back(std::make_shared<TaskJob>("r" + std::to_string(i + 1)));
  return jobs;
}

// PATH set for the scope (before an executor is made, restored after it has stopped: no
// thread reads the environment meanwhile).
class PathGuard {
 public:
  explicit PathGuard(const std::string& path) {
    const char* old = std::getenv("PATH");
    had_ = old != nullptr;
    if (had_) old_ = old;
    setenv("PATH", path.c_str(), 1);
  }
  ~PathGuard() {
    if (had_) setenv("PATH", old_.c_str(), 1);
    else unsetenv("PATH");
  }
  PathGuard(const PathGuard&) = delete;
  PathGuard& operator=(const PathGuard&) = delete;

 private:
  bool had_ = false;
  std::string old_;
};

// Fake Slurm commands in DIR/bin, first on PATH. They log to DIR/log:
//   sbatch    appends to sbatch.calls, writes its arguments (one a line) to sbatch.args.N for
//             the N-th call and prints the job id 41 + N (42, 43, ...), as --parsable does;
//             with sbatch.fail present, prints it on stderr and exits 1
//   squeue    appends to squeue.calls; prints squeue.out; with squeue.err present, prints it
//             on stderr and exits 1
//   scontrol  appends its arguments to scontrol.calls; prints scontrol.out; with
//             scontrol.err present, prints it on stderr and exits 1
//   scancel   appends its arguments to scancel.calls and removes squeue.out
class FakeSlurm {
 public:
  explicit FakeSlurm(const std::string& name)
      : dir_(freshDir(name)), bin_(dir_ + "/bin"), log_(dir_ + "/log"),
        path_(bin_ + ":" + (std::getenv("PATH") ? std::getenv("PATH") : "/usr/bin:/bin")) {
    fs::create_directories(bin_);
    fs::create_directories(log_);
    const std::string d = "D='" + log_ + "'\n";
    script("sbatch", d +
                         "echo x >> \"$D/sbatch.calls\"\n"
                         "n=$(wc -l < \"$D/sbatch.calls\" | tr -d ' ')\n"
                         "for a in \"$@\"; do printf '%s\\n' \"$a\"; done > \"$D/sbatch.args.$n\"\n"
                         "if [ -e \"$D/sbatch.fail\" ]; then cat \"$D/sbatch.fail\" >&2; exit 1; fi\n"
                         "echo $((41 + n))\n");
    script("squeue", d +
                         "echo x >> \"$D/squeue.calls\"\n"
                         "if [ -e \"$D/squeue.err\" ]; then cat \"$D/squeue.err\" >&2; exit 1; fi\n"
                         "cat \"$D/squeue.out\" 2>/dev/null\n"
                         "exit 0\n");
    script("scontrol", d +
                           "echo \"$*\" >> \"$D/scontrol.calls\"\n"
                           "if [ -e \"$D/scontrol.err\" ]; then cat \"$D/scontrol.err\" >&2; exit 1; fi\n"
                           "cat \"$D/scontrol.out\" 2>/dev/null\n"
                           "exit 0\n");
    script("scancel", d +
                          "echo \"$*\" >> \"$D/scancel.calls\"\n"
                          "rm -f \"$D/squeue.out\"\n");
  }
  ~FakeSlurm() { fs::remove_all(dir_); }

  const std::string& dir() const { return dir_; }
  const std::string& path() const { return path_; }  // for PathGuard
  void put(const std::string& log_file, const std::string& text) const { putText(log_ + "/" + log_file, text); }
  std::vector<std::string> log(const std::string& log_file) const { return lines(log_ + "/" + log_file); }
  std::size_t calls(const std::string& command) const { return log(command + ".calls").size(); }

  SlurmOptions options(int retries = 0) const {
    SlurmOptions o;
    o.spool = dir_ + "/spool";
    o.binary = "/bin/true";
    o.poll_s = 0.05;
    o.retries = retries;
    return o;
  }

 private:
  void script(const std::string& name, const std::string& body) const {
    const std::string p = bin_ + "/" + name;
    putText(p, "#!/bin/sh\n" + body);
    fs::permissions(p, fs::perms::owner_all);
  }

  std::string dir_, bin_, log_, path_;
};

// A task's files as `flexmbd run --summary` writes them: the CSV, then the summary, each
// through FILE.part and a rename.
void writeTaskFiles(const std::string& folder, int k, const std::string& csv, const std::string& summary) {
  const std::string base = folder + "/task-" + std::to_string(k);
  putText(base + ".csv", csv);
  putText(base + ".summary.json", summary);
}

// ---- runCommand -----------------------------------------------------------------------------

TEST(Slurm, RunCommandGivesTheExitCodeAndWhatEachStreamPrinted) {
  // Reference: what the shell command prints and its exit status.
  const CommandResult r = runCommand({"sh", "-c", "echo out; echo err >&2; exit 7"});
  EXPECT_EQ(r.exit_code, 7);
  EXPECT_EQ(r.out, "out\n");
  EXPECT_EQ(r.err, "err\n");
  EXPECT_EQ(r.error, "");
  const CommandResult ok = runCommand({"true"});
  EXPECT_EQ(ok.exit_code, 0);
  EXPECT_EQ(ok.out + ok.err + ok.error, "");
}

TEST(Slurm, RunCommandNamesAProgramItCannotRun) {
  // Reference: slurm.cpp, exit code 127 with an error naming the program (the shells' code
  // for "command not found").
  const CommandResult r = runCommand({"flexmbd-no-such-program", "x"});
  EXPECT_EQ(r.exit_code, 127);
  EXPECT_NE(r.error.find("flexmbd-no-such-program"), std::string::npos) << r.error;
  const CommandResult none = runCommand({});
  EXPECT_EQ(none.exit_code, -1);
  EXPECT_FALSE(none.error.empty());
}

TEST(Slurm, RunCommandKillsACommandPastItsTimeoutAndSaysSo) {
  // Reference: slurm.h, killed after timeout_s (exit code -1, `error` says why). `sleep 10`
  // would take 10 s: returning well before shows that it was killed.
  const auto t0 = std::chrono::steady_clock::now();
  const CommandResult r = runCommand({"sleep", "10"}, 0.5);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.exit_code, -1);
  EXPECT_NE(r.error.find("sleep"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("did not answer"), std::string::npos) << r.error;
  EXPECT_LT(took, 9.0);
}

TEST(Slurm, RunCommandReportsAProgramKilledByASignal) {
  // Reference: the shell kills itself with SIGKILL (9).
  const CommandResult r = runCommand({"sh", "-c", "kill -9 $$"});
  EXPECT_EQ(r.exit_code, -1);
  EXPECT_NE(r.error.find("signal 9"), std::string::npos) << r.error;
}

TEST(Slurm, RunCommandPassesArgumentsUnchangedWithoutAShell) {
  // Reference: the arguments themselves. Through a shell, ';' would end the command, $(x)
  // would be substituted and the quotes removed.
  EXPECT_EQ(runCommand({"printf", "%s", "a;b $(x)"}).out, "a;b $(x)");
  EXPECT_EQ(runCommand({"printf", "%s|%s|%s", "a  b", "'c\"d`e`", "$HOME\n*"}).out, "a  b|'c\"d`e`|$HOME\n*");
}

TEST(Slurm, RunCommandReadsBothStreamsPastThePipeBuffer) {
  // Reference: the byte counts written (beyond Linux's 64 KiB pipe buffer on each stream: a
  // reader that drained one stream only would deadlock or lose output).
  const CommandResult r = runCommand(
      {"sh", "-c", "head -c 300000 /dev/zero | tr '\\0' a; head -c 200000 /dev/zero | tr '\\0' b >&2; exit 3"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.out, std::string(300000, 'a'));
  EXPECT_EQ(r.err, std::string(200000, 'b'));
}

// ---- what Slurm says ------------------------------------------------------------------------

TEST(Slurm, ParseScontrolReadsStateReasonAndExitCodeFromTheLinesSlurmPrints) {
  // Reference: docs/slurm.md, "What the one-node cluster reports" (`scontrol -o show job`:
  // one line of KEY=VALUE words; ExitCode is <exit status>:<signal>).
  const SlurmTaskState failed = parseScontrol(
      "JobId=5 ArrayJobId=2 ArrayTaskId=3 JobName=flexmbd-b1 UserId=root(0) GroupId=root(0) "
      "MCS_label=N/A Priority=4294901757 Nice=0 Account=(null) QOS=(null) JobState=FAILED "
      "Reason=NonZeroExitCode Dependency=(null) Requeue=1 Restarts=0 BatchFlag=1 Reboot=0 "
      "ExitCode=3:0 DerivedExitCode=0:0 RunTime=00:00:00 TimeLimit=UNLIMITED "
      "Command=/tmp/spool/b1/task.sh WorkDir=/tmp/spool/b1 StdOut=/tmp/spool/b1/slurm-3.out\n");
  EXPECT_EQ(failed.state, "FAILED");
  EXPECT_EQ(failed.reason, "NonZeroExitCode");
  EXPECT_EQ(failed.exit_code, "3:0");

  const SlurmTaskState killed = parseScontrol(
      "JobId=7 ArrayJobId=6 ArrayTaskId=0 JobName=x JobState=FAILED Reason=JobLaunchFailure "
      "Dependency=(null) ExitCode=0:9");
  EXPECT_EQ(killed.state, "FAILED");
  EXPECT_EQ(killed.reason, "JobLaunchFailure");
  EXPECT_EQ(killed.exit_code, "0:9");

  const SlurmTaskState cancelled = parseScontrol("JobId=9 JobState=CANCELLED Reason=None ExitCode=0:15");
  EXPECT_EQ(cancelled.state, "CANCELLED");
  EXPECT_EQ(cancelled.reason, "None");
  EXPECT_EQ(cancelled.exit_code, "0:15");

  // Without -o: the same keys over indented lines.
  const SlurmTaskState multi = parseScontrol(
      "JobId=11 ArrayJobId=10 ArrayTaskId=4 JobName=x\n   UserId=root(0) GroupId=root(0)\n"
      "   JobState=PENDING Reason=JobArrayTaskLimit Dependency=(null)\n   ExitCode=0:0\n");
  EXPECT_EQ(multi.state, "PENDING");
  EXPECT_EQ(multi.reason, "JobArrayTaskLimit");
  EXPECT_EQ(multi.exit_code, "0:0");

  const SlurmTaskState none = parseScontrol("");
  EXPECT_EQ(none.state + none.reason + none.exit_code, "");
}

TEST(Slurm, DescribeEndSaysHowATaskEndedInWords) {
  // Reference: slurm.h's examples and docs/slurm.md's ExitCode (<exit status>:<signal>).
  EXPECT_EQ(describeEnd({"FAILED", "NonZeroExitCode", "3:0"}), "exit code 3 (Slurm: FAILED, NonZeroExitCode)");
  EXPECT_EQ(describeEnd({"FAILED", "JobLaunchFailure", "0:9"}),
            "killed by signal 9 (Slurm: FAILED, JobLaunchFailure)");
  EXPECT_EQ(describeEnd({"FAILED", "NonZeroExitCode", "137:0"}),
            "exit code 137 (Slurm: FAILED, NonZeroExitCode)");
  EXPECT_EQ(describeEnd({"CANCELLED", "None", "0:15"}), "killed by signal 15 (Slurm: CANCELLED)");
  EXPECT_EQ(describeEnd({"COMPLETED", "None", "0:0"}), "ended (Slurm: COMPLETED)");
  EXPECT_EQ(describeEnd({"", "", ""}), "Slurm no longer knows the task");
  EXPECT_EQ(describeEnd(parseScontrol("JobState=TIMEOUT Reason=TimeLimit ExitCode=0:15")),
            "killed by signal 15 (Slurm: TIMEOUT, TimeLimit)");
}

// ---- the executor ---------------------------------------------------------------------------

TEST(Slurm, TheExecutorRefusesInvalidOptions) {
  // Reference: slurm.h, std::runtime_error for an invalid option or a spool it cannot make.
  const std::string dir = freshDir("options");
  SlurmOptions o;
  o.spool = dir + "/spool";
  o.poll_s = 0.05;
  o.binary = "flexmbd";
  EXPECT_THROW(SlurmExecutor{o}, std::runtime_error);
  o.binary = "bin/flexmbd";
  EXPECT_THROW(SlurmExecutor{o}, std::runtime_error);
  o.binary = "/bin/true";
  o.throttle = 0;
  EXPECT_THROW(SlurmExecutor{o}, std::runtime_error);
  o.throttle = 3;
  o.retries = -1;
  EXPECT_THROW(SlurmExecutor{o}, std::runtime_error);
  o.retries = 0;
  o.spool = dir + "/50%";
  EXPECT_THROW(SlurmExecutor{o}, std::runtime_error);
  o.spool = dir + "/spool";
  SlurmExecutor ok(o);
  EXPECT_EQ(ok.slots(), 3);
  EXPECT_EQ(ok.spool().dir(), fs::absolute(o.spool).lexically_normal().string());
  // No binary given: this program's own (absolute) path.
  o.binary.clear();
  SlurmExecutor self(o);
  EXPECT_TRUE(fs::path(self.options().binary).is_absolute()) << self.options().binary;
  EXPECT_EQ(self.options().binary, fs::read_symlink("/proc/self/exe").string());
  fs::remove_all(dir);
}

TEST(Slurm, WithoutSbatchEveryJobEndsFailedSayingSbatchCouldNotRun) {
  // Reference: slurm.h (a submission that cannot be made ends its jobs failed) and
  // runCommand's error for a program not on PATH.
  const std::string dir = freshDir("nosbatch");
  const std::string empty = dir + "/empty-bin";
  fs::create_directories(empty);
  SlurmOptions o;
  o.spool = dir + "/spool";
  o.binary = "/bin/true";
  o.poll_s = 0.05;
  const auto jobs = taskJobs(2);
  std::atomic<int> ended{0};
  {
    PathGuard path(empty);
    SlurmExecutor ex(o);
    ex.start(jobsOf(jobs), "b1", [&] { ++ended; });
    EXPECT_TRUE(waitUntil([&] { return jobs[0]->finished() && jobs[1]->finished(); }));
  }
  EXPECT_EQ(ended, 2);
  for (const auto& j : jobs) {
    EXPECT_EQ(j->state(), JobStatus::failed);
    const auto a = j->absorbed();
    ASSERT_EQ(a.size(), 1u);
    EXPECT_EQ(a[0].status, "failed");
    EXPECT_NE(a[0].error.find("cannot run sbatch"), std::string::npos) << a[0].error;
  }
  fs::remove_all(dir);
}

TEST(Slurm, SbatchsRefusalReachesEveryJobsError) {
  // Reference: what the fake sbatch printed on stderr (Slurm's wording for a bad account).
  FakeSlurm slurm("refused");
  slurm.put("sbatch.fail",
            "sbatch: error: Batch job submission failed: Invalid account or account/partition "
            "combination specified\n");
  const auto jobs = taskJobs(3);
  std::atomic<int> ended{0};
  {
    PathGuard path(slurm.path());
    SlurmExecutor ex(slurm.options());
    ex.start(jobsOf(jobs), "b1", [&] { ++ended; });
    EXPECT_TRUE(waitUntil([&] { return jobs[2]->finished(); }));
  }
  EXPECT_EQ(slurm.calls("sbatch"), 1u);
  EXPECT_EQ(ended, 3);
  for (const auto& j : jobs) {
    EXPECT_EQ(j->state(), JobStatus::failed);
    ASSERT_EQ(j->absorbed().size(), 1u);
    EXPECT_NE(j->absorbed()[0].error.find(
                  "Batch job submission failed: Invalid account or account/partition combination specified"),
              std::string::npos)
        << j->absorbed()[0].error;
  }
}

TEST(Slurm, SbatchIsGivenTheArrayTheOptionsAndTheTaskScriptAsArguments) {
  // Reference: slurm.h and docs/slurm.md (one `sbatch --array=0-(N-1)%K` per submission, the
  // task's output in the spool folder, the script with the binary and the folder), and
  // spool.h (arrays.json records the Slurm ids "42_k").
  FakeSlurm slurm("args");
  slurm.put("squeue.out", "42_0|PENDING\n42_1|RUNNING\n42_2|PENDING\n");
  SlurmOptions o = slurm.options();
  o.throttle = 3;
  o.partition = "debug";
  o.account = "acct";
  o.time_limit = "1:00:00";
  o.sbatch_args = {"--mem=100M", "--comment=a b;c $(x)"};
  const auto jobs = taskJobs(3);
  PathGuard path(slurm.path());
  SlurmExecutor ex(o);
  ex.start(jobsOf(jobs), "b1", [] {});
  const std::string f = ex.spool().folder("b1");
  EXPECT_EQ(slurm.log("sbatch.args.1"),
            (std::vector<std::string>{"--parsable", "--job-name=flexmbd-b1", "--array=0-2%3",
                                      "--output=" + f + "/slurm-%a.out", "--chdir=" + f,
                                      "--partition=debug", "--account=acct", "--time=1:00:00",
                                      "--mem=100M", "--comment=a b;c $(x)", f + "/task.sh",
                                      "/bin/true", f}));
  for (int k = 0; k < 3; ++k) {
    const TaskInfo t = jobs[k]->task();
    EXPECT_EQ(t.executor, "slurm");
    EXPECT_EQ(t.job, "42_" + std::to_string(k));
    EXPECT_EQ(t.attempts, 1);
    EXPECT_EQ(readText(f + "/task-" + std::to_string(k) + ".json"), "{}");
  }
  const auto a = ex.spool().readArrays("b1");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->job_of, (std::vector<std::string>{"42_0", "42_1", "42_2"}));
  EXPECT_EQ(a->attempts, (std::vector<int>{1, 1, 1}));
  EXPECT_FALSE(a->finished);
  // squeue's states reach the jobs; they run until their tasks' files say otherwise.
  EXPECT_TRUE(waitUntil([&] { return jobs[1]->task().state == "RUNNING"; }));
  EXPECT_EQ(jobs[0]->task().state, "PENDING");
  for (const auto& j : jobs) EXPECT_EQ(j->state(), JobStatus::running);
  EXPECT_EQ(slurm.calls("scontrol"), 0u);
}

TEST(Slurm, ATaskWhoseSummaryIsWrittenEndsDoneWithTheRowsOfItsCsv) {
  // Reference: the CSV and summary written into the task's spool folder, read back with ==.
  FakeSlurm slurm("done");
  slurm.put("squeue.out", "42_0|RUNNING\n");
  const auto jobs = taskJobs(1);
  std::atomic<int> ended{0};
  PathGuard path(slurm.path());
  SlurmExecutor ex(slurm.options());
  ex.start(jobsOf(jobs), "b1", [&] { ++ended; });
  ASSERT_TRUE(waitUntil([&] { return jobs[0]->task().state == "RUNNING"; }));
  EXPECT_EQ(jobs[0]->state(), JobStatus::running);
  const double a = 0.1 + 0.2;
  writeTaskFiles(ex.spool().folder("b1"), 0,
                 "t,ball.x,e\n0,1,-9.81\n" + io::formatNumber(a) + "," + io::formatNumber(1e-300) + ",2\n",
                 R"({"status":"ok","steps":300,"cpu_s":0.25,"t":0.30000000000000004,)"
                 R"("warnings":["w"],"exit_code":0,"rows":2})");
  ASSERT_TRUE(waitUntil([&] { return jobs[0]->finished(); }));
  EXPECT_EQ(jobs[0]->state(), JobStatus::done);
  const auto o = jobs[0]->absorbed();
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(o[0].status, "ok");
  EXPECT_EQ(o[0].exit_code, 0);
  EXPECT_EQ(o[0].steps, 300);
  EXPECT_EQ(o[0].t, a);
  EXPECT_EQ(o[0].warnings, (std::vector<std::string>{"w"}));
  EXPECT_EQ(o[0].columns, (std::vector<std::string>{"ball.x", "e"}));
  EXPECT_EQ(o[0].rows, (std::vector<double>{0, 1, -9.81, a, 1e-300, 2}));
  EXPECT_EQ(jobs[0]->task().state, "COMPLETED");
  EXPECT_EQ(jobs[0]->task().exit_code, 0);
  EXPECT_EQ(ended, 1);
  EXPECT_TRUE(waitUntil([&] {
    const auto r = ex.spool().readArrays("b1");
    return r && r->finished;
  }));
  EXPECT_EQ(slurm.calls("scontrol"), 0u);
}

TEST(Slurm, ATaskThatLeftWithoutItsSummaryEndsFailedWithSlurmsReason) {
  // Reference: docs/slurm.md, `kill -9` of the batch shell: FAILED, JobLaunchFailure, 0:9.
  FakeSlurm slurm("lost");
  slurm.put("scontrol.out",
            "JobId=43 ArrayJobId=42 ArrayTaskId=0 JobName=flexmbd-b1 JobState=FAILED "
            "Reason=JobLaunchFailure Dependency=(null) ExitCode=0:9\n");
  const auto jobs = taskJobs(1);
  std::atomic<int> ended{0};
  PathGuard path(slurm.path());
  SlurmExecutor ex(slurm.options());
  ex.start(jobsOf(jobs), "b1", [&] { ++ended; });
  ASSERT_TRUE(waitUntil([&] { return jobs[0]->finished(); }));
  EXPECT_EQ(jobs[0]->state(), JobStatus::failed);
  const auto o = jobs[0]->absorbed();
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(o[0].status, "lost");
  EXPECT_NE(o[0].error.find("42_0"), std::string::npos) << o[0].error;
  EXPECT_NE(o[0].error.find("killed by signal 9 (Slurm: FAILED, JobLaunchFailure)"), std::string::npos)
      << o[0].error;
  EXPECT_EQ(jobs[0]->task().state, "FAILED");
  EXPECT_EQ(jobs[0]->task().reason, "JobLaunchFailure");
  EXPECT_EQ(slurm.log("scontrol.calls").at(0), "-o show job 42_0");
  EXPECT_EQ(slurm.calls("sbatch"), 1u);  // retries = 0
  EXPECT_EQ(ended, 1);
  EXPECT_TRUE(waitUntil([&] {
    const auto r = ex.spool().readArrays("b1");
    return r && r->finished;
  }));
}

TEST(Slurm, ATaskSlurmNoLongerKnowsEndsFailedSayingSo) {
  // Reference: scontrol's answer for a job id it has forgotten (stderr, exit 1), and
  // describeEnd for an empty state.
  FakeSlurm slurm("forgotten");
  slurm.put("scontrol.err", "slurm_load_jobs error: Invalid job id specified\n");
  const auto jobs = taskJobs(1);
  PathGuard path(slurm.path());
  SlurmExecutor ex(slurm.options());
  ex.start(jobsOf(jobs), "b1", [] {});
  ASSERT_TRUE(waitUntil([&] { return jobs[0]->finished(); }));
  EXPECT_EQ(jobs[0]->state(), JobStatus::failed);
  ASSERT_EQ(jobs[0]->absorbed().size(), 1u);
  EXPECT_NE(jobs[0]->absorbed()[0].error.find("Slurm no longer knows the task"), std::string::npos)
      << jobs[0]->absorbed()[0].error;
  EXPECT_EQ(jobs[0]->task().state, "UNKNOWN");
}

TEST(Slurm, NothingIsConcludedWhileSqueueCannotAnswer) {
  // Reference: slurm.cpp, "Nothing is concluded while Slurm does not answer": with squeue
  // failing, the job keeps running and scontrol is never asked; once squeue answers (and the
  // task is not in it), scontrol is asked and the job ends.
  FakeSlurm slurm("unreachable");
  slurm.put("squeue.err", "squeue: error: Unable to contact slurm controller (connect failure)\n");
  slurm.put("scontrol.out", "JobState=FAILED Reason=NonZeroExitCode ExitCode=3:0\n");
  const auto jobs = taskJobs(1);
  PathGuard path(slurm.path());
  SlurmExecutor ex(slurm.options());
  ex.start(jobsOf(jobs), "b1", [] {});
  ASSERT_TRUE(waitUntil([&] { return slurm.calls("squeue") >= 6; }));
  EXPECT_EQ(jobs[0]->state(), JobStatus::running);
  EXPECT_EQ(slurm.calls("scontrol"), 0u);
  fs::remove(slurm.dir() + "/log/squeue.err");
  ASSERT_TRUE(waitUntil([&] { return jobs[0]->finished(); }));
  EXPECT_EQ(jobs[0]->state(), JobStatus::failed);
  ASSERT_EQ(jobs[0]->absorbed().size(), 1u);
  EXPECT_NE(jobs[0]->absorbed()[0].error.find("exit code 3 (Slurm: FAILED, NonZeroExitCode)"),
            std::string::npos)
      << jobs[0]->absorbed()[0].error;
  EXPECT_EQ(jobs[0]->absorbed()[0].exit_code, 3);
  EXPECT_EQ(jobs[0]->task().exit_code, 3);
}

TEST(Slurm, ALostTaskIsSubmittedAgainUpToRetriesAndAloneAfterItsFilesAreCleared) {
  // Reference: slurm.h, tasks that ended without a summary are resubmitted up to `retries`
  // times (the fake sbatch counts its calls), only those tasks (--array=1-1), after what
  // they left half-written is removed (spool.h, clearTask).
  FakeSlurm slurm("retry");
  slurm.put("scontrol.out", "JobState=FAILED Reason=JobLaunchFailure ExitCode=0:9\n");
  const auto jobs = taskJobs(2);
  PathGuard path(slurm.path());
  SlurmExecutor ex(slurm.options(1));
  ex.stage("b1", jobsOf(jobs));
  const std::string f = ex.spool().folder("b1");
  // Task 0 has ended ok before the first poll; task 1 left a half-written CSV.
  writeTaskFiles(f, 0, "t,x\n0,5\n", R"({"status":"ok","exit_code":0,"t":0})");
  putText(f + "/task-1.csv.part", "t,x\n0,");
  ex.start(jobsOf(jobs), "b1", [] {});
  ASSERT_TRUE(waitUntil([&] { return jobs[1]->finished(); }));
  EXPECT_EQ(jobs[0]->state(), JobStatus::done);
  ASSERT_EQ(jobs[0]->absorbed().size(), 1u);
  EXPECT_EQ(jobs[0]->absorbed()[0].rows, (std::vector<double>{0, 5}));
  EXPECT_EQ(jobs[1]->state(), JobStatus::failed);
  EXPECT_EQ(slurm.calls("sbatch"), 2u);
  const auto first = slurm.log("sbatch.args.1"), second = slurm.log("sbatch.args.2");
  ASSERT_GE(first.size(), 3u);
  ASSERT_GE(second.size(), 3u);
  EXPECT_EQ(first[2], "--array=0-1%8");
  EXPECT_EQ(second[2], "--array=1-1%8");
  EXPECT_FALSE(fs::exists(f + "/task-1.csv.part"));
  const auto o = jobs[1]->absorbed();
  ASSERT_EQ(o.size(), 1u);  // the first attempt's end was not absorbed
  EXPECT_EQ(o[0].status, "lost");
  EXPECT_NE(o[0].error.find("43_1"), std::string::npos) << o[0].error;
  EXPECT_NE(o[0].error.find("after 2 attempts"), std::string::npos) << o[0].error;
  EXPECT_EQ(jobs[1]->task().job, "43_1");
  EXPECT_EQ(jobs[1]->task().attempts, 2);
  ASSERT_TRUE(waitUntil([&] {
    const auto r = ex.spool().readArrays("b1");
    return r && r->finished;
  }));
  const auto r = ex.spool().readArrays("b1");
  EXPECT_EQ(r->job_of, (std::vector<std::string>{"42_0", "43_1"}));
  EXPECT_EQ(r->attempts, (std::vector<int>{1, 2}));
}

TEST(Slurm, AClientsCancelIsSentToScancelAndTheJobEndsCancelled) {
  // Reference: slurm.h (scancel for the tasks whose jobs a client cancelled) and
  // docs/slurm.md (a cancelled running task: CANCELLED, None, 0:15).
  FakeSlurm slurm("cancel");
  slurm.put("squeue.out", "42_0|RUNNING\n42_1|RUNNING\n");
  slurm.put("scontrol.out", "JobId=43 ArrayJobId=42 ArrayTaskId=0 JobState=CANCELLED Reason=None ExitCode=0:15\n");
  const auto jobs = taskJobs(2);
  PathGuard path(slurm.path());
  SlurmExecutor ex(slurm.options());
  ex.start(jobsOf(jobs), "b1", [] {});
  ASSERT_TRUE(waitUntil([&] { return jobs[0]->task().state == "RUNNING"; }));
  EXPECT_TRUE(jobs[0]->cancel());
  ASSERT_TRUE(waitUntil([&] { return jobs[0]->finished(); }));
  EXPECT_EQ(jobs[0]->state(), JobStatus::cancelled);
  EXPECT_FALSE(jobs[0]->interrupted());
  EXPECT_EQ(slurm.log("scancel.calls"), (std::vector<std::string>{"42_0"}));
  const auto o = jobs[0]->absorbed();
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(o[0].status, "cancelled");
  EXPECT_EQ(o[0].error, "cancelled: killed by signal 15 (Slurm: CANCELLED)");
  // The other task is not in squeue any more either (the fake scancel emptied it) and ends
  // as scontrol says, but was never scancelled.
  ASSERT_TRUE(waitUntil([&] { return jobs[1]->finished(); }));
  EXPECT_EQ(jobs[1]->state(), JobStatus::cancelled);
  EXPECT_EQ(slurm.calls("scancel"), 1u);
}

TEST(Slurm, StageWritesTheFolderUnstageRemovesItAndTheQuotaRefusesWith507) {
  // Reference: slurm.h (stage, unstage) and spool.h (507 when the quota has no room).
  FakeSlurm slurm("stage");
  PathGuard path(slurm.path());
  SlurmExecutor ex(slurm.options());
  const auto jobs = taskJobs(2);
  ex.stage("b1", jobsOf(jobs));
  const std::string f = ex.spool().folder("b1");
  EXPECT_EQ(readText(f + "/task-1.json"), "{}");
  ex.unstage("b1");
  EXPECT_FALSE(fs::exists(f));
  // A folder it did not stage is not its to remove.
  ex.spool().create("b2", {"{}"});
  ex.unstage("b2");
  EXPECT_TRUE(fs::exists(ex.spool().folder("b2")));
  // A job without a model file is refused before anything is written.
  auto bare = std::make_shared<TaskJob>("r9", "");
  EXPECT_THROW(ex.stage("b3", {bare}), std::invalid_argument);
  EXPECT_FALSE(fs::exists(ex.spool().dir() + "/b3"));

  SlurmOptions small = slurm.options();
  small.spool = slurm.dir() + "/small-spool";
  small.spool_quota_bytes = 512;
  SlurmExecutor tiny(small);
  try {
    tiny.stage("b1", jobsOf(jobs));
    ADD_FAILURE() << "staged past the quota";
  } catch (const JobRefused& e) {
    EXPECT_EQ(e.httpStatus(), 507);
  }
  // start() stages what was not staged: past the quota its jobs end failed saying why (the
  // monitor ends them: start() is called under the queue's lock).
  tiny.start(jobsOf(jobs), "b4", [] {});
  EXPECT_TRUE(waitUntil([&] { return jobs[0]->finished() && jobs[1]->finished(); }));
  for (const auto& j : jobs) {
    EXPECT_EQ(j->state(), JobStatus::failed);
    ASSERT_EQ(j->absorbed().size(), 1u);
    EXPECT_NE(j->absorbed()[0].error.find("quota"), std::string::npos) << j->absorbed()[0].error;
  }
  EXPECT_EQ(slurm.calls("sbatch"), 0u);
}

TEST(Slurm, AJobWithoutAModelFileEndsFailedAndIsNotSubmitted) {
  // Reference: slurm.h, "Every job must have a taskModel(); one that has none ends failed."
  FakeSlurm slurm("nomodel");
  PathGuard path(slurm.path());
  SlurmExecutor ex(slurm.options());
  auto bare = std::make_shared<TaskJob>("r1", "");
  ex.start({bare}, "b1", [] {});
  EXPECT_TRUE(waitUntil([&] { return bare->finished(); }));
  EXPECT_EQ(bare->state(), JobStatus::failed);
  ASSERT_EQ(bare->absorbed().size(), 1u);
  EXPECT_NE(bare->absorbed()[0].error.find("model file"), std::string::npos) << bare->absorbed()[0].error;
  EXPECT_EQ(slurm.calls("sbatch"), 0u);
}

TEST(Slurm, ResumeTakesUpTheRecordedArraysAndDoesNotRetryAFinishedOne) {
  // Reference: slurm.h (resume: the folder holds arrays.json and as many tasks as jobs) and
  // spool.h (arrays.json's job ids and attempts); an array recorded finished is not
  // submitted again (the fake sbatch is never called).
  FakeSlurm slurm("resume");
  slurm.put("scontrol.out", "JobState=FAILED Reason=NonZeroExitCode ExitCode=3:0\n");
  {
    Spool s(slurm.options().spool, std::uint64_t(1) << 30, 64);
    s.create("b3", {"{}", "{}"});
    s.writeArrays("b3", SpoolArrays{{"42_0", "42_1"}, {1, 1}, true});
    writeTaskFiles(s.folder("b3"), 0, "t,x\n0,1\n1,2\n", R"({"status":"ok","exit_code":0,"t":1})");
  }
  const auto jobs = taskJobs(2);
  std::atomic<int> ended{0};
  PathGuard path(slurm.path());
  SlurmExecutor ex(slurm.options(1));
  const auto one = taskJobs(1);
  EXPECT_FALSE(ex.resume(jobsOf(one), "b3", [] {}));  // two tasks recorded, one job
  EXPECT_FALSE(ex.resume(jobsOf(jobs), "b8", [] {}));  // nothing recorded
  ASSERT_TRUE(ex.resume(jobsOf(jobs), "b3", [&] { ++ended; }));
  EXPECT_EQ(jobs[1]->task().job, "42_1");
  EXPECT_EQ(jobs[1]->task().executor, "slurm");
  ASSERT_TRUE(waitUntil([&] { return jobs[0]->finished() && jobs[1]->finished(); }));
  EXPECT_EQ(jobs[0]->state(), JobStatus::done);
  ASSERT_EQ(jobs[0]->absorbed().size(), 1u);
  EXPECT_EQ(jobs[0]->absorbed()[0].rows, (std::vector<double>{0, 1, 1, 2}));
  EXPECT_EQ(jobs[1]->state(), JobStatus::failed);
  ASSERT_EQ(jobs[1]->absorbed().size(), 1u);
  EXPECT_NE(jobs[1]->absorbed()[0].error.find("exit code 3 (Slurm: FAILED, NonZeroExitCode)"),
            std::string::npos)
      << jobs[1]->absorbed()[0].error;
  EXPECT_EQ(slurm.calls("sbatch"), 0u);
  EXPECT_EQ(ended, 2);
  EXPECT_EQ(one[0]->state(), JobStatus::queued);  // not taken up: left to the caller
}

TEST(Slurm, ARunManagerListsTheSpoolsBatchesAndSkipsFoldersThatAreNotOnes) {
  // Reference: runs.h (useSlurm: the spool's batches listed again, same run ids, new ids
  // after them) and spool.h (a batch's folder is "b" and its serial). A folder whose record
  // is not a batch of ours ("bx", a trade-off's "T3-1") is passed over, not fatal.
  FakeSlurm slurm("manager");
  {
    Spool s(slurm.options().spool, std::uint64_t(1) << 30, 64);
    s.create("b4", {"{}"});
    s.writeArrays("b4", SpoolArrays{{"42_0"}, {1}, true});
    SpoolBatch b{"b4", "pend", {"bodies.ball.mass"}, {{"2"}}, {}, {{"r9", "pend", {"x"}, 1.0}}};
    s.writeBatch(b);
    writeTaskFiles(s.folder("b4"), 0, "t,x\n0,1\n1,2\n", R"({"status":"ok","exit_code":0,"t":1,"steps":10})");
    s.create("bx", {"{}"});
    SpoolBatch odd = b;
    odd.id = "bx";
    s.writeBatch(odd);
    s.create("T3-1", {"{}"});
  }
  PathGuard path(slurm.path());
  RunManager runs;
  runs.useSlurm(std::make_shared<SlurmExecutor>(slurm.options()));
  const auto b = runs.findBatch("b4");
  ASSERT_TRUE(b);
  EXPECT_FALSE(runs.findBatch("bx"));
  ASSERT_EQ(b->runs.size(), 1u);
  EXPECT_EQ(b->runs[0]->id(), "r9");
  EXPECT_EQ(b->executor, "slurm");
  ASSERT_TRUE(waitUntil([&] { return b->runs[0]->finished(); }));
  EXPECT_EQ(b->runs[0]->state(), JobStatus::done);
  EXPECT_EQ(b->runs[0]->lastRow(), (std::vector<double>{1, 2}));
  EXPECT_EQ(b->runs[0]->status().steps, 10);
  runs.shutdown();
}

}  // namespace
}  // namespace flexmbd::server
