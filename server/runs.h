// Runs of `flexmbd serve` (interfaces.md section 3, docs/server.md): models compiled on the
// request's thread (so that an invalid model is a 400 with every problem), then jobs of the
// server's job queue (jobs.h), integrated on its pool of worker threads. Each run records its
// sensor rows (results as CSV or JSON, kept when it fails) and its frames (docs/streaming.md)
// for stream clients, live and replay. Batches are sets of runs from one model and a sweep.
// With a results folder (results_store.h) runs are recorded when they start and end, batches
// when they are made and when their runs have ended, and both are listed again when the
// server starts (their frames are not kept: no replay after a restart).
// No JSON and no HTTP here: rest.cpp, stream.cpp and results_store.cpp are the edges.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "jobs.h"
#include "model/spec.h"

namespace flexmbd {
struct LoadedModel;  // model_loader.h
class Simulation;
}

namespace flexmbd::server {

class ResultsStore;
class SlurmExecutor;
struct RunRecord;

struct RunLimits {
  int workers = 0;                         // threads integrating runs; 0 = one per core
  std::size_t max_queued = 256;            // runs waiting for a worker (batches included)
  std::size_t max_kept = 512;              // finished runs kept (oldest forgotten first)
  std::size_t max_batches_kept = 64;
  std::size_t max_result_values = 8 << 20; // sensor values (t included) per run: refused above
  // Recorded frames per run, with their velocities (for ParaView files): later frames live only.
  std::size_t max_frame_bytes = 64 << 20;
  std::size_t max_kept_bytes = std::size_t(1) << 30;  // results + frames of finished runs kept
  // Per run, s (0 = none): a run over either ends `failed` with the limit as its error, its
  // rows kept. Counted from the run's start on its worker (CPU: that worker thread's time).
  double max_run_wall_s = 3600.0;
  double max_run_cpu_s = 3600.0;
};

// A refused submission: the queue is full (429, retry later) or the server is stopping (503).
using RunRefused = JobRefused;

struct RunStatus {
  std::string id, model, error;
  JobStatus status = JobStatus::queued;
  double t = 0.0, t_end = 0.0;           // s: reached, to reach
  long steps = 0;
  double cpu_s = 0.0;
  std::vector<std::string> warnings;
  std::size_t rows = 0, frames = 0;
  bool frames_truncated = false;  // the recording limit was reached: later frames were live only
  long newton_iterations = 0, factorizations = 0, rejected = 0;
};

// One frame as recorded: its time and encoded bytes (shared with every client sending it).
struct Frame {
  double t = 0.0;
  std::uint32_t index = 0;
  std::shared_ptr<const std::string> bytes;
  // v at the frame's time, float32 like q (recorded frames; the ParaView files' velocities).
  std::shared_ptr<const std::vector<float>> v;
};

// A run: one job of the queue (id(), state(), finished(), cancel() are the Job's).
class Run final : public Job {
 public:
  const std::string& model() const { return model_; }
  // The scene message (JSON text), fixed before the run starts.
  const std::string& scene() const { return scene_; }
  bool live() const { return live_; }
  double outputStep() const { return output_step_; }

  // Sensor columns (without t), fixed before the run starts.
  const std::vector<std::string>& columns() const { return columns_; }
  RunStatus status() const;
  // Sensor columns (without t) and the rows so far, row-major [t, values...].
  void results(std::vector<std::string>& columns, std::vector<double>& rows) const;
  // The last row's values (t first), empty before the first row.
  std::vector<double> lastRow() const;

  // Frames: the recorded ones by index, and the latest one produced (recorded or not).
  std::size_t frameCount() const;
  bool frame(std::size_t i, Frame& out) const;
  bool latestFrame(Frame& out) const;
  // Grows with every new frame and status change (stream clients poll it).
  std::uint64_t version() const { return version_.load(); }

  // What the ParaView files of a finished run need (rest.cpp, GET /api/runs/{id}/vtk): its
  // spec and every recorded frame. False with why when it has none to give: not finished, or
  // its frames not all kept (the recording limit, forgotten, recovered after a restart, run by
  // another executor).
  bool paraviewInput(std::shared_ptr<const spec::Model>& spec, std::vector<Frame>& frames,
                     std::string& why) const;

  // Memory held by its results and recorded frames (bytes).
  std::size_t bytes() const override;
  // Frees the results, frames and spec of a forgotten run but its last row (batch tables show
  // it).
  void release() override;

  // What the results folder keeps: `marker` (status and scene, when it starts), `all` (and
  // every row) or `last_row` (status and last row, in a batch's record). A run the shutdown
  // cancelled is recorded as interrupted.
  enum class Keep { marker, all, last_row };
  RunRecord record(Keep keep) const;
  // It has started running (then it has a record).
  bool started() const { return started_.load(); }
  // The model file it runs on another executor (slurm.h); empty for a run of this process.
  std::string taskModel() const override { return task_model_; }

