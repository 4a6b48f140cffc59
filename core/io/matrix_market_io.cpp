// Matrix Market and CalculiX coordinate text: one entry per line, checked line by line.
#include "io/matrix_market_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

namespace flexmbd::io {

namespace {

// Problems reported per file, at most.
constexpr std::size_t kMaxIssues = 20;
// Largest row or column count read (an int holds the indices).
constexpr long long kMaxSize = 1000000000;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string lineName(int line) { return "line " + std::to_string(line); }

// Lines of `text` with their numbers (from 1), '\r' dropped.
struct Lines {
  explicit Lines(const std::string& text) : in(text) {}
  bool next(std::string& line) {
    if (!std::getline(in, line)) return false;
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }
  std::istringstream in;
  int number = 0;
};

bool blank(const std::string& line) {
  return line.find_first_not_of(" \t") == std::string::npos;
}

// "row column value" with indices in [1, rows] x [1, columns]; an issue otherwise.
bool readEntry(const std::string& line, int number, CoordinateMatrix& m,
               std::vector<spec::Issue>& issues) {
  std::istringstream in(line);
  long long i = 0, j = 0;
  std::string value, extra;
  if (!(in >> i >> j >> value) || (in >> extra)) {
    issues.push_back({lineName(number), "expected \"row column value\", got \"" + line + "\""});
    return false;
  }
  double v = 0.0;
  std::size_t used = 0;
  try {
    v = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != value.size() || !std::isfinite(v)) {
    issues.push_back({lineName(number), "value \"" + value + "\" is not a finite number"});
    return false;
  }
  if (i < 1 || i > m.rows || j < 1 || j > m.columns) {
    issues.push_back({lineName(number), "index (" + std::to_string(i) + ", " + std::to_string(j) +
                                            ") outside the " + std::to_string(m.rows) + " x " +
                                            std::to_string(m.columns) + " matrix (from 1)"});
    return false;
  }
  m.row.push_back(static_cast<int>(i - 1));
  m.column.push_back(static_cast<int>(j - 1));
  m.value.push_back(v);
  return true;
}

// The banner's problem, "" when it is a supported one; sets `symmetric`.
std::string bannerProblem(const std::string& line, bool& symmetric) {
  std::istringstream in(lower(line));
  std::string tag, object, format, field, symmetry;
  in >> tag >> object >> format >> field >> symmetry;
  if (tag != "%%matrixmarket" || object != "matrix")
    return "the first line must be \"%%MatrixMarket matrix coordinate real general\" (or "
           "symmetric), got \"" + line + "\"";
  if (format != "coordinate") return "only the coordinate format is read, not \"" + format + "\"";
  if (field != "real" && field != "integer" && field != "double")
    return "only real or integer entries are read, not \"" + field + "\"";
  if (symmetry != "general" && symmetry != "symmetric")
    return "only general or symmetric matrices are read, not \"" + symmetry + "\"";
  symmetric = symmetry == "symmetric";
  return "";
}

}  // namespace

std::vector<spec::Issue> parseMatrixMarket(const std::string& text, CoordinateMatrix& out) {
  out = CoordinateMatrix{};
  std::vector<spec::Issue> issues;
  Lines lines(text);
  std::string line;
  if (!lines.next(line)) return {{"", "empty Matrix Market file"}};
  if (const std::string p = bannerProblem(line, out.symmetric); !p.empty())
    return {{lineName(1), p}};
  // Comments, then the size line.
  bool sized = false;
  while (!sized && lines.next(line)) sized = !blank(line) && line[0] != '%';
  if (!sized) return {{"", "no size line \"rows columns entries\""}};
  long long rows = 0, columns = 0, entries = 0;
  std::istringstream size(line);
  std::string extra;
  if (!(size >> rows >> columns >> entries) || (size >> extra) || rows < 1 || columns < 1 ||
      entries < 0 || rows > kMaxSize || columns > kMaxSize) {
    return {{lineName(lines.number),
             "expected the size line \"rows columns entries\" (positive, at most 1e9 rows and "
             "columns), got \"" + line + "\""}};
  }
  out.rows = static_cast<int>(rows);
  out.columns = static_cast<int>(columns);
  if (out.symmetric && rows != columns)
    return {{lineName(lines.number), "a symmetric matrix must be square"}};
  long long read = 0;
  while (lines.next(line) && issues.size() < kMaxIssues) {
    if (blank(line) || line[0] == '%') continue;
    ++read;
    if (read > entries) {
      issues.push_back({lineName(lines.number),
                        "more entries than the " + std::to_string(entries) + " the size line says"});
      break;
    }
    if (!readEntry(line, lines.number, out, issues)) continue;
    if (out.symmetric && out.row.back() < out.column.back()) {
      issues.push_back({lineName(lines.number),
                        "entry above the diagonal in a symmetric file (give the lower triangle)"});
    }
  }
  if (issues.empty() && read < entries) {
    issues.push_back({"", std::to_string(read) + " entries, fewer than the " +
                              std::to_string(entries) + " the size line says"});
  }
  return issues;
}

std::vector<spec::Issue> parseCalculixMatrix(const std::string& text, int size,
                                             CoordinateMatrix& out) {
  out = CoordinateMatrix{};
  out.rows = out.columns = size;
  out.symmetric = true;
  std::vector<spec::Issue> issues;
  Lines lines(text);
  std::string line;
  while (lines.next(line) && issues.size() < kMaxIssues) {
    if (blank(line)) continue;
    if (!readEntry(line, lines.number, out, issues)) continue;
    if (out.row.back() > out.column.back()) {
      issues.push_back({lineName(lines.number),
                        "entry below the diagonal (CalculiX writes the upper triangle)"});
    }
  }
  if (issues.empty() && out.value.empty()) issues.push_back({"", "no entries"});
  return issues;
}

}  // namespace flexmbd::io
