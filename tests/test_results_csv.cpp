// The one CSV writer and reader (results/csv.hpp): RFC 4180 quoting round-trips any text, the
// files smctune writes read back through the same reader, and malformed quoting names the line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/math.hpp"
#include "results/compare_history.hpp"
#include "results/csv.hpp"
#include "temp_dir.hpp"
#include "tuner/tune_report.hpp"

namespace smctune {
namespace {

std::vector<std::vector<std::string>> ReadAll(const std::string& text) {
  CsvReader r(text, "t.csv");
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> f;
  while (r.Next(&f)) rows.push_back(f);
  return rows;
}

std::string ErrorOf(const std::string& text) {
  try {
    ReadAll(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Csv, FieldsAreQuotedOnlyWhenTheyMustBe) {
  EXPECT_EQ(CsvField("pendulum"), "pendulum");
  EXPECT_EQ(CsvField(""), "");
  EXPECT_EQ(CsvField("pend,ulum"), "\"pend,ulum\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("a\nb"), "\"a\nb\"");
  EXPECT_EQ(CsvField("a\rb"), "\"a\rb\"");
  std::string out;
  AppendCsvRecord(&out, {"1", "pend,ulum", "", "x\"y"});
  EXPECT_EQ(out, "1,\"pend,ulum\",,\"x\"\"y\"\n");
}

TEST(Csv, AnyTextRoundTrips) {
  const std::vector<std::vector<std::string>> rows = {
      {"start", "pend,ulum.iae", "say \"hi\"", "two\nlines", "crlf\r\nend", ""},
      {"", ",", "\"", "\"\"", "a,\"b\",c", " spaced "},
      {"only"}};
  std::string text;
  for (const auto& r : rows) AppendCsvRecord(&text, r);
  EXPECT_EQ(ReadAll(text), rows);
  // CRLF line ends and blank lines between records are read too.
  EXPECT_EQ(ReadAll("a,b\r\n\r\n\"c,d\",e\r\n"),
            (std::vector<std::vector<std::string>>{{"a", "b"}, {"c,d", "e"}}));
  EXPECT_EQ(ReadAll("a,b"), (std::vector<std::vector<std::string>>{{"a", "b"}}));
}

TEST(Csv, MalformedQuotingNamesTheLine) {
  EXPECT_EQ(ErrorOf("a,b\n\"open,c\nd\n"), "t.csv line 2: field 1 opens a quote that never closes");
  EXPECT_EQ(ErrorOf("a,b\nx,ab\"c\n"), "t.csv line 2: a double quote inside unquoted field 2");
  EXPECT_EQ(ErrorOf("a\n\"q\"x,b\n"), "t.csv line 2: text after the closing quote of field 1");
  // The line counts the breaks inside quoted fields.
  EXPECT_EQ(ErrorOf("\"a\nb\",c\nd\"\n"), "t.csv line 3: a double quote inside unquoted field 1");
}

// history.csv with a scenario named "pend,ulum" and a failure text with a comma and quotes
// reads back through compare's reader with every column in place.
TEST(Csv, HistoryWithCommasInNamesReadsBack) {
  StudyStore::History h;
  h.parameters = {"k3"};
  h.extras = {"pend,ulum.iae", "pend,ulum.effort"};
  HistoryRow ok;
  ok.values = {80.0};
  ok.eval.ok = true;
  ok.eval.cost = 0.25;
  ok.eval.extras = {0.5, 12.0};
  HistoryRow bad = ok;
  bad.index = 1;
  bad.eval.ok = false;
  bad.eval.failure = "exception: bad \"x\", y\nz";
  h.rows = {ok, bad};
  const test_util::TempDir tmp("smctune_csv_");
  const std::filesystem::path p = tmp / "history.csv";
  std::ofstream(p) << HistoryCsv(h);
  const TuneHistory back = ReadTuneHistory(p.string(), {"pend,ulum.iae", "pend,ulum.effort"});
  ASSERT_EQ(back.rows.size(), 2u);
  EXPECT_EQ(back.rows[0].cost, 0.25);
  EXPECT_TRUE(back.rows[0].ok);
  EXPECT_EQ(back.rows[0].extra, (std::vector<double>{0.5, 12.0}));
  EXPECT_FALSE(back.rows[1].ok);
  EXPECT_EQ(back.rows[1].index, 1);
}

}  // namespace
}  // namespace smctune
