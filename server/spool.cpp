#include "spool.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "io/csv.h"
#include "io/model_writer.h"
#include "model_store.h"

namespace flexmbd::server {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

// The task script: the same text for every submission (nothing from a request is in it).
// Its arguments are the flexmbd binary on the node and the submission's folder.
constexpr const char* kTaskScript =
    "#!/bin/sh\n"
    "# One task of a flexmbd Slurm array (docs/slurm.md), written by flexmbd: the same text for\n"
    "# every submission. $1: the flexmbd binary on the node; $2: the submission's spool folder.\n"
    "# flexmbd run --summary writes the CSV and then the summary through .part files.\n"
    "k=\"$SLURM_ARRAY_TASK_ID\"\n"
    "exec \"$1\" run \"$2/task-$k.json\" --out \"$2/task-$k.csv\" --summary \"$2/task-$k.summary.json\" --quiet\n";

std::string readText(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) return {};
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void writeText(const fs::path& p, const std::string& text) {
  if (!writeThroughPart(p.string(), text)) throw std::runtime_error("cannot write " + p.string());
}

std::uint64_t folderBytes(const fs::path& dir) {
  std::uint64_t total = 0;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec)) total += it->file_size(ec);
  return total;
}

// The serial number in a submission's name ("b12" -> 12, "T3-grid" -> 3), for ordering.
long serialIn(const std::string& name) {
  std::size_t a = name.find_first_of("0123456789");
  if (a == std::string::npos) return -1;
  std::size_t b = name.find_first_not_of("0123456789", a);
  const std::string digits = name.substr(a, std::min<std::size_t>(b - a, 15));
  return std::stol(digits);
}

}  // namespace

bool writeThroughPart(const std::string& file, const std::string& text) {
  const std::string part = file + ".part";
  {
    std::ofstream f(part, std::ios::binary | std::ios::trunc);
    if (!(f << text) || !f.flush()) return false;
  }
  std::error_code ec;
  fs::rename(part, file, ec);
  return !ec;
}

std::string taskModelText(const spec::Model& model, const std::string& base_dir) {
  spec::Model m = model;
  for (auto& b : m.bodies) {
    std::string& file = b.formulation.modes_file;
    if (!file.empty() && fs::path(file).is_relative())
      file = fs::absolute(fs::path(base_dir) / file).lexically_normal().string();
  }
  return io::writeModel(m);
}

Spool::Spool(const std::string& dir, std::uint64_t quota_bytes, std::size_t max_kept)
    : quota_(quota_bytes), max_kept_(std::max<std::size_t>(1, max_kept)) {
  if (dir.empty()) throw std::runtime_error("the spool needs a folder (--spool DIR)");
  dir_ = fs::absolute(dir).lexically_normal().string();
  while (dir_.size() > 1 && dir_.back() == '/') dir_.pop_back();
  // '%' starts one of sbatch's file name patterns; control characters, quotes and line
  // breaks have no place in a path handed to the task script. Checked before anything is made.
  for (unsigned char c : dir_)
    if (c < 0x20 || c == '%' || c == '"' || c == '\\' || c == '`' || c == '$' || c == 0x7f)
      throw std::runtime_error("the spool folder's path may not hold '%', quotes, '$', '`', "
                               "backslashes or control characters: " + dir_);
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (!fs::is_directory(dir_)) throw std::runtime_error("cannot make the spool folder " + dir_);
}

std::string Spool::folder(const std::string& name) const {
  std::string why;
  if (!validModelName(name, why)) throw std::invalid_argument("invalid spool name '" + name + "': " + why);
  return dir_ + "/" + name;
}

void Spool::create(const std::string& name, const std::vector<std::string>& models) {
  std::uint64_t needed = 1024;
  for (const auto& m : models) needed += m.size();
  makeRoom(needed);
  const fs::path dir = folder(name);
  std::error_code ec;
  fs::remove_all(dir, ec);  // a leftover of an earlier server with the same ids
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot make " + dir.string() + ": " + ec.message());
  for (std::size_t k = 0; k < models.size(); ++k)
    writeText(dir / ("task-" + std::to_string(k) + ".json"), models[k]);
  // Unfinished from the start: makeRoom never removes it while its tasks may run.
  writeArrays(name, SpoolArrays{std::vector<std::string>(models.size()),
                                std::vector<int>(models.size(), 0), false});
  writeText(dir / "task.sh", kTaskScript);
  fs::permissions(dir / "task.sh", fs::perms::owner_all | fs::perms::group_read |
                                       fs::perms::group_exec | fs::perms::others_read |
                                       fs::perms::others_exec, ec);
}

void Spool::makeRoom(std::uint64_t needed) const {
  const std::vector<std::string> names = list();
  std::size_t count = names.size();
  std::uint64_t used = bytes();
  // The oldest finished submissions go first; unfinished ones are never removed.
  for (const auto& n : names) {
    if (used + needed <= quota_ && count < max_kept_) break;
    const auto a = readArrays(n);
    if (a && !a->finished) continue;
    const fs::path dir = folder(n);
    const std::uint64_t b = folderBytes(dir);
    std::error_code ec;
    fs::remove_all(dir, ec);
    if (!ec) {
      used -= std::min(used, b);
      --count;
    }
  }
  if (used + needed > quota_)
    throw JobRefused(507, "the spool " + dir_ + " holds " + std::to_string(used >> 20) +
                              " MB of unfinished submissions and its quota is " +
                              std::to_string(quota_ >> 20) + " MB: retry when some have ended");
}

