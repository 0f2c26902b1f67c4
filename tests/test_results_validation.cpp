// Validation statistics (results/validation.hpp) against hand-computed values, the influence
// rule and the plot data (results/validation_plots.hpp). Over the ~400-line guide: the fixtures
// (hand-checked samples) are shared by the statistics, JSON, report and plot tests.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "core/math.hpp"
#include "results/validation.hpp"
#include "results/validation_plots.hpp"
#include "temp_dir.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;

ValidationRun Run(double iae, Outcome o = Outcome::kOk) {
  ValidationRun r;
  r.outcome = o;
  r.metrics.Set(MetricId::kIae, iae);
  r.metrics.Set(MetricId::kEffort, 2.0 * iae);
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
  for (ValidationRun& r : with) r.metrics.Set(MetricId::kObserverIse, 1.0);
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

TEST(ResultsValidation, EverySetAgainstEveryOther) {
  // A third set: sample  0    1    2    3    4          5
  //              set2     0.7  1    6    2    diverged   0.1
  // set2 vs set: loss, win, loss, win (set fails), loss (set2 fails), win (set fails) -> 3/6;
  // set vs set2: 3/6 as well (each sample where one succeeds is one's win, ties are nobody's).
  const std::vector<ValidationRun> set2 = {smctune::Run(0.7),
                                           smctune::Run(1),
                                           smctune::Run(6),
                                           smctune::Run(2),
                                           smctune::Run(9, Outcome::kDiverged),
                                           smctune::Run(0.1)};
  ValidationData d;
  d.samples = 6;
  for (const char* id : {"paper", "set1", "set2"}) {
    ValidationSet v;
    v.id = v.label = id;
    v.config = PaperPreset(PaperController::kSpnftsm);
    v.paper_index = std::string(id) == "paper" ? -1 : 0;
    d.sets.push_back(v);
  }
  for (std::size_t k = 0; k < kSet.size(); ++k) d.runs.push_back({kPaper[k], kSet[k], set2[k]});
  const Json pw = PairwiseJson(d, "iae");
  EXPECT_EQ(pw["sets"], (Json{"paper", "set1", "set2"}));
  EXPECT_TRUE(pw["win_rate"][1][1].is_null());
  // Row set1 against the paper is the verdict's win rate: 2 of 5.
  EXPECT_EQ(pw["win_rate"][1][0]["wins"], 2);
  EXPECT_EQ(pw["win_rate"][1][0]["n"], 5);
  EXPECT_EQ(pw["win_rate"][2][1]["wins"], 3);
  EXPECT_EQ(pw["win_rate"][2][1]["n"], 6);
  EXPECT_EQ(pw["win_rate"][1][2]["wins"], 3);
  // Paper vs set2: 1 < 0.7 no, 2 > 1 no, 3 < 6 yes, 4 > 2 no, set2 fails but so does the paper
  // (left out), paper fails at 5: 1 of 5.
  EXPECT_EQ(pw["win_rate"][0][2]["wins"], 1);
  EXPECT_EQ(pw["win_rate"][0][2]["n"], 5);
  // The report ranks the rows by their mean win rate: set2 first (4/5 against the paper: wins
  // at 0, 1, 3 and 5, where the paper fails; 3/6 against set1).
  const std::string md = ValidationReportMarkdown(ValidationJson(d));
  const std::size_t at = md.find("## Every set against every other");
  ASSERT_NE(at, std::string::npos) << md;
  const std::size_t row2 = md.find("\n| set2 | ", at), row1 = md.find("\n| set1 | ", at),
                    row0 = md.find("\n| paper | ", at);
  ASSERT_NE(row2, std::string::npos);
  EXPECT_LT(row2, row1);
  EXPECT_LT(row1, row0);
  EXPECT_THAT(md.substr(row2, 80), HasSubstr("| 65.0% |"));  // (4/5 + 3/6) / 2
  // Two sets: the verdict table says it all, no matrix.
  d.sets.pop_back();
  for (auto& row : d.runs) row.pop_back();
  EXPECT_EQ(ValidationReportMarkdown(ValidationJson(d)).find("## Every set against every other"),
            std::string::npos);
  EXPECT_THROW((void)PairedWinRate(kSet, std::vector<ValidationRun>(2), "iae"), InputError);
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
                             "tv_u,arrival_time,overshoot,rise_time,ss_error,u_rms,x0.0,"
                             "noise.seed\n"));
  // A time that never came (arrival_time, rise_time) is an empty cell.
  EXPECT_THAT(csv, HasSubstr("\n10,paper,ok,0,1,0,0,0,2,0,0,,0,,0,0,0,0\n"));
  EXPECT_THAT(csv, HasSubstr("\n13,set1 (g.json),fell_over,,,,,,,,,,,,,,0.029999999999999999,3\n"));

  const std::string md = ValidationReportMarkdown(j);
  EXPECT_EQ(md.find("## Verdict"), md.find("## "));  // the verdict comes first
  // An inconclusive win rate with p90 IAE and effort above the paper's is worse
  // (results/verdict_rule.hpp).
  EXPECT_THAT(md, HasSubstr("| set1 (g.json) | paper | 40.0% [11.8%, 76.9%] (2/5) | **worse: p90 "
                            "iae 1.108x the paper's (limit 1x), p90 effort 1.108x the paper's "
                            "(limit 1x)** | 1.108x | 1.108x | n/a | 1 |"));
  EXPECT_THAT(md, HasSubstr("Tuned on samples 0..9."));
}

