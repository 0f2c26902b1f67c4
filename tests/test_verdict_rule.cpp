// The one verdict rule (results/verdict_rule.hpp) on its own, on validate's set entries
// (results/validation.hpp) and through validate's JSON and report: a set whose IAE win rate wins
// but whose p90 IAE or effort is far above the paper's is never called better.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/math.hpp"
#include "objectives/aggregate.hpp"
#include "results/validation.hpp"
#include "results/verdict_rule.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// A validation.json set entry: IAE win rate wins/n, p90 ratios of iae and effort, its p90 u_max.
Json Entry(long wins, long n, double iae_ratio, double effort_ratio, double u_max_p90 = 10.0,
           const std::vector<std::string>& constraints = {}) {
  const Interval ci = WilsonInterval(wins, n);
  Json e;
  e["paper"] = "paper";
  e["constraints"] = constraints;
  e["win_rate"]["iae"] = {{"wins", wins},
                          {"n", n},
                          {"rate", static_cast<double>(wins) / n},
                          {"ci95", Json::array({ci.low, ci.high})}};
  e["metrics"]["iae"] = {{"p90", 2.0 * iae_ratio}, {"p90_ratio_vs_paper", iae_ratio}};
  e["metrics"]["effort"] = {{"p90", 3.0 * effort_ratio}, {"p90_ratio_vs_paper", effort_ratio}};
  e["metrics"]["u_max"] = {{"p90", u_max_p90}, {"p90_ratio_vs_paper", u_max_p90 / 20.0}};
  return e;
}

// The main job's validate report: win rate 58.4% (584/1000, the interval above 50%) with p90
// IAE 18.73x and p90 effort 18.65x the paper's, no constraint recorded.
TEST(VerdictRule, MainJobCaseTradesInsteadOfWins) {
  const Json e = Entry(584, 1000, 18.73, 18.65);
  ASSERT_EQ(WinVerdict(e["win_rate"]["iae"]), "wins");  // the old verdict
  const Json v = ValidationVerdictJson(e, {});
  EXPECT_EQ(v["verdict"], "trades");
  EXPECT_EQ(v["text"],
            "trades: p90 iae 18.73x the paper's (limit 1x), p90 effort 18.65x the paper's (limit "
            "1x)");
  EXPECT_EQ(v["primary"], "iae win rate wins");
  ASSERT_EQ(v["limits"].size(), 2u);
  EXPECT_EQ(v["limits"][0]["constraint"], "iae<=1x");
  EXPECT_EQ(v["limits"][0]["source"], "default");
  EXPECT_EQ(v["limits"][1]["within"], false);
}

TEST(VerdictRule, BetterOnlyWhenEveryLimitHolds) {
  EXPECT_EQ(ValidationVerdictJson(Entry(900, 1000, 0.8, 0.95), {})["text"], "better");
  // Within the default's tolerance still holds; past it does not.
  EXPECT_EQ(ValidationVerdictJson(Entry(900, 1000, 0.8, 1.0009), {})["verdict"], "better");
  EXPECT_EQ(ValidationVerdictJson(Entry(900, 1000, 0.8, 1.002), {})["verdict"], "trades");
  // Only the effort limit exceeded: only it is named.
  EXPECT_EQ(ValidationVerdictJson(Entry(900, 1000, 0.8, 1.3), {})["text"],
            "trades: p90 effort 1.3x the paper's (limit 1x)");
}

TEST(VerdictRule, LosingOrInconclusiveWithALimitExceededIsWorse) {
  // Win rate 0/200 with p90 IAE 7.85x (the robust tune of the arm).
  EXPECT_EQ(ValidationVerdictJson(Entry(0, 200, 7.85, 1.0), {})["text"],
            "worse: p90 iae 7.85x the paper's (limit 1x)");
  EXPECT_EQ(ValidationVerdictJson(Entry(0, 200, 0.9, 0.9), {})["text"], "worse");
  EXPECT_EQ(ValidationVerdictJson(Entry(50, 100, 0.9, 0.9), {})["text"], "inconclusive");
  EXPECT_EQ(ValidationVerdictJson(Entry(50, 100, 1.2, 0.9), {})["verdict"], "worse");
  Json none = Entry(1, 1, 1, 1);
  none["win_rate"]["iae"]["n"] = 0;
  EXPECT_EQ(ValidationVerdictJson(none, {})["text"], "no data");
}

