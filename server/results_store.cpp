#include "results_store.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace flexmbd::server {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

struct ResultsStore::Pending {
  std::string bytes;
  bool final = false;
  std::uint64_t seq = 0;
};

namespace {

const std::string kMagic = "flexmbd-results 1\n";

// ---- names ----------------------------------------------------------------------------------

// The id's serial number when `id` is `prefix` and 1 to 15 digits (no leading zero), else -1.
long serialOf(const std::string& id, char prefix) {
  if (id.size() < 2 || id.size() > 16 || id[0] != prefix || id[1] == '0') return -1;
  for (std::size_t i = 1; i < id.size(); ++i)
    if (id[i] < '0' || id[i] > '9') return -1;
  return std::stol(id.substr(1));
}

struct Kind {
  const char* ext;
  char prefix;
};
const Kind kRun{".run", 'r'}, kBatch{".batch", 'b'}, kTradeoff{".tradeoff", 'T'};

// The kind and id a record's file name says; false for any other name.
bool parseName(const std::string& name, Kind& kind, std::string& id) {
  for (const Kind& k : {kRun, kBatch, kTradeoff}) {
    const std::string ext = k.ext;
    if (name.size() > ext.size() && name.compare(name.size() - ext.size(), ext.size(), ext) == 0) {
      id = name.substr(0, name.size() - ext.size());
      kind = k;
      return serialOf(id, k.prefix) > 0;
    }
  }
  return false;
}

// A temporary file of ours: "." + a record's name + ".tmp".
bool isTemporary(const std::string& name) {
  Kind k;
  std::string id;
  return name.size() > 5 && name[0] == '.' && name.compare(name.size() - 4, 4, ".tmp") == 0 &&
         parseName(name.substr(1, name.size() - 5), k, id);
}

// ---- encoding -------------------------------------------------------------------------------

// Non-finite numbers are null in JSON (and NaN when read back).
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double numOf(const json& j) { return j.is_null() ? NAN : j.get<double>(); }

bool littleEndian() {
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

std::string encode(const json& header, const std::vector<double>& values) {
  const std::string h = header.dump(-1, ' ', false, json::error_handler_t::replace);
  std::string out = kMagic + std::to_string(h.size()) + "\n" + h;
  const std::size_t at = out.size();
  out.resize(at + 8 * values.size());
  if (littleEndian()) {  // the bytes as they are in memory
    if (!values.empty()) std::memcpy(&out[at], values.data(), 8 * values.size());
    return out;
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, &values[i], 8);
    for (int b = 0; b < 8; ++b) out[at + 8 * i + b] = static_cast<char>((bits >> (8 * b)) & 0xff);
  }
  return out;
}

// The header and numbers of a record's bytes; false with why when they are not one.
bool decode(const std::string& bytes, json& header, std::vector<double>& values, std::string& why) {
  if (bytes.compare(0, kMagic.size(), kMagic) != 0) return why = "not a results record", false;
  const std::size_t eol = bytes.find('\n', kMagic.size());
  if (eol == std::string::npos || eol - kMagic.size() > 12) return why = "no header length", false;
  const std::string len_text = bytes.substr(kMagic.size(), eol - kMagic.size());
  if (len_text.empty() ||
      !std::all_of(len_text.begin(), len_text.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return why = "bad header length", false;
  const std::size_t len = std::stoul(len_text);
  if (len > bytes.size() - eol - 1) return why = "truncated header", false;
  try {
    header = json::parse(bytes.substr(eol + 1, len));
  } catch (const std::exception& e) {
    return why = std::string("header is not JSON: ") + e.what(), false;
  }
  if (!header.is_object() || !header.contains("values") || !header["values"].is_number_unsigned())
    return why = "header without its number of values", false;
  const std::size_t n = header["values"].get<std::size_t>();
  const std::size_t at = eol + 1 + len;
  if ((bytes.size() - at) % 8 != 0 || (bytes.size() - at) / 8 != n)
    return why = "holds " + std::to_string(bytes.size() - at) + " bytes of numbers, not " +
                 std::to_string(n) + " values",
           false;
  values.resize(n);
  if (littleEndian()) {
    if (n) std::memcpy(values.data(), &bytes[at], 8 * n);
    return true;
  }
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t bits = 0;
    for (int b = 0; b < 8; ++b)
      bits |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[at + 8 * i + b])) << (8 * b);
    std::memcpy(&values[i], &bits, 8);
  }
  return true;
}