// Run under a name gtest's Test::Run does not hide inside TEST bodies.
ValidationRun RunOf(double iae) { return Run(iae); }

// The JsonCsvAndReport data: paper SPNFTSM and one set, samples 10..15.
ValidationData SmallData() {
  ValidationData d;
  d.ensemble_file = "e.json";
  d.seed = 4;
  d.first = 10;
  d.samples = 6;
  ValidationSet paper;
  paper.id = paper.label = "paper";
  paper.config = PaperPreset(PaperController::kSpnftsm);
  ValidationSet set = paper;
  set.id = "set1";
  set.label = "set1 (g.json)";
  set.file = "g.json";
  set.paper_index = 0;
  d.sets = {paper, set};
  for (std::size_t k = 0; k < kSet.size(); ++k) {
    d.runs.push_back({kPaper[k], kSet[k]});
    d.drawn.push_back(Json{{"x0.0", 0.01 * static_cast<double>(k)}, {"noise.seed", 7 - k}});
  }
  return d;
}

/// Rows (not "#") of a data file, split on spaces.
std::vector<std::vector<std::string>> Rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::vector<std::string> cells;
    for (std::string c; ls >> c;) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

std::string DataFile(const ValidationPlots& p, const std::string& name) {
  for (const auto& [n, text] : p.data)
    if (n == name) return text;
  ADD_FAILURE() << "no data file " << name;
  return "";
}

TEST(ResultsValidation, SpearmanRhoAgainstHandComputedRanks) {
  const std::vector<double> x = {1, 2, 3, 4, 5};
  EXPECT_DOUBLE_EQ(*SpearmanRho(x, std::vector<double>{1, 8, 27, 64, 125}), 1.0);  // monotone
  EXPECT_DOUBLE_EQ(*SpearmanRho(x, std::vector<double>{5, 4, 3, 2, 1}), -1.0);
  // Ties: x ranks 1 2.5 2.5 4, y ranks 1 2 3 4: sum dx dy = 4.5, sum dx^2 = 4.5, sum dy^2 = 5.
  EXPECT_NEAR(*SpearmanRho(std::vector<double>{1, 2, 2, 3}, std::vector<double>{1, 2, 3, 4}),
              4.5 / std::sqrt(4.5 * 5.0), 1e-15);
  // y ranks 2 1 4 3 against 1..4: 1 - 6 sum d^2 / (n (n^2 - 1)) = 1 - 6 * 4 / 60 = 0.6.
  EXPECT_NEAR(*SpearmanRho(std::vector<double>{1, 2, 3, 4}, std::vector<double>{20, 10, 40, 30}),
              0.6, 1e-15);
  EXPECT_FALSE(SpearmanRho(std::vector<double>{1, 2}, std::vector<double>{1, 2}));  // n < 3
  EXPECT_FALSE(SpearmanRho(std::vector<double>{3, 3, 3}, std::vector<double>{1, 2, 3}));
  try {
    (void)SpearmanRho(std::vector<double>{1, 2, 3}, std::vector<double>{1, 2});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("SpearmanRho: 3 x values but 2 y values"));
  }
}