TEST(VerdictRule, TunedAndUserConstraintsReplaceTheDefaultOfTheirMetric) {
  // Tuned under effort@quantile:0.9<=20x: effort 18.65x is within it; iae keeps its default.
  const Json t = Entry(584, 1000, 18.73, 18.65, 10.0, {"effort@quantile:0.9<=20x"});
  const Json v = ValidationVerdictJson(t, {});
  EXPECT_EQ(v["text"], "trades: p90 iae 18.73x the paper's (limit 1x)");
  ASSERT_EQ(v["limits"].size(), 2u);
  EXPECT_EQ(v["limits"][0]["constraint"], "effort@quantile:0.9<=20x");
  EXPECT_EQ(v["limits"][0]["source"], "tuned");
  EXPECT_EQ(v["limits"][0]["within"], true);
  // The user allows iae 20x: better; an absolute user limit reads the p90 value itself.
  EXPECT_EQ(ValidationVerdictJson(t, {"iae<=20x"})["text"], "better");
  EXPECT_EQ(ValidationVerdictJson(t, {"iae<=20x", "u_max<=5"})["text"],
            "trades: p90 u_max 10 (limit 5)");
  // A >= limit is named with its sense.
  EXPECT_EQ(ValidationVerdictJson(t, {"iae<=20x", "u_max>=0.6x"})["text"],
            "trades: p90 u_max 0.5x the paper's (limit at least 0.6x)");
  // A bad constraint text is refused by its message.
  try {
    (void)ValidationVerdictJson(t, {"effort<=0x"});
    ADD_FAILURE() << "effort<=0x accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("--constraint \"effort<=0x\": limit must be a finite number > 0"));
  }
}

TEST(VerdictRule, ALimitWithoutAReadingIsListedNotExceeded) {
  Json e = Entry(900, 1000, 0.8, 0.8);
  e["metrics"]["effort"]["p90_ratio_vs_paper"] = nullptr;  // the paper's p90 is 0
  const Json v = ValidationVerdictJson(e, {});
  EXPECT_EQ(v["verdict"], "better");
  EXPECT_TRUE(v["limits"][1]["within"].is_null());
  EXPECT_TRUE(v["limits"][1]["reading"].is_null());
}

ValidationRun R(double iae) {
  ValidationRun r;
  r.metrics.Set(MetricId::kIae, iae);
  r.metrics.Set(MetricId::kEffort, 2.0 * iae);
  r.window_end = 8.0;
  return r;
}

// Through ValidationJson and report.md: nine of ten samples won, one 50x worse, so the IAE win
// rate wins while the p90 IAE and effort are 5.81x the paper's.
TEST(VerdictRule, ValidateReportNamesTheTrade) {
  ValidationData d;
  d.ensemble_file = "e.json";
  d.samples = 10;
  ValidationSet paper;
  paper.id = paper.label = "paper";
  paper.config = PaperPreset(PaperController::kSpnftsm);
  ValidationSet set = paper;
  set.id = "set1";
  set.label = "set1 (g.json)";
  set.file = "g.json";
  set.paper_index = 0;
  d.sets = {paper, set};
  for (int k = 0; k < 10; ++k) {
    d.runs.push_back({R(1.0), R(k == 9 ? 50.0 : 0.9)});
    d.drawn.push_back(Json::object());
  }
  const Json j = ValidationJson(d);
  const Json& s1 = j["sets"][1];
  ASSERT_EQ(WinVerdict(s1["win_rate"]["iae"]), "wins");
  EXPECT_NEAR(s1["metrics"]["iae"]["p90_ratio_vs_paper"].get<double>(), 5.81, 1e-12);
  EXPECT_EQ(s1["verdict"]["verdict"], "trades");
  const std::string md = ValidationReportMarkdown(j);
  EXPECT_THAT(md, HasSubstr("| **trades: p90 iae 5.81x the paper's (limit 1x), p90 effort 5.81x "
                            "the paper's (limit 1x)** | 5.81x | 5.81x |"));
  EXPECT_THAT(md, HasSubstr("- set1 (g.json): IAE win rate (wins); limits: iae<=1x (default), "
                            "effort<=1x (default)"));
  EXPECT_THAT(md, Not(HasSubstr("| wins |")));
  // With the user's limits the same runs are better.
  d.user_constraints = {"iae<=6x", "effort<=6x"};
  const Json j2 = ValidationJson(d);
  EXPECT_EQ(j2["sets"][1]["verdict"]["text"], "better");
  EXPECT_EQ(j2["user_constraints"], Json({"iae<=6x", "effort<=6x"}));
}

