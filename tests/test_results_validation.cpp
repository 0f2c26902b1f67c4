// Validation statistics (results/validation.hpp) against hand-computed values.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/math.hpp"
#include "results/validation.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;

ValidationRun Run(double iae, Outcome o = Outcome::kOk) {
  ValidationRun r;
  r.outcome = o;
  r.metrics.iae = iae;
  r.metrics.effort = 2.0 * iae;
  r.window_end = 8.0;
  return r;
}

// Sample:   0    1    2    3          4          5
// paper:    1    2    3    4          diverged   diverged
// set:      0.5  2    5    fell_over  1          diverged
// set vs paper: win, tie, loss, loss (set fails), win (paper fails), both fail (left out).
const std::vector<ValidationRun> kPaper = {
    Run(1), Run(2), Run(3), Run(4), Run(9, Outcome::kDiverged), Run(9, Outcome::kDiverged)};
const std::vector<ValidationRun> kSet = {
    Run(0.5), Run(2), Run(5), Run(9, Outcome::kFellOver), Run(1), Run(9, Outcome::kDiverged)};

TEST(ResultsValidation, StatisticsOverSuccessfulSamples) {
  const SetSummary s = SummariseSet(kSet, kPaper, {"iae", "arrival_time"});
  EXPECT_EQ(s.samples, 6);
  EXPECT_EQ(s.ok, 4);
  ASSERT_EQ(s.failures.size(), 2u);  // enum order
  EXPECT_EQ(s.failures[0], (std::pair<std::string, long>{"diverged", 1}));
  EXPECT_EQ(s.failures[1], (std::pair<std::string, long>{"fell_over", 1}));
  EXPECT_EQ(s.failures_where_paper_succeeds, 1);
  // iae over ok samples: sorted 0.5 1 2 5.
  const MetricSummary& m = s.metrics[0];
  EXPECT_EQ(m.n, 4);
  EXPECT_DOUBLE_EQ(m.mean, 2.125);
  EXPECT_DOUBLE_EQ(m.p50, 1.5);   // h = 1.5
  EXPECT_DOUBLE_EQ(m.p90, 4.1);   // h = 2.7: 2 + 0.7 * 3
  EXPECT_DOUBLE_EQ(m.p99, 4.91);  // h = 2.97
  EXPECT_EQ(m.max, 5.0);
  // arrival_time never came: it counts as the window end, 8 s.
  EXPECT_EQ(s.metrics[1].p50, 8.0);
  // Wins: samples 0 and 4 of the 5 where at least one succeeds.
  ASSERT_EQ(s.win_rates.size(), 2u);
  EXPECT_EQ(s.win_rates[0].wins, 2);
  EXPECT_EQ(s.win_rates[0].n, 5);
  const Interval ci = WilsonInterval(2, 5);
  EXPECT_EQ(s.win_rates[0].ci95.low, ci.low);
  EXPECT_NEAR(ci.low, 0.1176, 1e-4);  // Wilson 2/5: [0.1176, 0.7693]
  EXPECT_NEAR(ci.high, 0.7693, 1e-4);
  // arrival_time ties everywhere: only the paper-fails sample is a win.
  EXPECT_EQ(s.win_rates[1].wins, 1);
}

TEST(ResultsValidation, MetricsOneSideLacksHaveNoWinRate) {
  std::vector<ValidationRun> with = kSet;
  for (ValidationRun& r : with) r.metrics.observer_ise = 1.0;
  const SetSummary s = SummariseSet(with, kPaper, {"iae", "observer_ise"});
  ASSERT_EQ(s.win_rates.size(), 1u);
  EXPECT_EQ(s.win_rates[0].metric, "iae");
  EXPECT_EQ(s.metrics[1].n, 4);  // its own statistics are there
  const SetSummary p = SummariseSet(kPaper, {}, {"iae", "observer_ise"});
  EXPECT_EQ(p.metrics[1].n, 0);
}