// A synthetic ensemble where "driver" sets the set's advantage: ln(IAE set / IAE paper) =
// driver + 0.3 noise; "noise" is a scrambled uniform, "delay" a 0/1 draw, "label" a choice of
// strings, "const" never moves. The rule must pick driver.
TEST(ResultsValidation, InfluencePicksTheParameterThatDrivesTheRatio) {
  ValidationData d;
  ValidationSet paper;
  paper.id = paper.label = "paper";
  paper.config = PaperPreset(PaperController::kSpnftsm);
  ValidationSet set = paper;
  set.id = set.label = "set1";
  set.paper_index = 0;
  d.sets = {paper, set};
  const int n = 40;
  for (int k = 0; k < n; ++k) {
    const double driver = 0.05 * k - 1.0;
    const double noise = static_cast<double>((k * 17) % n) / n;  // a permutation of 0..n-1
    const double paper_iae = 0.01 * (1 + (k * 7) % 5);
    ValidationRun p = RunOf(paper_iae), s = RunOf(paper_iae * std::exp(driver + 0.3 * noise));
    if (k == 3) s.outcome = Outcome::kDiverged;  // not paired: left out
    d.runs.push_back({p, s});
    d.drawn.push_back(Json{{"noise", noise},
                           {"driver", driver},
                           {"delay", k % 2},
                           {"label", k % 2 ? "a" : "b"},
                           {"const", 1.0}});
  }
  EXPECT_EQ(PairedSamples(d, 1).size(), static_cast<std::size_t>(n - 1));
  EXPECT_TRUE(PairedSamples(d, 0).empty());  // the paper set has no paper
  const SetInfluence inf = InfluenceOf(d, 1);
  EXPECT_EQ(inf.n, n - 1);
  ASSERT_EQ(inf.parameters.size(), 5u);
  ASSERT_TRUE(inf.most_influential.has_value());
  const ParameterInfluence& top = inf.parameters[*inf.most_influential];
  EXPECT_EQ(top.path, "driver");
  EXPECT_GT(*top.spearman, 0.9);
  for (const ParameterInfluence& p : inf.parameters) {
    if (p.path == "label" || p.path == "const") {
      EXPECT_FALSE(p.spearman.has_value()) << p.path;  // not numeric / no spread
    } else if (p.path != "driver") {
      ASSERT_TRUE(p.spearman.has_value()) << p.path;
      EXPECT_LT(std::abs(*p.spearman), *top.spearman) << p.path;
    }
  }
  // Its rho is the one of the ranks: recompute from the paired samples directly.
  std::vector<double> x, y;
  for (std::size_t k : PairedSamples(d, 1)) {
    x.push_back(d.drawn[k]["driver"].get<double>());
    y.push_back(
        std::log(d.runs[k][1].metrics[MetricId::kIae] / d.runs[k][0].metrics[MetricId::kIae]));
  }
  EXPECT_EQ(*top.spearman, *SpearmanRho(x, y));
  const Json j = ValidationJson(d);
  const Json& ji = j["sets"][1]["influence"];
  EXPECT_EQ(ji["most_influential"], "driver");
  EXPECT_EQ(ji["n"], n - 1);
  EXPECT_TRUE(ji["spearman"]["label"].is_null());
  EXPECT_FALSE(j["sets"][0].contains("influence"));
  EXPECT_EQ(j["influence_rule"], kInfluenceRule);
  const std::string md = ValidationReportMarkdown(j);
  EXPECT_THAT(md, HasSubstr("| **most influential** (paired samples) | **driver** " +
                            FormatNumber("%+.3f", *top.spearman) + " (39) |"));
  EXPECT_LT(md.find("## Verdict"), md.find("## Influence of the uncertain parameters"));
}