// ---- records <-> JSON -----------------------------------------------------------------------

json statusJson(const RunStatus& s) {
  return {{"id", s.id},
          {"model", s.model},
          {"status", toString(s.status)},
          {"error", s.error},
          {"t", num(s.t)},
          {"t_end", num(s.t_end)},
          {"steps", s.steps},
          {"cpu_s", num(s.cpu_s)},
          {"warnings", s.warnings},
          {"rows", s.rows},
          {"frames", s.frames},
          {"frames_truncated", s.frames_truncated},
          {"newton_iterations", s.newton_iterations},
          {"factorizations", s.factorizations},
          {"rejected", s.rejected}};
}

JobStatus statusOf(const json& j) {
  JobStatus s;
  if (!fromString(j.get<std::string>(), s)) throw std::runtime_error("unknown status");
  return s;
}

RunStatus statusFrom(const json& j) {
  RunStatus s;
  s.id = j.at("id").get<std::string>();
  s.model = j.at("model").get<std::string>();
  s.status = statusOf(j.at("status"));
  s.error = j.at("error").get<std::string>();
  s.t = numOf(j.at("t"));
  s.t_end = numOf(j.at("t_end"));
  s.steps = j.at("steps").get<long>();
  s.cpu_s = numOf(j.at("cpu_s"));
  s.warnings = j.at("warnings").get<std::vector<std::string>>();
  s.rows = j.at("rows").get<std::size_t>();
  s.frames = j.at("frames").get<std::size_t>();
  s.frames_truncated = j.at("frames_truncated").get<bool>();
  s.newton_iterations = j.at("newton_iterations").get<long>();
  s.factorizations = j.at("factorizations").get<long>();
  s.rejected = j.at("rejected").get<long>();
  return s;
}

json runJson(const RunRecord& r) {
  return {{"status", statusJson(r.status)}, {"columns", r.columns}, {"live", r.live},
          {"output_step", num(r.output_step)}, {"scene", r.scene}, {"values", r.rows.size()}};
}

// The run of a header (its "values" numbers from `values` at `at`, advanced past them).
RunRecord runFrom(const json& j, const std::vector<double>& values, std::size_t& at) {
  RunRecord r;
  r.status = statusFrom(j.at("status"));
  r.columns = j.at("columns").get<std::vector<std::string>>();
  r.live = j.at("live").get<bool>();
  r.output_step = numOf(j.at("output_step"));
  r.scene = j.at("scene").get<std::string>();
  const std::size_t n = j.at("values").get<std::size_t>();
  if (n > values.size() - at || n % (r.columns.size() + 1) != 0)
    throw std::runtime_error("its rows do not match its columns");
  r.rows.assign(values.begin() + static_cast<long>(at), values.begin() + static_cast<long>(at + n));
  at += n;
  return r;
}

json batchJson(const BatchRecord& b, std::vector<double>& values) {
  json runs = json::array();
  for (const RunRecord& r : b.runs) {
    runs.push_back(runJson(r));
    values.insert(values.end(), r.rows.begin(), r.rows.end());
  }
  return {{"id", b.id},     {"model", b.model},   {"paths", b.paths}, {"values_per_run", b.values},
          {"columns", b.columns}, {"final", b.final}, {"runs", runs}, {"values", values.size()}};
}

BatchRecord batchFrom(const json& j, const std::vector<double>& values) {
  BatchRecord b;
  b.id = j.at("id").get<std::string>();
  b.model = j.at("model").get<std::string>();
  b.paths = j.at("paths").get<std::vector<std::string>>();
  b.values = j.at("values_per_run").get<std::vector<std::vector<std::string>>>();
  b.columns = j.at("columns").get<std::vector<std::string>>();
  b.final = j.at("final").get<bool>();
  std::size_t at = 0;
  for (const json& r : j.at("runs")) b.runs.push_back(runFrom(r, values, at));
  if (b.values.size() != b.runs.size()) throw std::runtime_error("runs and values differ in count");
  for (const auto& v : b.values)
    if (v.size() != b.paths.size()) throw std::runtime_error("a run's values do not match the paths");
  return b;
}