TEST(ResultsValidation, PaperSetHasNoPairedStatistics) {
  const SetSummary p = SummariseSet(kPaper, {}, {"iae"});
  EXPECT_EQ(p.ok, 4);
  EXPECT_DOUBLE_EQ(p.metrics[0].p90, 3.7);  // 1 2 3 4: h = 2.7
  EXPECT_TRUE(p.win_rates.empty());
  EXPECT_THROW((void)SummariseSet(kSet, std::vector<ValidationRun>(2), {"iae"}), InputError);
}

TEST(ResultsValidation, JsonCsvAndReport) {
  ValidationData d;
  d.ensemble_file = "e.json";
  d.seed = 4;
  d.first = 10;
  d.samples = 6;
  ValidationSet paper;
  paper.id = paper.label = "paper";
  paper.config = PaperPreset(PaperController::kSpnftsm);  // no observer
  ValidationSet set = paper;
  set.id = "set1";
  set.label = "set1 (g.json)";
  set.file = "g.json";
  set.paper_index = 0;
  set.train_first = 0;
  set.train_samples = 10;
  d.sets = {paper, set};
  for (std::size_t k = 0; k < kSet.size(); ++k) {
    d.runs.push_back({kPaper[k], kSet[k]});
    d.drawn.push_back(Json{{"x0.0", 0.01 * static_cast<double>(k)}, {"noise.seed", k}});
  }
  const Json j = ValidationJson(d);
  const Json& s1 = j["sets"][1];
  EXPECT_EQ(s1["paper"], "paper");
  EXPECT_EQ(s1["train"]["samples"], 10);
  EXPECT_EQ(s1["failures"]["fell_over"], 1);
  EXPECT_EQ(s1["failures_where_paper_succeeds"], 1);
  EXPECT_DOUBLE_EQ(s1["metrics"]["iae"]["p90_ratio_vs_paper"].get<double>(), 4.1 / 3.7);
  EXPECT_EQ(s1["win_rate"]["iae"]["wins"], 2);
  EXPECT_FALSE(s1["metrics"].contains("observer_ise"));
  EXPECT_FALSE(j["sets"][0].contains("failures_where_paper_succeeds"));

  const std::string csv = ValidationSamplesCsv(d);
  EXPECT_THAT(csv, HasSubstr("sample,set,outcome,ise,iae,itae,ise_given,iae_given,effort,u_max,"
                             "tv_u,arrival_time,x0.0,noise.seed\n"));
  EXPECT_THAT(csv, HasSubstr("\n10,paper,ok,0,1,0,0,0,2,0,0,,0,0\n"));
  EXPECT_THAT(csv, HasSubstr("\n13,set1 (g.json),fell_over,,,,,,,,,,0.029999999999999999,3\n"));

  const std::string md = ValidationReportMarkdown(j);
  EXPECT_EQ(md.find("## Verdict"), md.find("## "));  // the verdict comes first
  EXPECT_THAT(md, HasSubstr("| set1 (g.json) | paper | 40.0% [11.8%, 76.9%] (2/5) | "
                            "inconclusive | 1.108x | 1.108x | n/a | 1 |"));
  EXPECT_THAT(md, HasSubstr("Tuned on samples 0..9."));
}

TEST(ResultsValidation, TrainRangeAnnotation) {
  ValidationSet s;
  ReadTrainRange(Json{{"ensemble", {{"train", {{"first", 5}, {"samples", 20}}}}}}, "g.json", s);
  EXPECT_EQ(*s.train_first, 5);
  EXPECT_EQ(*s.train_samples, 20);
  ValidationSet none;
  ReadTrainRange(Json{{"metrics", 1}}, "g.json", none);
  EXPECT_FALSE(none.train_first.has_value());
  try {
    ReadTrainRange(Json{{"ensemble", {{"train", {{"first", 5}, {"samples", 0}}}}}}, "g.json", s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("g.json: tuning.ensemble.train.samples = 0 violates samples >= 1"));
  }
}

}  // namespace
}  // namespace smctune
