#include "io/csv.h"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace flexmbd::io {

void appendNumber(std::string& out, double value) {
  // Non-finite values first: to_chars would also print them, but spell them out explicitly.
  if (std::isnan(value)) {
    out += "nan";
    return;
  }
  if (std::isinf(value)) {
    out += value > 0 ? "inf" : "-inf";
    return;
  }
  // Shortest round-trip form (std::to_chars without a precision).
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (result.ec != std::errc()) throw std::logic_error("formatNumber: buffer too small");
  out.append(buffer, result.ptr);
}

std::string formatNumber(double value) {
  std::string text;
  appendNumber(text, value);
  return text;
}

namespace {

// A header field, quoted when it holds a separator, a quote or a line break.
void appendField(std::string& out, const std::string& field) {
  if (field.find_first_of(",\"\r\n") == std::string::npos) {
    out += field;
    return;
  }
  out += '"';
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

}  // namespace

CsvWriter::CsvWriter(std::ostream& out) : out_(out) {}

CsvWriter::~CsvWriter() { out_.flush(); }

void CsvWriter::header(const std::vector<std::string>& columns) {
  if (started_) throw std::logic_error("CsvWriter::header: output already started");
  line_ = "t";
  for (const auto& column : columns) {
    line_ += ',';
    appendField(line_, column);
  }
  has_header_ = true;
  columns_ = columns.size();
  writeLine(true);
}

void CsvWriter::row(double t, const double* values, std::size_t n) {
  if (has_header_ && n != columns_) {
    throw std::invalid_argument("CsvWriter::row: " + std::to_string(n) + " values for " +
                                std::to_string(columns_) + " columns");
  }
  line_.clear();
  appendNumber(line_, t);
  for (std::size_t i = 0; i < n; ++i) {
    line_ += ',';
    appendNumber(line_, values[i]);
  }
  writeLine(rows_ == 0);
  ++rows_;
}

// Writes the current line; flushes when asked or when the last flush is kFlushInterval old.
void CsvWriter::writeLine(bool flush_now) {
  started_ = true;
  line_ += '\n';
  out_.write(line_.data(), static_cast<std::streamsize>(line_.size()));
  const auto now = std::chrono::steady_clock::now();
  if (flush_now || now - last_flush_ >= kFlushInterval) {
    out_.flush();
    last_flush_ = now;
  }
  if (!out_) throw std::runtime_error("CSV output: write failed");
}

void CsvWriter::flush() {
  out_.flush();
  last_flush_ = std::chrono::steady_clock::now();
  if (!out_) throw std::runtime_error("CSV output: write failed");
}

}  // namespace flexmbd::io

namespace flexmbd::io {

namespace {

// Splits one CSV line into fields (RFC 4180 quotes: "" inside a quoted field is a quote).
std::vector<std::string> splitLine(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') fields.back() += '"', ++i;
      else if (c == '"') quoted = false;
      else fields.back() += c;
    } else if (c == '"') quoted = true;
    else if (c == ',') fields.emplace_back();
    else if (c != '\r') fields.back() += c;
  }
  return fields;
}

bool parseNumber(const std::string& field, double& out) {
  const char* b = field.data();
  const char* e = b + field.size();
  while (b < e && *b == ' ') ++b;
  while (e > b && e[-1] == ' ') --e;
  if (b == e) return false;
  const std::string f(b, e);
  if (f == "nan" || f == "inf" || f == "-inf") {
    out = f == "nan" ? NAN : f == "inf" ? INFINITY : -INFINITY;
    return true;
  }
  const auto r = std::from_chars(f.data(), f.data() + f.size(), out);
  return r.ec == std::errc() && r.ptr == f.data() + f.size();
}

}  // namespace

bool readCsv(const std::string& text, std::vector<std::string>& columns, std::vector<double>& t,
             std::vector<std::vector<double>>& rows, std::string& problem) {
  columns.clear();
  t.clear();
  rows.clear();
  size_t pos = 0, line_no = 0;
  bool header = false;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (line.find_first_not_of(" \r\t") == std::string::npos) {
      if (end == text.size()) break;
      continue;
    }
    std::vector<std::string> f = splitLine(line);
    if (!header) {
      if (f.empty() || f[0] != "t") {
        problem = "line 1: the header must start with the column t";
        return false;
      }
      columns.assign(f.begin() + 1, f.end());
      header = true;
      continue;
    }
    if (f.size() != columns.size() + 1) {
      problem = "line " + std::to_string(line_no) + ": " + std::to_string(f.size()) +
                " fields, the header has " + std::to_string(columns.size() + 1);
      return false;
    }
    std::vector<double> row(columns.size());
    double tk = 0.0;
    bool ok = parseNumber(f[0], tk);
    for (size_t j = 0; ok && j < columns.size(); ++j) ok = parseNumber(f[j + 1], row[j]);
    if (!ok) {
      problem = "line " + std::to_string(line_no) + ": a field is not a number";
      return false;
    }
    if (!t.empty() && !(tk > t.back())) {
      problem = "line " + std::to_string(line_no) + ": t does not increase";
      return false;
    }
    t.push_back(tk);
    rows.push_back(std::move(row));
    if (end == text.size()) break;
  }
  if (!header) {
    problem = "empty file: no header line";
    return false;
  }
  return true;
}

}  // namespace flexmbd::io
