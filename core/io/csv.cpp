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

void CsvWriter::header(const std::vector<std::string>& columns) {
  if (started_) throw std::logic_error("CsvWriter::header: output already started");
  line_ = "t";
  for (const auto& column : columns) {
    line_ += ',';
    appendField(line_, column);
  }
  has_header_ = true;
  columns_ = columns.size();
  writeLine();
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
  writeLine();
  ++rows_;
}

// Writes the current line and flushes it to the stream's destination.
void CsvWriter::writeLine() {
  started_ = true;
  line_ += '\n';
  out_.write(line_.data(), static_cast<std::streamsize>(line_.size()));
  out_.flush();
  if (!out_) throw std::runtime_error("CSV output: write failed");
}

}  // namespace flexmbd::io