ValidationRun RI(double iae, double ise, Outcome o = Outcome::kOk) {
  ValidationRun r = R(iae);
  r.metrics.Set(MetricId::kIse, ise);
  r.outcome = o;
  return r;
}

// The objective's own win rate: per sample the set's CompositeCost against the weight sum.
TEST(VerdictRule, ObjectiveWinRateIsTheCostOfEachSampleAgainstThePapers) {
  // paper: iae 1, ise 1 everywhere. Samples: cost 0.5+1.5 = 2 (tie: not won), 0.5+1 = 1.5
  // (won), 1.2+1 = 2.2 (lost), set fails (lost), paper fails (won), both fail (left out), paper
  // ise 0 (cost not finite: left out).
  const std::vector<ValidationRun> paper = {RI(1, 1),
                                            RI(1, 1),
                                            RI(1, 1),
                                            RI(1, 1),
                                            RI(1, 1, Outcome::kDiverged),
                                            RI(1, 1, Outcome::kDiverged),
                                            RI(1, 0)};
  const std::vector<ValidationRun> set = {RI(0.5, 1.5), RI(0.5, 1),
                                          RI(1.2, 1),   RI(1, 1, Outcome::kFellOver),
                                          RI(1, 1),     RI(1, 1, Outcome::kDiverged),
                                          RI(0.1, 0.1)};
  const WinRate w = ObjectiveWinRate(set, paper, "iae=1,ise=1");
  EXPECT_EQ(w.wins, 2);
  EXPECT_EQ(w.n, 5);
  EXPECT_EQ(w.ci95.low, WilsonInterval(2, 5).low);
  // Weights count: iae=3,ise=1 makes sample 0 (1.5+1.5 = 3 < 4) a win.
  EXPECT_EQ(ObjectiveWinRate(set, paper, "iae=3,ise=1").wins, 3);
  try {
    (void)ObjectiveWinRate(set, paper, "iae=-1");
    ADD_FAILURE() << "a negative weight accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("iae=-1"));
  }
}

// A set tuned for ise is judged on its ise: its IAE win rate wins, its objective loses.
TEST(VerdictRule, ASetIsJudgedOnTheObjectiveItWasTunedFor) {
  ValidationData d;
  d.ensemble_file = "e.json";
  d.samples = 10;
  ValidationSet paper;
  paper.id = paper.label = "paper";
  paper.config = PaperPreset(PaperController::kSpnftsm);
  ValidationSet set = paper;
  set.id = "set1";
  set.label = "set1";
  set.file = "g.json";
  set.paper_index = 0;
  set.objective = "ise=1";
  d.sets = {paper, set};
  for (int k = 0; k < 10; ++k) {
    d.runs.push_back({RI(1.0, 1.0), RI(0.9, 1.5)});
    d.drawn.push_back(Json::object());
  }
  const Json j = ValidationJson(d);
  const Json& s1 = j["sets"][1];
  ASSERT_EQ(WinVerdict(s1["win_rate"]["iae"]), "wins");
  EXPECT_EQ(s1["objective_win_rate"]["objective"], "ise=1");
  EXPECT_EQ(s1["objective_win_rate"]["wins"], 0);
  EXPECT_EQ(s1["verdict"]["primary"], "objective ise=1 win rate loses");
  EXPECT_EQ(s1["verdict"]["text"], "worse");
  EXPECT_THAT(ValidationReportMarkdown(j),
              HasSubstr("- set1: objective ise=1 win rate 0.0% [0.0%, 27.8%] (0/10) (loses); "
                        "limits: iae<=1x (default), effort<=1x (default)"));
}

}  // namespace
}  // namespace smctune
