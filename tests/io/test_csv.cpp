// core/io/csv.cpp: shortest round-trip numbers, the CSV writer and reader.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include "io/csv.h"

namespace flexmbd::io {
namespace {

// The shortest printf "%.*g" text that reads back to x (at most 17 digits are needed).
std::string shortestPrintf(double x) {
  char text[400];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, x);
    if (std::strtod(text, nullptr) == x) break;
  }
  return text;
}

// Checks that formatNumber(x) reads back to exactly x (bit for bit) and is no longer than the
// shortest round-trip printf text.
void expectShortestRoundTrip(double x) {
  const std::string text = formatNumber(x);
  const double back = std::strtod(text.c_str(), nullptr);
  ASSERT_EQ(std::memcmp(&back, &x, sizeof x), 0) << text << " for " << x;
  EXPECT_LE(text.size(), shortestPrintf(x).size()) << text << " vs " << shortestPrintf(x);
}

TEST(Csv, FormatNumberKnownValues) {
  EXPECT_EQ(formatNumber(0.0), "0");
  EXPECT_EQ(formatNumber(-0.0), "-0");
  EXPECT_EQ(formatNumber(1.0), "1");
  EXPECT_EQ(formatNumber(100.0), "100");
  EXPECT_EQ(formatNumber(0.1), "0.1");
  EXPECT_EQ(formatNumber(-2.5), "-2.5");
  EXPECT_EQ(formatNumber(1e-5), "1e-05");
  EXPECT_EQ(formatNumber(207e9), "2.07e+11");
  EXPECT_EQ(formatNumber(123456.0), "123456");
  EXPECT_EQ(formatNumber(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(formatNumber(0.1 + 0.2), "0.30000000000000004");
}

TEST(Csv, FormatNumberSpecialValues) {
  EXPECT_EQ(formatNumber(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(formatNumber(-std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(formatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(formatNumber(-std::numeric_limits<double>::infinity()), "-inf");
  for (double x : {std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
                   std::numeric_limits<double>::min(), std::numeric_limits<double>::denorm_min(),
                   std::numeric_limits<double>::epsilon(), 5e-324, 1.7976931348623157e308}) {
    expectShortestRoundTrip(x);
  }
  std::string text = "x=";
  appendNumber(text, 0.5);
  EXPECT_EQ(text, "x=0.5");
}

TEST(Csv, FormatNumberRoundTripsRandomDoubles) {
  std::mt19937_64 rng(20240611);
  // Random bit patterns cover every exponent; uniform values cover ordinary magnitudes.
  std::uniform_real_distribution<double> uniform(-1e3, 1e3);
  int checked = 0;
  while (checked < 10000) {
    double x;
    if (checked % 2 == 0) {
      const std::uint64_t bits = rng();
      std::memcpy(&x, &bits, sizeof x);
      if (!std::isfinite(x)) continue;
    } else {
      x = uniform(rng);
    }
    expectShortestRoundTrip(x);
    ++checked;
  }
}

TEST(Csv, WritesHeaderAndRows) {
  std::ostringstream out;
  CsvWriter csv(out);
  csv.header({"mid.x", "mid.y"});
  const double row0[] = {1.0, 2.0};
  csv.row(0.0, row0, 2);
  csv.row(0.001, std::vector<double>{0.5, -0.0});
  csv.row(0.002, std::vector<double>{std::nan(""), -std::numeric_limits<double>::infinity()});
  EXPECT_EQ(out.str(), "t,mid.x,mid.y\n0,1,2\n0.001,0.5,-0\n0.002,nan,-inf\n");
  EXPECT_EQ(csv.rows(), 3u);
}

TEST(Csv, QuotesHeaderFieldsThatNeedIt) {
  std::ostringstream out;
  CsvWriter csv(out);
  csv.header({"a,b", "say \"hi\"", "plain"});
  EXPECT_EQ(out.str(), "t,\"a,b\",\"say \"\"hi\"\"\",plain\n");
}

TEST(Csv, RejectsMisuse) {
  std::ostringstream out;
  CsvWriter csv(out);
  csv.header({"a", "b"});
  EXPECT_THROW(csv.header({"a"}), std::logic_error);
  const double one[] = {1.0};
  EXPECT_THROW(csv.row(0.0, one, 1), std::invalid_argument);
  EXPECT_EQ(out.str(), "t,a,b\n");
  // Without a header any number of columns is accepted, and a header can no longer come.
  std::ostringstream bare;
  CsvWriter rows_only(bare);
  rows_only.row(1.0, one, 1);
  EXPECT_THROW(rows_only.header({"a"}), std::logic_error);
  EXPECT_EQ(bare.str(), "1,1\n");
}

TEST(Csv, FailedStreamThrows) {
  std::ostream broken(nullptr);
  CsvWriter csv(broken);
  EXPECT_THROW(csv.header({"a"}), std::runtime_error);
}

// The file's content as another reader sees it while the writer's stream is still open (as
// after a crash, nothing is closed).
std::string fileContent(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(Csv, TheFirstRowReachesTheFileAtOnceAndTheRestByFlushOrTheDestructor) {
  // Reference: csv.h, the header and the first row are flushed at once, later rows at the
  // latest by flush() or when the writer goes.
  const std::string path = ::testing::TempDir() + "flexmbd_csv_flush_test.csv";
  std::ofstream file(path);
  {
    CsvWriter csv(file);
    csv.header({"x"});
    const double x = 0.25, y = 0.5, z = 0.75;
    csv.row(0.5, &x, 1);
    EXPECT_EQ(fileContent(path), "t,x\n0.5,0.25\n");
    csv.row(1.0, &y, 1);
    csv.flush();
    EXPECT_EQ(fileContent(path), "t,x\n0.5,0.25\n1,0.5\n");
    csv.row(1.5, &z, 1);
  }
  EXPECT_EQ(fileContent(path), "t,x\n0.5,0.25\n1,0.5\n1.5,0.75\n");
  std::remove(path.c_str());
}

TEST(Csv, ReadsBackWhatTheWriterWrote) {
  std::ostringstream out;
  CsvWriter csv(out);
  csv.header({"tip.x", "odd,name"});
  const double a[2] = {0.1, -1e-300}, b[2] = {NAN, 3};
  csv.row(0, a, 2);
  csv.row(0.5, b, 2);
  std::vector<std::string> columns;
  std::vector<double> t;
  std::vector<std::vector<double>> rows;
  std::string problem;
  ASSERT_TRUE(readCsv(out.str(), columns, t, rows, problem)) << problem;
  EXPECT_EQ(columns, (std::vector<std::string>{"tip.x", "odd,name"}));
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[1], 0.5);
  EXPECT_EQ(rows[0][0], 0.1);  // exact: shortest round-trip text
  EXPECT_EQ(rows[0][1], -1e-300);
  EXPECT_TRUE(std::isnan(rows[1][0]));
}

TEST(Csv, ReaderNamesTheBadLine) {
  std::vector<std::string> columns;
  std::vector<double> t;
  std::vector<std::vector<double>> rows;
  std::string problem;
  EXPECT_FALSE(readCsv("x,y\n1,2\n", columns, t, rows, problem));
  EXPECT_NE(problem.find("line 1"), std::string::npos) << problem;
  EXPECT_FALSE(readCsv("t,y\n0,2\n1,abc\n", columns, t, rows, problem));
  EXPECT_NE(problem.find("line 3"), std::string::npos) << problem;
  EXPECT_FALSE(readCsv("t,y\n0,2\n1\n", columns, t, rows, problem));
  EXPECT_NE(problem.find("line 3: 1 fields"), std::string::npos) << problem;
  EXPECT_FALSE(readCsv("t,y\n1,2\n0.5,2\n", columns, t, rows, problem));
  EXPECT_NE(problem.find("does not increase"), std::string::npos) << problem;
  EXPECT_FALSE(readCsv("", columns, t, rows, problem));
  EXPECT_TRUE(readCsv("t,y\r\n0,2\r\n\r\n1,3", columns, t, rows, problem)) << problem;
  EXPECT_EQ(rows.size(), 2u);
}

}  // namespace
}  // namespace flexmbd::io