bool Spool::outcome(const std::string& name, int k, TaskOutcome& out) const {
  const fs::path dir = folder(name);
  const std::string base = "task-" + std::to_string(k);
  const std::string summary = readText(dir / (base + ".summary.json"));
  if (summary.empty()) return false;
  json s;
  try {
    s = json::parse(summary);
  } catch (const std::exception&) {
    return false;  // not complete (the rename makes this rare): read again later
  }
  if (!s.is_object()) return false;
  TaskOutcome o;
  try {
    o.status = s.value("status", std::string("failed"));
    o.error = s.value("error", std::string());
    o.exit_code = s.value("exit_code", -1);
    o.t = s.value("t", 0.0);
    o.cpu_s = s.value("cpu_s", 0.0);
    o.steps = s.value("steps", 0L);
    o.newton_iterations = s.value("newton_iterations", 0L);
    o.factorizations = s.value("factorizations", 0L);
    o.rejected = s.value("rejected", 0L);
    if (s.contains("warnings") && s["warnings"].is_array())
      for (const auto& w : s["warnings"])
        if (w.is_string()) o.warnings.push_back(w.get<std::string>());
  } catch (const std::exception& e) {  // complete, but not what flexmbd run writes
    out = TaskOutcome{};
    out.status = "failed";
    out.error = "its summary is not one flexmbd run writes: " + std::string(e.what());
    return true;
  }
  // The rows: the CSV, renamed into place before the summary was written (a run that
  // loaded writes one, a header at least).
  const fs::path csv_file = dir / (base + ".csv");
  if (o.status != "invalid" && !fs::exists(csv_file)) {
    o.status = "failed";
    o.error = "its CSV " + csv_file.string() + " is missing";
  }
  const std::string csv = readText(csv_file);
  if (!csv.empty()) {
    std::vector<double> t;
    std::vector<std::vector<double>> rows;
    std::string problem;
    if (io::readCsv(csv, o.columns, t, rows, problem)) {
      for (std::size_t i = 0; i < t.size(); ++i) {
        o.rows.push_back(t[i]);
        o.rows.insert(o.rows.end(), rows[i].begin(), rows[i].end());
      }
    } else if (o.status == "ok") {
      o.status = "failed";
      o.error = "its CSV cannot be read: " + problem;
    }
  }
  out = std::move(o);
  return true;
}

void Spool::clearTask(const std::string& name, int k) const {
  const fs::path dir = folder(name);
  const std::string base = "task-" + std::to_string(k);
  std::error_code ec;
  for (const char* ext : {".csv", ".csv.part", ".summary.json", ".summary.json.part"})
    fs::remove(dir / (base + ext), ec);
}

void Spool::writeBatch(const SpoolBatch& b) const {
  json runs = json::array();
  for (const auto& r : b.runs)
    runs.push_back({{"id", r.id}, {"model", r.model}, {"columns", r.columns}, {"t_end", r.t_end}});
  const json j{{"id", b.id},         {"model", b.model},     {"paths", b.paths},
               {"values", b.values}, {"columns", b.columns}, {"runs", runs}};
  writeText(fs::path(folder(b.id)) / "batch.json", j.dump(1) + "\n");
}

std::optional<SpoolBatch> Spool::readBatch(const std::string& name) const {
  try {
    const json j = json::parse(readText(fs::path(folder(name)) / "batch.json"));
    SpoolBatch b;
    b.id = j.at("id").get<std::string>();
    b.model = j.at("model").get<std::string>();
    b.paths = j.at("paths").get<std::vector<std::string>>();
    b.values = j.at("values").get<std::vector<std::vector<std::string>>>();
    b.columns = j.at("columns").get<std::vector<std::string>>();
    for (const auto& r : j.at("runs"))
      b.runs.push_back({r.at("id").get<std::string>(), r.at("model").get<std::string>(),
                        r.at("columns").get<std::vector<std::string>>(), r.at("t_end").get<double>()});
    if (b.id != name || b.values.size() != b.runs.size()) return std::nullopt;
    return b;
  } catch (const std::exception&) {
    return std::nullopt;  // missing or not this program's
  }
}

void Spool::writeArrays(const std::string& name, const SpoolArrays& a) const {
  const json j{{"job_of", a.job_of}, {"attempts", a.attempts}, {"finished", a.finished}};
  writeText(fs::path(folder(name)) / "arrays.json", j.dump() + "\n");
}

std::optional<SpoolArrays> Spool::readArrays(const std::string& name) const {
  try {
    const json j = json::parse(readText(fs::path(folder(name)) / "arrays.json"));
    SpoolArrays a;
    a.job_of = j.at("job_of").get<std::vector<std::string>>();
    a.attempts = j.at("attempts").get<std::vector<int>>();
    a.finished = j.at("finished").get<bool>();
    if (a.attempts.size() != a.job_of.size()) return std::nullopt;
    return a;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::vector<std::string> Spool::list() const {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    std::string why;
    const std::string n = it->path().filename().string();
    if (it->is_directory(ec) && validModelName(n, why)) names.push_back(n);
  }
  std::sort(names.begin(), names.end(), [](const std::string& a, const std::string& b) {
    const long x = serialIn(a), y = serialIn(b);
    return x != y ? x < y : a < b;
  });
  return names;
}

std::uint64_t Spool::bytes() const { return folderBytes(dir_); }

}  // namespace flexmbd::server