// An effect symmetric about 0: the ratio grows with |angle| whatever its sign, so rho(angle) is
// near 0 and rho(|angle|) near 1; "weak" is monotone but noisy. The |x| form must win.
TEST(ResultsValidation, InfluenceSeesAnEffectSymmetricAboutZero) {
  ValidationData d;
  ValidationSet paper;
  paper.id = paper.label = "paper";
  paper.config = PaperPreset(PaperController::kSpnftsm);
  ValidationSet set = paper;
  set.id = set.label = "set1";
  set.paper_index = 0;
  d.sets = {paper, set};
  const int n = 40;
  for (int k = 0; k < n; ++k) {
    const double angle = (k % 2 ? 1.0 : -1.0) * 0.004 * k;  // both signs, |angle| grows with k
    const double scramble = static_cast<double>((k * 17) % n) / n;
    const double weak = 0.5 * scramble + 0.5 * k / n;
    d.runs.push_back({RunOf(0.01), RunOf(0.01 * std::exp(std::abs(angle) + 0.01 * scramble))});
    d.drawn.push_back(Json{{"weak", weak}, {"angle", angle}});
  }
  const SetInfluence inf = InfluenceOf(d, 1);
  ASSERT_TRUE(inf.most_influential.has_value());
  const ParameterInfluence& top = inf.parameters[*inf.most_influential];
  EXPECT_EQ(top.path, "angle");
  EXPECT_TRUE(top.AbsIsLarger());
  EXPECT_GT(*top.spearman_abs, 0.95);
  EXPECT_LT(std::abs(*top.spearman), 0.3);
  EXPECT_FALSE(inf.parameters[0].spearman_abs.has_value());         // weak is never negative
  EXPECT_GT(*inf.parameters[0].spearman, std::abs(*top.spearman));  // would win without |x|
  const Json j = ValidationJson(d)["sets"][1]["influence"];
  EXPECT_EQ(j["most_influential"], "angle");
  EXPECT_EQ(j["most_influential_of"], "abs");
  EXPECT_EQ(j["most_influential_spearman"].get<double>(), *top.spearman_abs);
  EXPECT_FALSE(j["spearman_abs"].contains("weak"));
  const ValidationPlots p = MakeValidationPlots(d);
  ASSERT_EQ(p.figures[2].name, "influence_set1");
  EXPECT_THAT(p.scripts[2].second, HasSubstr("using (abs($6)):4 with points"));
  EXPECT_THAT(ValidationReportMarkdown(ValidationJson(d)),
              HasSubstr("| **most influential** (paired samples) | **abs(angle)** " +
                        FormatNumber("%+.3f", *top.spearman_abs) + " (40) |"));
}

TEST(ResultsValidation, InfluenceTieGoesToTheFirstParameter) {
  ValidationData d = SmallData();
  for (Json& dr : d.drawn) dr = Json{{"b", dr["x0.0"]}, {"a", dr["x0.0"]}};  // same draws
  const SetInfluence inf = InfluenceOf(d, 1);
  ASSERT_TRUE(inf.most_influential.has_value());
  EXPECT_EQ(inf.parameters[*inf.most_influential].path, "b");  // drawn keep ensemble order: b, a
}

