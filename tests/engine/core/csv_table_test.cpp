#include "mcb/core/csv_table.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mcb {
namespace {

TEST(CsvTable, ReadsColumnsByHeaderName) {
  auto t = CsvTable::Parse(",time,range\n0,0.1,1.5\n1,0.2,1.25\n", "log.csv");
  ASSERT_TRUE(t.ok()) << Describe(t.error());
  EXPECT_EQ(t->rows(), 2u);
  auto range = t->Column("range");
  ASSERT_TRUE(range.ok());
  EXPECT_EQ((*range)[1], 1.25);
  EXPECT_EQ(t->LineOf(1), 3u);
}

TEST(CsvTable, NonNumberNamesFileLineColumnAndValue) {
  auto t = CsvTable::Parse("time,range\n0.1,1.5\n0.2,abc\n", "log.csv");
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(Describe(t.error()), "log.csv:3: column 'range' is not a number: \"abc\"");
}

TEST(CsvTable, WrongFieldCountIsAnErrorNotACrash) {
  auto t = CsvTable::Parse("a,b,c\n1,2,3\n1,2\n", "x.csv");
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().where, "x.csv:3");
  EXPECT_NE(t.error().message.find("expected 3 fields"), std::string::npos);
}

TEST(CsvTable, MissingColumnListsTheHeader) {
  auto t = CsvTable::Parse("time,sonar1\n0.1,1\n", "x.csv");
  ASSERT_TRUE(t.ok());
  auto c = t->Column("range");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("missing column 'range'"), std::string::npos);
  EXPECT_NE(c.error().message.find("'sonar1'"), std::string::npos);
}

TEST(CsvTable, EmptyCellsAreNaNOnlyWhereAllowed) {
  auto t = CsvTable::Parse("id,x\n1,\n2,3\n", "b.csv");
  ASSERT_TRUE(t.ok());
  EXPECT_FALSE(t->Column("x").ok());
  EXPECT_EQ(t->Column("x").error().where, "b.csv:2");
  auto x = t->Column("x", /*allow_empty=*/true);
  ASSERT_TRUE(x.ok());
  EXPECT_TRUE(std::isnan((*x)[0]));
}

TEST(CsvTable, RejectsEmptyFilesAndNonFiniteValues) {
  EXPECT_FALSE(CsvTable::Parse("", "e.csv").ok());
  EXPECT_FALSE(CsvTable::Parse("a\n", "e.csv").ok());
  auto t = CsvTable::Parse("a\ninf\n", "e.csv");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message.find("not finite"), std::string::npos);
}

TEST(CsvTable, MissingFileIsAnError) {
  auto t = CsvTable::Read("/nonexistent/log.csv", "log.csv");
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message.find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace mcb
