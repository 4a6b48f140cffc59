// The spool of the Slurm executor (docs/slurm.md): a folder on the cluster's shared
// filesystem with one folder per submission (a batch "b3", a trade-off's array "T2-grid"):
//   batch.json            the batch (RunManager): model, swept paths and values, its runs
//   arrays.json           the submissions (SlurmExecutor): Slurm job ids and attempts per task
//   task.sh               the task script: the same text for every submission
//   task-K.json           task K's model file, validated before it was written
//   task-K.csv            its sensor rows       } written by `flexmbd run --summary` through
//   task-K.summary.json   its summary, last     } FILE.part and a rename
//   slurm-K.out           what the task printed (sbatch --output)
// Folder names are checked ([A-Za-z0-9_-]{1,64}); the spool's size is bounded by a quota, and
// the oldest finished submissions are removed first. JSON is read and written here only.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "jobs.h"
#include "model/spec.h"

namespace flexmbd::server {

// Writes `text` to `file` through FILE.part and a rename: a reader sees the old file or the
// new one, never half (the task outputs, `flexmbd run --summary`). False when it cannot.
bool writeThroughPart(const std::string& file, const std::string& text);

// The model file a task runs: `model` as JSON, its modes files named by absolute paths
// (relative ones are relative to base_dir), so that it runs from any folder.
std::string taskModelText(const spec::Model& model, const std::string& base_dir);

// A batch as the spool keeps it, enough to list it again after a restart.
struct SpoolBatch {
  std::string id, model;
  std::vector<std::string> paths;
  std::vector<std::vector<std::string>> values;  // per run, one JSON text per path
  std::vector<std::string> columns;              // the batch's chosen sensors
  struct RunEntry {
    std::string id, model;
    std::vector<std::string> columns;  // sensor columns, without t
    double t_end = 0.0;
  };
  std::vector<RunEntry> runs;
};

// The Slurm submissions of a folder: per task, its current Slurm job id and attempts.
struct SpoolArrays {
  std::vector<std::string> job_of;  // per task: "1234_5" ("" before it was submitted)
  std::vector<int> attempts;        // per task
  bool finished = false;            // every task has ended
};

class Spool {
 public:
  // Makes the folder when it is missing; throws std::runtime_error when it cannot be made or
  // its path holds a character Slurm's file patterns or the task script would misread.
  Spool(const std::string& dir, std::uint64_t quota_bytes, std::size_t max_kept);
  const std::string& dir() const { return dir_; }

  // The folder of a submission; std::invalid_argument for a bad name.
  std::string folder(const std::string& name) const;
  // Writes a submission's folder: its task models and the script. Removes the oldest
  // finished submissions first while over the quota or the count; throws JobRefused (507)
  // when it still does not fit.
  void create(const std::string& name, const std::vector<std::string>& models);
  // Task K's outcome, when its summary is complete (its CSV read with it); false otherwise.
  bool outcome(const std::string& name, int k, TaskOutcome& out) const;
  // Removes what a task left half-written (before it is submitted again).
  void clearTask(const std::string& name, int k) const;

  void writeBatch(const SpoolBatch& b) const;
  std::optional<SpoolBatch> readBatch(const std::string& name) const;
  void writeArrays(const std::string& name, const SpoolArrays& a) const;
  std::optional<SpoolArrays> readArrays(const std::string& name) const;
  // The submissions, oldest first (by the serial number in their names, then by name).
  std::vector<std::string> list() const;
  // Bytes the spool holds.
  std::uint64_t bytes() const;

 private:
  void makeRoom(std::uint64_t needed) const;

  std::string dir_;
  std::uint64_t quota_;
  std::size_t max_kept_;
};

}  // namespace flexmbd::server