json tradeoffJson(const TradeoffRecord& t) {
  json errors = json::array();
  for (const auto& e : t.errors) errors.push_back({{"path", e.path}, {"message", e.message}});
  json out{{"id", t.id}, {"model", t.model}, {"status", toString(t.status)}, {"done", t.done},
           {"total", t.total}, {"errors", errors}, {"values", 0}};
  if (t.outputs)
    out["outputs"] = {{"report", t.outputs->report}, {"csv", t.outputs->csv}, {"svg", t.outputs->svg}};
  return out;
}

TradeoffRecord tradeoffFrom(const json& j) {
  TradeoffRecord t;
  t.id = j.at("id").get<std::string>();
  t.model = j.at("model").get<std::string>();
  t.status = statusOf(j.at("status"));
  t.done = j.at("done").get<int>();
  t.total = j.at("total").get<int>();
  for (const json& e : j.at("errors"))
    t.errors.push_back({e.at("path").get<std::string>(), e.at("message").get<std::string>()});
  if (j.contains("outputs")) {
    const json& o = j["outputs"];
    t.outputs = std::make_shared<const TradeoffOutputs>(
        TradeoffOutputs{o.at("report"), o.at("csv").get<std::string>(), o.at("svg").get<std::string>()});
  }
  return t;
}

// ---- files ----------------------------------------------------------------------------------

// Writes `bytes` to dir/file through dir/.file.tmp: synced, then renamed. False with why.
bool writeAtomically(const std::string& dir, const std::string& file, const std::string& bytes,
                     std::string& why) {
  const std::string tmp = dir + "/." + file + ".tmp", path = dir + "/" + file;
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return why = std::string("cannot create ") + tmp + ": " + std::strerror(errno), false;
  std::size_t done = 0;
  bool ok = true;
  while (ok && done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) ok = false;
    else done += static_cast<std::size_t>(n);
  }
  ok = ok && ::fsync(fd) == 0;
  if (!ok) why = std::string("cannot write ") + tmp + ": " + std::strerror(errno);
  ok = (::close(fd) == 0) && ok;
  if (ok && ::rename(tmp.c_str(), path.c_str()) != 0) {
    why = std::string("cannot rename ") + tmp + ": " + std::strerror(errno);
    ok = false;
  }
  if (!ok) {
    ::unlink(tmp.c_str());
    return false;
  }
  // The rename itself made durable.
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return true;
}

bool readFile(const std::string& path, std::uint64_t size, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  out.resize(size);
  in.read(&out[0], static_cast<std::streamsize>(size));
  out.resize(static_cast<std::size_t>(in.gcount()));
  return !in.bad() && in.peek() == std::char_traits<char>::eof();
}

long serialOfAny(const std::string& id) { return id.size() > 1 ? std::stol(id.substr(1)) : 0; }

}  // namespace

// ---- the store ------------------------------------------------------------------------------

ResultsStore::ResultsStore(std::string dir, std::uint64_t quota_bytes)
    : dir_(std::move(dir)), quota_(quota_bytes) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (!fs::is_directory(dir_, ec))
    throw std::runtime_error("results folder '" + dir_ + "' cannot be created or is not a folder");
  scan();
  thread_ = std::thread([this] { writer(); });
}

