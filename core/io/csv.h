// CSV output of sensor samples (interfaces.md section 2): a header line `t,<columns>` and one
// row per sample, each number in its shortest exact decimal form.
#pragma once

#include <chrono>
#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

namespace flexmbd::io {

// Shortest decimal text that reads back (strtod) to exactly `value`: "0.1", "1e-05", "-0";
// non-finite values give "nan", "inf" and "-inf".
std::string formatNumber(double value);

// Appends formatNumber(value) to `out`.
void appendNumber(std::string& out, double value);

// Reads CSV text as written by CsvWriter (or any CSV of numbers with a header line whose
// first column is t): the header names after "t", and one row of numbers per line (blank
// lines skipped; quoted header fields allowed). Returns false with `problem` naming the line
// when a field is not a number or a row has the wrong number of fields.
bool readCsv(const std::string& text, std::vector<std::string>& columns, std::vector<double>& t,
             std::vector<std::vector<double>>& rows, std::string& problem);

// Writes CSV to a stream it does not own. The header and the first row are flushed at once,
// later rows at least every kFlushInterval of wall-clock time (a flush is a system call, as
// costly as formatting the row), and everything by flush() and the destructor: a crash loses
// at most the rows of the last interval, a failed step none.
class CsvWriter {
 public:
  static constexpr std::chrono::milliseconds kFlushInterval{100};

  explicit CsvWriter(std::ostream& out);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  // Writes "t,<columns>". Column names holding ',', '"' or a line break are quoted (RFC 4180).
  // Throws std::logic_error when a header or a row was already written, std::runtime_error
  // when the stream fails.
  void header(const std::vector<std::string>& columns);

  // Writes "t,v[0],...,v[n-1]". Throws std::invalid_argument when a header was written and n
  // differs from its column count, std::runtime_error when the stream fails.
  void row(double t, const double* values, std::size_t n);
  void row(double t, const std::vector<double>& values) { row(t, values.data(), values.size()); }

  // Rows written so far.
  std::size_t rows() const { return rows_; }

  // Flushes the rows written so far to the stream's destination. Throws std::runtime_error
  // when the stream fails.
  void flush();

 private:
  void writeLine(bool flush_now);

  std::ostream& out_;
  std::string line_;  // reused between rows
  bool started_ = false;
  bool has_header_ = false;
  std::size_t columns_ = 0;
  std::size_t rows_ = 0;
  std::chrono::steady_clock::time_point last_flush_;
};

}  // namespace flexmbd::io