 protected:
  JobStatus execute(const std::atomic<bool>& cancel) override;
  void cancelledWhileQueued() override;
  void changed() override;
  // A task's rows and summary become the run's (a run on another executor).
  JobStatus absorb(const TaskOutcome& outcome) override;

 private:
  friend class RunManager;
  explicit Run(std::string id);
  // A recorded run (final; one recorded before it ended is interrupted).
  explicit Run(RunRecord recovered);

  std::string model_, scene_, task_model_;
  bool live_ = false;
  double output_step_ = 0.0;
  std::size_t max_frame_bytes_ = 0;
  double max_wall_s_ = 0.0, max_cpu_s_ = 0.0;  // RunLimits::max_run_wall_s, max_run_cpu_s
  std::unique_ptr<Simulation> sim_;  // released when the run ends
  std::shared_ptr<const spec::Model> spec_;  // what it ran (none for a recovered run)
  std::atomic<std::uint64_t> version_{0};
  std::atomic<bool> started_{false};
  std::function<void(const Run&)> on_change_;  // after every change of state (the record)

  mutable std::mutex m_;
  RunStatus st_;
  std::vector<std::string> columns_;
  std::vector<double> rows_;
  std::vector<Frame> frames_;
  std::size_t frame_bytes_ = 0;
  Frame latest_;
};

// A batch: the swept paths, each run's values (JSON text) and the runs.
struct Batch {
  std::string id, model;
  std::string executor = "local";  // where its runs run: "local" or "slurm"
  std::vector<std::string> paths;
  std::vector<std::vector<std::string>> values;  // per run, one per path
  std::vector<std::string> columns;              // final values shown: these sensors/columns, or all
  std::vector<std::shared_ptr<Run>> runs;
  // Its runs that have ended (done, failed or cancelled).
  std::size_t finished() const;
};

// The runs and batches of the server: one JobQueue of runs (ids r1, r2, ...).
class RunManager {
 public:
  // With `results`, the runs and batches recorded there are listed first (ids continue after
  // theirs) and new ones are recorded there.
  explicit RunManager(const RunLimits& limits = {}, std::shared_ptr<ResultsStore> results = nullptr);
  ~RunManager();  // shutdown()

  // Parses (text after overrides), loads referenced files from base_dir and compiles; every
  // problem goes to `issues` (nullptr returned). Does not queue.
  std::shared_ptr<Run> prepare(const std::string& text, const std::string& base_dir,
                               const std::string& model_name, std::vector<spec::Issue>& issues,
                               bool live = false);
  // The same for a model already loaded and compiled (model_loader.h); its problems, if any,
  // are returned as they are.
  // With `task_base_dir`, the run keeps its model as a file another executor can run (its
  // modes files named from that folder).
  std::shared_ptr<Run> prepare(LoadedModel loaded, const std::string& model_name,
                               std::vector<spec::Issue>& issues, bool live = false,
                               const std::optional<std::string>& task_base_dir = std::nullopt);
  // Queues prepared runs all together, or none: throws RunRefused when they do not fit.
  void enqueue(const std::vector<std::shared_ptr<Run>>& runs);
  // Queues a batch's runs (prepared) on `batch.executor` as one submission, or none (throws
  // RunRefused; std::invalid_argument for an executor the server does not have), and keeps
  // the batch (its id given here).
  std::shared_ptr<Batch> submitBatch(Batch batch);
  bool hasExecutor(const std::string& name) const { return queue_.hasExecutor(name); }
  // Adds the Slurm executor (before the first submission) and takes up the batches of its
  // spool: finished ones are listed, unfinished ones followed to their end.
  void useSlurm(std::shared_ptr<SlurmExecutor> slurm);
  const std::shared_ptr<SlurmExecutor>& slurm() const { return slurm_; }

  std::shared_ptr<Run> find(const std::string& id) const;
  std::shared_ptr<Batch> findBatch(const std::string& id) const;
  std::vector<std::shared_ptr<Run>> list() const;
  int workers() const { return queue_.slots(); }
  const RunLimits& limits() const { return limits_; }
  // The results folder (nullptr: results in memory only).
  const std::shared_ptr<ResultsStore>& results() const { return results_; }

  // Cancels every queued and running run and joins the workers. Later submissions get 503.
  void shutdown() { queue_.shutdown(); }

 private:
  void recover();
  void keepBatch(std::shared_ptr<Batch> b);   // with m_ held
  void recordBatch(const Batch& b);           // with m_ held
  void persist(const Run& run);               // a run's state changed

  RunLimits limits_;
  std::shared_ptr<ResultsStore> results_;
  std::shared_ptr<SlurmExecutor> slurm_;
  JobQueue queue_;
  mutable std::mutex m_;  // the batches
  long next_batch_ = 1;
  std::map<std::string, std::shared_ptr<Batch>> batches_;
  std::deque<std::string> batch_order_;
  std::map<std::string, std::string> batch_of_;  // run id -> its batch's id
};

}  // namespace flexmbd::server
