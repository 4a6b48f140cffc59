// core/io/matrix_market_io.cpp: Matrix Market coordinate files and CalculiX's .sti/.mas, on
// small inline texts (the format: https://math.nist.gov/MatrixMarket/formats.html).
#include <gtest/gtest.h>

#include <string>

#include "io/matrix_market_io.h"

namespace flexmbd::io {
namespace {

// "line 4: ..." is among the issues.
bool hasIssue(const std::vector<spec::Issue>& issues, const std::string& path,
              const std::string& part) {
  for (const auto& i : issues)
    if (i.path == path && i.message.find(part) != std::string::npos) return true;
  return false;
}

TEST(MatrixMarketIo, SymmetricFileGivesTheLowerTriangleFromZero) {
  CoordinateMatrix m;
  const auto issues = parseMatrixMarket(
      "%%MatrixMarket matrix coordinate real symmetric\n% a comment\n\n3 3 4\n1 1 2.5\n"
      "2 1 -1\n3 3 4e2\n3 2 1E-3\n",
      m);
  ASSERT_TRUE(issues.empty()) << issues[0].path << ": " << issues[0].message;
  EXPECT_TRUE(m.symmetric);
  EXPECT_EQ(m.rows, 3);
  ASSERT_EQ(m.value.size(), 4u);
  EXPECT_EQ(m.row[1], 1);
  EXPECT_EQ(m.column[1], 0);
  EXPECT_DOUBLE_EQ(m.value[1], -1.0);
  EXPECT_DOUBLE_EQ(m.value[2], 400.0);
}

TEST(MatrixMarketIo, GeneralIntegerFileWithCrLf) {
  CoordinateMatrix m;
  const auto issues =
      parseMatrixMarket("%%MatrixMarket matrix coordinate integer general\r\n2 2 2\r\n1 2 3\r\n2 1 3\r\n", m);
  ASSERT_TRUE(issues.empty()) << issues[0].message;
  EXPECT_FALSE(m.symmetric);
  EXPECT_DOUBLE_EQ(m.value[0], 3.0);
}

TEST(MatrixMarketIo, BadInputIsReportedWithItsLine) {
  CoordinateMatrix m;
  EXPECT_TRUE(hasIssue(parseMatrixMarket("", m), "", "empty"));
  EXPECT_TRUE(hasIssue(parseMatrixMarket("3 3 1\n1 1 1\n", m), "line 1", "%%MatrixMarket"));
  EXPECT_TRUE(hasIssue(parseMatrixMarket("%%MatrixMarket matrix array real general\n", m),
                       "line 1", "coordinate"));
  EXPECT_TRUE(hasIssue(parseMatrixMarket("%%MatrixMarket matrix coordinate complex general\n", m),
                       "line 1", "real"));
  EXPECT_TRUE(hasIssue(
      parseMatrixMarket("%%MatrixMarket matrix coordinate real skew-symmetric\n", m), "line 1",
      "general or symmetric"));
  EXPECT_TRUE(hasIssue(parseMatrixMarket("%%MatrixMarket matrix coordinate real general\n% x\n", m),
                       "", "size line"));
  EXPECT_TRUE(hasIssue(parseMatrixMarket("%%MatrixMarket matrix coordinate real general\n2 x 1\n", m),
                       "line 2", "size line"));
  EXPECT_TRUE(hasIssue(
      parseMatrixMarket("%%MatrixMarket matrix coordinate real general\n3000000000 3 1\n", m),
      "line 2", "at most 1e9"));
  const std::string head = "%%MatrixMarket matrix coordinate real symmetric\n% c\n3 3 3\n";
  // Index out of range, a value that is not a number, a row that is short, the upper triangle.
  const auto issues = parseMatrixMarket(head + "1 4 1\n2 2 abc\n3 3\n1 2 5\n", m);
  EXPECT_TRUE(hasIssue(issues, "line 4", "outside the 3 x 3"));
  EXPECT_TRUE(hasIssue(issues, "line 5", "\"abc\" is not a finite number"));
  EXPECT_TRUE(hasIssue(issues, "line 6", "row column value"));
  EXPECT_TRUE(hasIssue(issues, "line 7", "more entries"));
  EXPECT_TRUE(hasIssue(parseMatrixMarket(head + "1 1 1\n1 2 5\n", m), "line 5", "above the diagonal"));
  EXPECT_TRUE(hasIssue(parseMatrixMarket(head + "1 1 1\n", m), "", "fewer than the 3"));
  EXPECT_TRUE(hasIssue(parseMatrixMarket(head + "1 1 inf\n", m), "line 4", "finite"));
}

TEST(MatrixMarketIo, CalculixMatrixIsTheUpperTriangle) {
  CoordinateMatrix m;
  // As `*FREQUENCY, SOLVER=MATRIXSTORAGE` writes it (ccx 2.20): "row column value", from 1.
  auto issues = parseCalculixMatrix("1 1  6.7496153846154e+09\n1 2  2.0566239316239e+08\n"
                                    "2 2  1.5149615384615e+10\n", 2, m);
  ASSERT_TRUE(issues.empty()) << issues[0].message;
  EXPECT_TRUE(m.symmetric);
  EXPECT_EQ(m.column[1], 1);
  EXPECT_DOUBLE_EQ(m.value[2], 1.5149615384615e+10);
  EXPECT_TRUE(hasIssue(parseCalculixMatrix("1 1 1\n2 1 1\n", 2, m), "line 2", "below the diagonal"));
  EXPECT_TRUE(hasIssue(parseCalculixMatrix("1 1 1\n1 3 1\n", 2, m), "line 2", "outside"));
  EXPECT_TRUE(hasIssue(parseCalculixMatrix("\n", 2, m), "", "no entries"));
}

}  // namespace
}  // namespace flexmbd::io