TEST(ResultsValidation, BoxStatisticsHandChecked) {
  // 1 2 3 4 100: Q1 = 2, median 3, Q3 = 4 (type 7, h = 1, 2, 3); IQR 2, fences -1 and 7.
  BoxStats b = BoxStatistics(std::vector<double>{100, 1, 3, 2, 4});
  EXPECT_EQ(b.n, 5);
  EXPECT_EQ(b.q1, 2.0);
  EXPECT_EQ(b.median, 3.0);
  EXPECT_EQ(b.q3, 4.0);
  EXPECT_EQ(b.whisker_low, 1.0);
  EXPECT_EQ(b.whisker_high, 4.0);
  EXPECT_EQ(b.outliers, std::vector<double>{100.0});
  EXPECT_EQ(b.min, 1.0);
  EXPECT_EQ(b.max, 100.0);
  // 1..6: h = 1.25, 2.5, 3.75: Q1 2.25, median 3.5, Q3 4.75; fences -1.5, 8.5: no outlier.
  b = BoxStatistics(std::vector<double>{6, 5, 4, 3, 2, 1});
  EXPECT_DOUBLE_EQ(b.q1, 2.25);
  EXPECT_DOUBLE_EQ(b.median, 3.5);
  EXPECT_DOUBLE_EQ(b.q3, 4.75);
  EXPECT_EQ(b.whisker_low, 1.0);
  EXPECT_EQ(b.whisker_high, 6.0);
  EXPECT_TRUE(b.outliers.empty());
  // A low outlier: -50 1 2 3 4: Q1 1, Q3 3, fences -2 and 6.
  b = BoxStatistics(std::vector<double>{-50, 1, 2, 3, 4});
  EXPECT_EQ(b.whisker_low, 1.0);
  EXPECT_EQ(b.outliers, std::vector<double>{-50.0});
  EXPECT_EQ(BoxStatistics(std::vector<double>{}).n, 0);
}

TEST(ResultsValidation, PlotDataFilesHaveTheirRows) {
  const ValidationData d = SmallData();
  const ValidationPlots p = MakeValidationPlots(d);
  std::vector<std::string> names;
  for (const ValidationFigure& f : p.figures) names.push_back(f.name);
  EXPECT_EQ(names, (std::vector<std::string>{"iae_cdf", "iae_paired_set1", "influence_set1",
                                             "effort_tv_u_box"}));
  ASSERT_EQ(p.scripts.size(), p.figures.size());
  // CDF: one row per successful sample, IAE ascending, F = rank / 6 (all samples).
  for (const auto& [id, sorted] : std::vector<std::pair<std::string, std::vector<double>>>{
           {"paper", {1, 2, 3, 4}}, {"set1", {0.5, 1, 2, 5}}}) {
    const auto rows = Rows(DataFile(p, "cdf_" + id + ".dat"));
    ASSERT_EQ(rows.size(), 4u) << id;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      EXPECT_EQ(std::stod(rows[i][0]), sorted[i]) << id;
      // Data files carry 10 significant digits: relative rounding below 5e-11.
      EXPECT_NEAR(std::stod(rows[i][1]), static_cast<double>(i + 1) / 6.0, 1e-10) << id;
      if (i > 0) {  // monotone: IAE and F both non-decreasing
        EXPECT_LE(std::stod(rows[i - 1][0]), std::stod(rows[i][0])) << id;
        EXPECT_LT(std::stod(rows[i - 1][1]), std::stod(rows[i][1])) << id;
      }
    }
  }
  // Paired: samples 10, 11, 12 (13: the set fails, 14, 15: the paper fails).
  const auto paired = Rows(DataFile(p, "paired_set1.dat"));
  ASSERT_EQ(paired.size(), 3u);
  EXPECT_EQ(paired[0], (std::vector<std::string>{"10", "1", "0.5", "0.5", "0", "7"}));
  EXPECT_EQ(paired[2], (std::vector<std::string>{"12", "3", "5", "1.666666667", "0.02", "5"}));
  EXPECT_THAT(DataFile(p, "paired_set1.dat"),
              HasSubstr("# sample iae_paper iae_set iae_ratio x0.0 noise.seed\n"));
  // Box of effort (= 2 iae): paper 2 4 6 8: Q1 3.5, median 5, Q3 6.5, whiskers 2 and 8.
  const auto box = Rows(DataFile(p, "box_effort.dat"));
  ASSERT_EQ(box.size(), 2u);
  EXPECT_EQ(box[0], (std::vector<std::string>{"1", "paper", "4", "2", "2", "3.5", "5", "6.5", "8",
                                              "8", "0"}));
  // set1: 1 2 4 10: Q1 1.75, median 3, Q3 5.5; fence 11.125: no outlier.
  EXPECT_EQ(box[1], (std::vector<std::string>{"2", "set1", "4", "1", "1", "1.75", "3", "5.5", "10",
                                              "10", "0"}));
  EXPECT_TRUE(Rows(DataFile(p, "box_effort_outliers.dat")).empty());
  // Scripts: axes fitted to the data (FitAxis), the y = x line, the Tukey boxes. CDF: IAE
  // 0.5 .. 5 spans a decade, log x.
  EXPECT_THAT(p.scripts[0].second, HasSubstr("set logscale x\nset xrange ["));
  EXPECT_THAT(p.scripts[0].second, HasSubstr("'cdf_set1.dat' using 1:2 with steps"));
  // Paired: log-log on one range, IAE 0.5 .. 5 padded by 5% of its span in log units.
  const std::string pr = FormatNumber("[%.10g:", 0.5 / std::pow(10.0, 0.05)) +
                         FormatNumber("%.10g]", 5.0 * std::pow(10.0, 0.05));
  EXPECT_THAT(p.scripts[1].second, HasSubstr("set logscale x\nset xrange " + pr + "\n"));
  EXPECT_THAT(p.scripts[1].second, HasSubstr("set logscale y\nset yrange " + pr + "\n"));
  EXPECT_THAT(p.scripts[1].second, HasSubstr("x with lines dt 2"));
  // Influence: x0.0 (rho +1) ties noise.seed (rho -1) and comes first: column 5 (after the 4
  // fixed columns) against the ratio, column 4. Ratios 0.5, 1, 1.667 span less than a decade:
  // a linear axis fitted to them.
  EXPECT_THAT(p.scripts[2].second, HasSubstr("'paired_set1.dat' using 5:4 with points"));
  const double span = 5.0 / 3.0 - 0.5;
  EXPECT_THAT(
      p.scripts[2].second,
      HasSubstr("unset logscale y\nset yrange " + FormatNumber("[%.10g:", 0.5 - 0.05 * span) +
                FormatNumber("%.10g]", 5.0 / 3.0 + 0.05 * span) + "\n"));
  EXPECT_THAT(p.scripts[3].second, HasSubstr("using 1:6:5:9:8 with candlesticks whiskerbars"));
  // Box panels: tv_u is 0 here (linear), effort 1 .. 10 spans a decade (log).
  EXPECT_THAT(p.scripts[3].second, HasSubstr("unset logscale y\nset yrange [-0.05:0.05]\n"));
  EXPECT_THAT(p.scripts[3].second, HasSubstr("set logscale y\nset yrange ["));
}

