// The CSV reader of the command line (RFC 4180 syntax, numeric columns by name).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "core/error.h"
#include "core/csv_records.h"
#include "tools/eyecatch/csv_table.h"

namespace eyecatch::tools {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Texts(const CsvRecord& r) {
  std::vector<std::string> t;
  for (const auto& c : r.cells) t.push_back(c.text);
  return t;
}

// The InputError's where() for bad CSV text, or "no error".
std::string ErrorWhere(const std::string& text) {
  try {
    ParseCsv(text, "f.csv");
  } catch (const InputError& e) {
    return e.where();
  }
  return "no error";
}

TEST(ParseCsv, QuotedCellsHoldCommasDoubledQuotesAndLineBreaks) {
  const auto r = ParseCsv("a,\"b, c\",\"say \"\"hi\"\"\"\r\n\"two\nlines\",,\"\"\n", "f.csv");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(Texts(r[0]), (std::vector<std::string>{"a", "b, c", "say \"hi\""}));
  EXPECT_EQ(Texts(r[1]), (std::vector<std::string>{"two\nlines", "", ""}));
  EXPECT_TRUE(r[1].cells[0].quoted);
  EXPECT_FALSE(r[1].cells[1].quoted);
  EXPECT_TRUE(r[1].cells[2].quoted);
  // Where cells start and records end, counted in the file's lines.
  EXPECT_EQ(r[0].cells[2].column, 10);
  EXPECT_EQ(r[1].cells[0].line, 2);
  EXPECT_EQ(r[1].end_line, 3);
  EXPECT_EQ(r[1].end_column, 11);
}

TEST(ParseCsv, TrimsBlanksAndSkipsBlankLinesButKeepsQuotedBlanks) {
  const auto r = ParseCsv("\n  x , \" y \" ,z\n\n 1,2,3", "f.csv");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(Texts(r[0]), (std::vector<std::string>{"x", " y ", "z"}));
  EXPECT_EQ(r[0].cells[0].line, 2);
  EXPECT_EQ(r[0].cells[1].column, 7);  // the opening quote
  EXPECT_EQ(Texts(r[1]), (std::vector<std::string>{"1", "2", "3"}));
  EXPECT_EQ(r[1].end_column, 7);  // no final line break
  EXPECT_TRUE(ParseCsv("", "f.csv").empty());
}

TEST(ParseCsv, NamesWhereAQuoteGoesWrong) {
  EXPECT_EQ(ErrorWhere("a,b\n1,\"open\n2,3\n"), "f.csv:2:3");  // never closed: the opening quote
  EXPECT_EQ(ErrorWhere("a,b\n\"x\"y,1\n"), "f.csv:2:4");       // after the closing quote
  EXPECT_EQ(ErrorWhere("a,\"b\" ,c\n"), "no error");
}

class CsvFile : public ::testing::Test {
 protected:
  void SetUp() override { path_ = fs::temp_directory_path() / ("eyecatch_csv_" + std::to_string(::getpid()) + ".csv"); }
  void TearDown() override { fs::remove(path_); }
  std::string Write(const std::string& text) {
    std::ofstream(path_, std::ios::binary) << text;
    return path_.string();
  }
  fs::path path_;
};

TEST_F(CsvFile, ReadsNumericColumnsByNameAroundQuotedText) {
  const std::string p = Write(
      "\"t_s\",note,\"speed, m/s\"\n"
      "0,\"start, \"\"slow\"\"\",\"1.5\"\n"
      "0.01,\"two\nlines\",2.5\n"
      "0.02,,\n"
      "0.03,x,-3e-1\r\n");
  const CsvColumns c = ReadCsvColumns(p, {"t_s", "speed, m/s"});
  ASSERT_EQ(c.values[0].size(), 3u);  // the row without a speed is skipped
  EXPECT_EQ(c.values[0], (std::vector<double>{0, 0.01, 0.03}));
  EXPECT_EQ(c.values[1], (std::vector<double>{1.5, 2.5, -0.3}));
  EXPECT_EQ(c.lines, (std::vector<int>{2, 3, 6}));
  EXPECT_EQ(c.positions[1][0], 21);
}

TEST_F(CsvFile, BadCellsNameFileLineColumnAndKey) {
  auto where = [&](const std::string& text, const std::vector<std::string>& names) -> std::string {
    const std::string p = Write(text);
    try {
      ReadCsvColumns(p, names);
    } catch (const InputError& e) {
      return e.where().substr(p.size()) + " " + e.key();
    }
    return "no error";
  };
  EXPECT_EQ(where("t_s,v\n0,\"fast\"\n", {"t_s", "v"}), ":2:3 v");
  EXPECT_EQ(where("t_s,v\n0,\"1,5\"\n", {"v"}), ":2:3 v");  // a decimal comma is not a number here
  EXPECT_EQ(where("t_s,v\n\"0\n\",1\n0.1\n", {"v"}), ":4:4 v");
  EXPECT_EQ(where("t_s,v\n0,1\n", {"w"}), ":1:1 w");
  EXPECT_EQ(where("\n\n", {"t_s"}), " ");  // empty: the path alone
}

}  // namespace
}  // namespace eyecatch::tools