ResultsStore::~ResultsStore() {
  flush();
  {
    std::lock_guard<std::mutex> lock(m_);
    stopping_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

std::shared_ptr<ResultsStore> ResultsStore::open(const std::string& dir, std::uint64_t quota_bytes) {
  if (dir.empty()) return nullptr;
  return std::make_shared<ResultsStore>(dir, quota_bytes);
}

void ResultsStore::warn(const std::string& message) {
  warnings_.push_back(message);
  std::cerr << "flexmbd serve: results: " << message << std::endl;
}

// Reads every record, skipping what is not one; then the quota.
void ResultsStore::scan() {
  std::lock_guard<std::mutex> lock(m_);
  std::error_code ec;
  struct Found {
    std::string file;
    std::uint64_t seq;
  };
  std::vector<Found> found;
  std::map<std::string, RunRecord> runs;
  std::map<std::string, BatchRecord> batches;
  std::map<std::string, TradeoffRecord> tradeoffs;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const fs::file_status st = it->symlink_status(ec);
    if (isTemporary(name) && fs::is_regular_file(st)) {  // a write cut short: never a record
      fs::remove(it->path(), ec);
      continue;
    }
    Kind kind;
    std::string id;
    if (!fs::is_regular_file(st) || !parseName(name, kind, id)) {
      warn("skipped '" + name + "': not a results record");
      continue;
    }
    const std::uint64_t size = fs::file_size(it->path(), ec);
    std::string bytes, why;
    json header;
    std::vector<double> values;
    // Not read when larger than any record this store writes (the quota, at least 1 GiB).
    if (ec || size > std::max<std::uint64_t>(quota_, std::uint64_t(1) << 30)) {
      warn("skipped '" + name + "': larger than the quota or unreadable");
      continue;
    }
    if (!readFile(it->path().string(), size, bytes) || !decode(bytes, header, values, why)) {
      warn("skipped '" + name + "': " + (why.empty() ? "unreadable" : why));
      continue;
    }
    bool final = false;
    try {
      if (header.at("kind").get<std::string>() != std::string(kind.ext + 1))
        throw std::runtime_error("its kind is not its name's");
      const std::uint64_t seq = header.at("seq").get<std::uint64_t>();
      if (kind.prefix == 'r') {
        std::size_t at = 0;
        RunRecord r = runFrom(header, values, at);
        if (r.status.id != id) throw std::runtime_error("holds run " + r.status.id);
        final = isFinal(r.status.status);
        runs[name] = std::move(r);
      } else if (kind.prefix == 'b') {
        BatchRecord b = batchFrom(header, values);
        if (b.id != id) throw std::runtime_error("holds batch " + b.id);
        final = b.final;
        batches[name] = std::move(b);
      } else {
        TradeoffRecord t = tradeoffFrom(header);
        if (t.id != id) throw std::runtime_error("holds trade-off " + t.id);
        final = isFinal(t.status);
        tradeoffs[name] = std::move(t);
      }
      on_disk_[name] = {size, seq, final};
      total_ += size;
      next_seq_ = std::max(next_seq_, seq + 1);
    } catch (const std::exception& e) {
      warn("skipped '" + name + "': " + e.what());
    }
  }
  if (ec) throw std::runtime_error("results folder '" + dir_ + "' cannot be read: " + ec.message());
  enforceQuota();
  // What the quota left, in id order.
  auto bySerial = [](const std::string& a, const std::string& b) {
    return serialOfAny(a) < serialOfAny(b);
  };
  for (auto& [file, r] : runs)
    if (on_disk_.count(file)) runs_.push_back(std::move(r));
  for (auto& [file, b] : batches)
    if (on_disk_.count(file)) batches_.push_back(std::move(b));
  for (auto& [file, t] : tradeoffs)
    if (on_disk_.count(file)) tradeoffs_.push_back(std::move(t));
  std::sort(runs_.begin(), runs_.end(), [&](const auto& a, const auto& b) { return bySerial(a.status.id, b.status.id); });
  std::sort(batches_.begin(), batches_.end(), [&](const auto& a, const auto& b) { return bySerial(a.id, b.id); });
  std::sort(tradeoffs_.begin(), tradeoffs_.end(), [&](const auto& a, const auto& b) { return bySerial(a.id, b.id); });
}

// Removes finished records, least recently written first, until the folder fits the quota.
void ResultsStore::enforceQuota() {
  while (total_ > quota_) {
    auto oldest = on_disk_.end();
    for (auto it = on_disk_.begin(); it != on_disk_.end(); ++it)
      if (it->second.final && (oldest == on_disk_.end() || it->second.seq < oldest->second.seq))
        oldest = it;
    if (oldest == on_disk_.end()) return;  // only markers of unfinished jobs are left
    std::error_code ec;
    fs::remove(dir_ + "/" + oldest->first, ec);
    if (ec) warn("cannot remove '" + oldest->first + "': " + ec.message());
    total_ -= oldest->second.bytes;
    on_disk_.erase(oldest);
  }
}

std::vector<RunRecord> ResultsStore::takeRuns() {
  std::lock_guard<std::mutex> lock(m_);
  return std::move(runs_);
}

std::vector<BatchRecord> ResultsStore::takeBatches() {
  std::lock_guard<std::mutex> lock(m_);
  return std::move(batches_);
}

std::vector<TradeoffRecord> ResultsStore::takeTradeoffs() {
  std::lock_guard<std::mutex> lock(m_);
  return std::move(tradeoffs_);
}

std::uint64_t ResultsStore::nextSeq() {
  std::lock_guard<std::mutex> lock(m_);
  return next_seq_++;
}

bool ResultsStore::save(RunRecord r) {
  if (serialOf(r.status.id, 'r') <= 0) return false;
  auto p = std::make_unique<Pending>(Pending{{}, isFinal(r.status.status), nextSeq()});
  const auto encodeRun = [&] {
    json header = runJson(r);
    header["kind"] = "run";
    header["seq"] = p->seq;
    p->bytes = encode(header, r.rows);
  };
  encodeRun();
  if (p->bytes.size() > quota_) {
    // The status is kept, the rows and scene are not.
    r.status.warnings.push_back("results not kept after a restart: " + std::to_string(p->bytes.size()) +
                                " bytes, above the results quota of " + std::to_string(quota_));
    r.rows.clear();
    r.scene.clear();
    encodeRun();
  }
  enqueue(r.status.id + kRun.ext, std::move(p));
  return true;
}

bool ResultsStore::save(BatchRecord b) {
  if (serialOf(b.id, 'b') <= 0) return false;
  auto p = std::make_unique<Pending>(Pending{{}, b.final, nextSeq()});
  std::vector<double> values;
  json header = batchJson(b, values);
  header["kind"] = "batch";
  header["seq"] = p->seq;
  p->bytes = encode(header, values);
  enqueue(b.id + kBatch.ext, std::move(p));
  return true;
}

bool ResultsStore::save(TradeoffRecord t) {
  if (serialOf(t.id, 'T') <= 0) return false;
  auto p = std::make_unique<Pending>(Pending{{}, isFinal(t.status), nextSeq()});
  json header = tradeoffJson(t);
  header["kind"] = "tradeoff";
  header["seq"] = p->seq;
  p->bytes = encode(header, {});
  enqueue(t.id + kTradeoff.ext, std::move(p));
  return true;
}

void ResultsStore::enqueue(std::string file, std::unique_ptr<Pending> p) {
  {
    std::lock_guard<std::mutex> lock(m_);
    if (p->bytes.size() > quota_) {
      warn("not saved '" + file + "': " + std::to_string(p->bytes.size()) + " bytes, above the quota");
      return;
    }
    // A job's final record is never replaced by an earlier state of it.
    const auto waiting = pending_.find(file);
    const auto written = on_disk_.find(file);
    if (!p->final && ((waiting != pending_.end() && waiting->second->final) ||
                      (written != on_disk_.end() && written->second.final)))
      return;
    if (waiting == pending_.end()) order_.push_back(file);
    pending_[file] = std::move(p);  // a newer record of the same id replaces a waiting one
  }
  cv_.notify_all();
}

void ResultsStore::writer() {
  std::unique_lock<std::mutex> lock(m_);
  for (;;) {
    cv_.wait(lock, [this] { return stopping_ || !order_.empty(); });
    if (order_.empty()) return;  // stopping, nothing left
    const std::string file = order_.front();
    order_.pop_front();
    std::unique_ptr<Pending> p = std::move(pending_[file]);
    pending_.erase(file);
    busy_ = true;
    lock.unlock();
    std::string why;
    const bool ok = writeAtomically(dir_, file, p->bytes, why);
    lock.lock();
    busy_ = false;
    if (ok) {
      auto& d = on_disk_[file];
      total_ = total_ - d.bytes + p->bytes.size();
      d = {p->bytes.size(), p->seq, p->final};
      enforceQuota();
    } else {
      warn("not saved '" + file + "': " + why);
    }
    idle_.notify_all();
  }
}

void ResultsStore::flush() {
  std::unique_lock<std::mutex> lock(m_);
  idle_.wait(lock, [this] { return order_.empty() && !busy_; });
}

std::uint64_t ResultsStore::bytes() const {
  std::lock_guard<std::mutex> lock(m_);
  return total_;
}

std::vector<std::string> ResultsStore::warnings() const {
  std::lock_guard<std::mutex> lock(m_);
  return warnings_;
}

}  // namespace flexmbd::server