TEST(ResultsValidation, PlotsWithoutGnuplotAreDataAndScriptsAndTheReportSaysSo) {
  namespace fs = std::filesystem;
  const test_util::TempDir tmp("smctune_valplots_");
  const std::filesystem::path& dir = tmp.path();
  const ValidationData d = SmallData();
  const ValidationPlots p = MakeValidationPlots(d);
  const std::string old_path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", (dir / "empty").string().c_str(), 1);
  std::ostringstream log;
  const PlotOutput o = WriteValidationPlots(dir.string(), p, log);
  ::setenv("PATH", old_path.c_str(), 1);
  EXPECT_FALSE(o.gnuplot_found);
  EXPECT_THAT(log.str(), HasSubstr("gnuplot not found"));
  for (const auto& [name, text] : p.data) EXPECT_TRUE(fs::exists(dir / name)) << name;
  for (const ValidationFigure& f : p.figures) {
    EXPECT_TRUE(fs::exists(dir / (f.name + ".gp"))) << f.name;
    EXPECT_FALSE(fs::exists(dir / (f.name + ".png"))) << f.name;
  }
  const Json j = ValidationJson(d, ValidationPlotsJson(p, o));
  EXPECT_FALSE(j["plots"]["rendered"].get<bool>());
  EXPECT_TRUE(j["plots"]["figures"][0]["png"].is_null());
  const std::string md = ValidationReportMarkdown(j);
  EXPECT_THAT(md, HasSubstr("Not rendered: gnuplot was not found"));
  EXPECT_THAT(md, HasSubstr("| iae_cdf | "));
  EXPECT_THAT(md, HasSubstr("[gp](plots/iae_cdf.gp) |"));
  EXPECT_EQ(md.find("!["), std::string::npos);  // nothing to show inline
  EXPECT_EQ(md.find("## Verdict"), md.find("## "));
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
