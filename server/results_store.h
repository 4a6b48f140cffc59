// The results folder of `flexmbd serve` (docs/server.md, "Results folder"): the records of
// runs, batches and trade-offs, written when they start and when they end, read back when the
// server starts so that the REST API serves them again with the same ids.
//
// One file per record, `<id>.run`, `<id>.batch` or `<id>.tradeoff`: a line
// "flexmbd-results 1", a line with the header's length in bytes, the header (JSON) and then
// the record's numbers (sensor rows, last rows of a batch) as 8-byte little-endian doubles,
// bit for bit. Each file is written to a temporary file in the same folder, synced, then
// renamed over the record: a reader sees the old record or the new one, never half of one.
// Writes happen in order on the store's own thread (a newer record of an id replaces one
// still waiting); the records of finished jobs are removed oldest first past the quota.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "runs.h"
#include "tradeoff_jobs.h"

namespace flexmbd::server {

// A run as recorded. A record whose status is not final is a marker (the run had started).
struct RunRecord {
  RunStatus status;
  std::string scene;  // the stream's scene message (empty in a batch's record)
  bool live = false;
  double output_step = 0.0;
  std::vector<std::string> columns;  // sensor columns, without t
  std::vector<double> rows;          // row-major [t, values...]; a batch keeps the last row
};

// A batch as recorded: what GET /api/batch/{id} shows, each run with its last row.
struct BatchRecord {
  std::string id, model;
  std::vector<std::string> paths;
  std::vector<std::vector<std::string>> values;  // per run, one JSON text per path
  std::vector<std::string> columns;              // the chosen sensors/columns ("" = all)
  std::vector<RunRecord> runs;
  bool final = false;  // every run had ended when it was written
};

// A trade-off as recorded (outputs: null when it had no report).
struct TradeoffRecord {
  std::string id, model;
  JobStatus status = JobStatus::queued;
  int done = 0, total = 0;
  std::vector<spec::Issue> errors;
  std::shared_ptr<const TradeoffOutputs> outputs;
};

class ResultsStore {
 public:
  // Opens `dir` (created when missing), reads its records (a file that is not one is skipped
  // with a warning on stderr) and removes the oldest finished ones past `quota_bytes`.
  // Throws std::runtime_error when the folder cannot be created or read.
  ResultsStore(std::string dir, std::uint64_t quota_bytes);
  ~ResultsStore();  // flush()
  ResultsStore(const ResultsStore&) = delete;
  ResultsStore& operator=(const ResultsStore&) = delete;

  // nullptr when `dir` is empty (results in memory only), else a store on it.
  static std::shared_ptr<ResultsStore> open(const std::string& dir, std::uint64_t quota_bytes);

  // The records read when it opened, each list once, in id order (r2 before r10).
  std::vector<RunRecord> takeRuns();
  std::vector<BatchRecord> takeBatches();
  std::vector<TradeoffRecord> takeTradeoffs();

  // Queue a record to be written. False (nothing written) when its id is not one of the
  // server's (r12, b3, T4): ids are checked before they name a file.
  bool save(RunRecord r);
  bool save(BatchRecord b);
  bool save(TradeoffRecord t);
  // Waits until every queued record is written.
  void flush();

  const std::string& dir() const { return dir_; }
  std::uint64_t quota() const { return quota_; }
  // Bytes of the records on disk.
  std::uint64_t bytes() const;
  // What was skipped or failed (also printed on stderr), oldest first.
  std::vector<std::string> warnings() const;

 private:
  struct OnDisk {
    std::uint64_t bytes = 0, seq = 0;
    bool final = false;
  };
  struct Pending;
  void scan();
  void write(const std::string& file, Pending& p);  // on the writer thread
  void enforceQuota();                              // with m_ held
  void warn(const std::string& message);            // with m_ held
  std::uint64_t nextSeq();  // the order of saving: the quota removes the least recent first
  void enqueue(std::string file, std::unique_ptr<Pending> p);
  void writer();

  const std::string dir_;
  const std::uint64_t quota_;
  mutable std::mutex m_;
  std::condition_variable cv_, idle_;
  bool stopping_ = false, busy_ = false;
  std::uint64_t next_seq_ = 1;
  std::map<std::string, OnDisk> on_disk_;  // file name -> its record
  std::uint64_t total_ = 0;
  std::map<std::string, std::unique_ptr<Pending>> pending_;
  std::deque<std::string> order_;  // pending file names, oldest first
  std::vector<std::string> warnings_;
  std::vector<RunRecord> runs_;
  std::vector<BatchRecord> batches_;
  std::vector<TradeoffRecord> tradeoffs_;
  std::thread thread_;
};

}  // namespace flexmbd::server
