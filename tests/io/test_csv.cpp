#include <gtest/gtest.h>

#include "core/error.h"
#include "io/csv.h"
#include "test_utils.h"

namespace hvio {
namespace {

// Writes text to a file and returns its first data row.
CsvRow firstRow(const test::TempDir& tmp, const std::string& text) {
  test::writeText(tmp / "a.csv", text);
  CsvReader reader(tmp / "a.csv");
  CsvRow row;
  EXPECT_TRUE(reader.next(&row));
  return row;
}

TEST(Csv, SkipsHeaderAndBlankLinesAndTrims) {
  test::TempDir tmp;
  test::writeText(tmp / "a.csv", "#timestamp [ns], x [m]\r\n\r\n 10 , 1.5\r\n20,2\n");
  CsvReader reader(tmp / "a.csv");
  CsvRow row;
  ASSERT_TRUE(reader.next(&row));
  EXPECT_EQ(row.line(), 3);
  EXPECT_EQ(row.integer(0, "timestamp"), 10);
  EXPECT_DOUBLE_EQ(row.number(1, "x"), 1.5);
  ASSERT_TRUE(reader.next(&row));
  EXPECT_EQ(row.line(), 4);
  EXPECT_FALSE(reader.next(&row));
}

TEST(Csv, NonNumberNamesFileLineAndColumn) {
  test::TempDir tmp;
  const CsvRow row = firstRow(tmp, "#h\n10,abc\n");
  {
    const InputError e = test::expectInputError([&] { row.number(1, "x"); });
    EXPECT_EQ(std::string(e.what()),
              tmp / "a.csv" + ":2: field 'column 2 (x)': 'abc' is not a finite number");
  }
  EXPECT_THROW(row.integer(1, "x"), InputError);
  EXPECT_THROW(row.number(5, "missing"), InputError);
}

TEST(Csv, RejectsNonFiniteAndTrailingGarbage) {
  test::TempDir tmp;
  const CsvRow row = firstRow(tmp, "inf,1.0x,,12a\n");
  EXPECT_THROW(row.number(0, "a"), InputError);
  EXPECT_THROW(row.number(1, "b"), InputError);
  EXPECT_THROW(row.number(2, "c"), InputError);
  EXPECT_THROW(row.integer(3, "d"), InputError);
}

TEST(Csv, WrongColumnCountNamesTheLine) {
  test::TempDir tmp;
  test::writeText(tmp / "a.csv", "1,2,3\n4,5\n");
  CsvReader reader(tmp / "a.csv");
  CsvRow row;
  ASSERT_TRUE(reader.next(&row));
  row.expectColumns({"a", "b", "c"});
  ASSERT_TRUE(reader.next(&row));
  {
    const InputError e = test::expectInputError([&] { row.expectColumns({"a", "b", "c"}); });
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("expected 3 columns"), std::string::npos);
  }
}

TEST(Csv, TimedRowsMustIncrease) {
  test::TempDir tmp;
  test::writeText(tmp / "a.csv", "10,1\n20,1\n20,1\n");
  int rows = 0;
  {
    const InputError e = test::expectInputError(
        [&] { forEachTimedRow(tmp / "a.csv", [&](const CsvRow&, int64_t) { ++rows; }); });
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(rows, 2);
  }
}

TEST(Csv, RepeatedTimesKeepTheFirstRowAndRejectDecreasingOnes) {
  RepeatedTimes times("gt.tum");
  EXPECT_TRUE(times.keep(1, 10));
  EXPECT_FALSE(times.keep(2, 10));
  EXPECT_FALSE(times.keep(3, 10));
  EXPECT_TRUE(times.keep(4, 20));
  EXPECT_EQ(times.repeated(), 2);
  const InputError e = test::expectInputError([&] { times.keep(5, 19); });
  EXPECT_EQ(e.file(), "gt.tum");
  EXPECT_EQ(e.line(), 5);
  EXPECT_EQ(e.field(), "column 1 (timestamp)");
  EXPECT_NE(std::string(e.what()).find("decreases (previous row: 20)"), std::string::npos);
}

TEST(Csv, MissingFileIsAnError) {
  EXPECT_THROW(CsvReader("/nonexistent/hvio/file.csv"), InputError);
}

TEST(Csv, WhitespaceDelimited) {
  test::TempDir tmp;
  test::writeText(tmp / "a.txt", "# t x\n1.5   2\t3\n");
  CsvReader reader(tmp / "a.txt", ' ');
  CsvRow row;
  ASSERT_TRUE(reader.next(&row));
  EXPECT_EQ(row.size(), 3u);
  EXPECT_DOUBLE_EQ(row.number(2, "z"), 3.0);
}

}  // namespace
}  // namespace hvio
