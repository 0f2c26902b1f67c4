// The report page's text, its sections read back from study folders, and index.html
// (results/html_report.hpp). The browser test (test_report_browser.cpp) draws a real page.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/controller.hpp"
#include "results/html_report.hpp"
#include "results/plots.hpp"
#include "results/validation.hpp"
#include "results/validation_plots.hpp"
#include "temp_dir.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

TEST(ReportText, RoundDigitsKeepsFourSignificantDigitsOfDecimalsOnly) {
  EXPECT_EQ(RoundDigits("iae (0.00397983), effort (55.943)"), "iae (0.00398), effort (55.94)");
  EXPECT_EQ(RoundDigits("cost 0.7987 vs 1, 20.77x, +0.000123%"),
            "cost 0.7987 vs 1, 20.77x, +0.000123%");
  EXPECT_EQ(RoundDigits("gamma 1.4210526315789473"), "gamma 1.421");
  EXPECT_EQ(RoundDigits("3.48e-09 and 1.23456e+05"), "3.48e-09 and 1.235e+05");
  // Integers, ranges, versions, paths, words and code are not numbers to round.
  EXPECT_EQ(RoundDigits("samples 1000..1199, seed 1556529184059427511"),
            "samples 1000..1199, seed 1556529184059427511");
  EXPECT_EQ(RoundDigits("smctune 0.1.0.12345, rbf-4.12345.json, x2.123456, a1.234567"),
            "smctune 0.1.0.12345, rbf-4.12345.json, x2.123456, a1.234567");
  EXPECT_EQ(RoundDigits("`1.234567` and 1.234567"), "`1.234567` and 1.235");
}

TEST(ReportText, MarkdownOfTheReportsBecomesHtml) {
  const std::string md =
      "## Verdict\n\n"
      "**set1 against the paper**: *wins*, mu* 1.85 (mu*)\n\n"
      "| set | ratio |\n|---|---|\n| set1 \\| x | 0.69621 |\n\n"
      "- first <item>\n  - nested [link](../x.md)\n- second\n\n"
      "![figure](plots/a.png)\n"
      "A `code 1.234567` & done.\n";
  const std::string h = MarkdownToHtml(md);
  EXPECT_THAT(h, HasSubstr("<h3>Verdict</h3>"));
  EXPECT_THAT(h, HasSubstr("<p><strong>set1 against the paper</strong>: <em>wins</em>, mu* 1.85 "
                           "(mu*)</p>"));
  EXPECT_THAT(h, HasSubstr("<tr><th>set</th><th>ratio</th></tr>\n<tr><td>set1 | x</td><td>0.6962"
                           "</td></tr>"));
  EXPECT_THAT(h, HasSubstr("<ul><li>first &lt;item&gt;<ul><li>nested link</li></ul>\n</li><li>"
                           "second</li></ul>"));
  EXPECT_THAT(h, Not(HasSubstr("plots/a.png")));  // images dropped, links keep their text
  EXPECT_THAT(h, Not(HasSubstr("../x.md")));
  EXPECT_THAT(h, HasSubstr("<code>code 1.234567</code> &amp; done."));
}

TEST(ReportText, MarkdownSectionIsTheTextUnderItsHeading) {
  const std::string md = "# T\n\n## Verdict\n\nline 1\n\n## Plots\n\nx\n";
  EXPECT_EQ(MarkdownSection(md, "Verdict"), "\nline 1\n\n");
  EXPECT_EQ(MarkdownSection(md, "Plots"), "\nx\n");
  EXPECT_EQ(MarkdownSection(md, "None"), "");
  EXPECT_EQ(MarkdownSection("## Verdict\nonly\n", "Verdict"), "only\n");
}

TEST(ReportText, PlotTablesReadBackWhatTheyWrite) {
  const std::vector<std::vector<double>> cols = {{0, 0.001, 0.002}, {1.5, NAN, -2.25}};
  const std::string text = PlotTableText({"t[s]", "x1[rad]"}, cols, {0, 1, 2});
  const auto back = ParsePlotTable(text, "f.dat");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].first, "t");
  EXPECT_EQ(back[1].first, "x1");
  EXPECT_EQ(back[0].second, cols[0]);
  EXPECT_TRUE(std::isnan(back[1].second[1]));
  EXPECT_EQ(back[1].second[2], -2.25);
  try {
    (void)ParsePlotTable("# a[s] b[s]\n1 2\n3\n", "f.dat");
    ADD_FAILURE() << "a short row must be refused";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("f.dat line 3: 1 values, the header has 2"));
  }
  EXPECT_THROW((void)ParsePlotTable("1 2\n", "f.dat"), InputError);  // no header
  EXPECT_THROW((void)ParsePlotTable("# a\nx\n", "f.dat"), InputError);
}

TEST(ReportText, PlotValuesKeepSixDigitsAndNullForNonFinite) {
  EXPECT_EQ(PlotValue(0.00397982571594462).get<double>(), 0.00397983);
  EXPECT_TRUE(PlotValue(NAN).is_null());
  EXPECT_TRUE(PlotValue(INFINITY).is_null());
  EXPECT_EQ(Sig4(55.943005703), "55.94");
  EXPECT_EQ(Sig4(NAN), "n/a");
}

TEST(ReportPage, HtmlPutsTheVerdictsFirstAndEscapesWhatItEmbeds) {
  ReportPage page;
  ReportSection tune, val;
  tune.id = "tune-1";
  tune.title = "Tuning";
  tune.dir = "out/<robust>";
  tune.verdict_md = "**tuned**\n";
  tune.figures.push_back(
      {"tune-1-x", "a </script> caption 0.123456", {{"kind", "series"}, {"note", "</script><b>"}}});
  val.id = "validate-2";
  val.title = "Held-out";
  val.dir = "out/v";
  val.verdict_md = "held out\n";
  page.sections = {tune, val};
  const std::string h = ReportHtml(page);
  // validate's verdict comes before tune's; the sections keep their order.
  EXPECT_LT(h.find("<p>held out</p>"), h.find("<p><strong>tuned</strong></p>"));
  EXPECT_LT(h.find("<section class=\"smc-section\" id=\"tune-1\">"),
            h.find("<section class=\"smc-section\" id=\"validate-2\">"));
  EXPECT_THAT(h, HasSubstr("out/&lt;robust&gt;"));
  EXPECT_THAT(h, HasSubstr("<figcaption>a &lt;/script&gt; caption 0.1235</figcaption>"));
  // The data block cannot be ended by a string inside it.
  const std::size_t data = h.find("id=\"smctune-data\">");
  const std::size_t end = h.find("</script>", data);
  EXPECT_THAT(h.substr(data, end - data), HasSubstr("\\u003c/script>\\u003cb>"));
  EXPECT_EQ(h.substr(data + 1, end - data - 1).find('<'), std::string::npos);  // no markup at all
  EXPECT_EQ(Json::parse(h.substr(h.find('>', data) + 1,
                                 end - h.find('>', data) - 1))["figures"]["tune-1-x"]["note"],
            "</script><b>");
  // Every script and style is local.
  EXPECT_THAT(h, Not(HasSubstr("http")));
  EXPECT_THAT(std::string(ReportScriptText()), Not(HasSubstr("http")));
}

// A folder removed at the end of the test.
class ReportFolderTest : public test_util::TempDirTest {
 protected:
  ReportFolderTest() : TempDirTest("smctune_html_") {}
};

ValidationRun Run(double iae, Outcome o = Outcome::kOk) {
  ValidationRun r;
  r.outcome = o;
  r.metrics.Set(MetricId::kIae, iae);
  r.metrics.Set(MetricId::kEffort, 2.0 * iae);
  r.metrics.Set(MetricId::kTvU, 100.0 + iae);
  r.window_end = 8.0;
  return r;
}

// Samples 10..14. paper: 1 2 3 4 diverged; set1: 0.5 2 5 fell_over 1.
ValidationData SmallValidation() {
  ValidationData d;
  d.ensemble_file = "e.json";
  d.first = 10;
  d.samples = 5;
  ValidationSet paper;
  paper.id = paper.label = "paper";
  paper.config = PaperPreset(PaperController::kSpnftsm);
  ValidationSet set = paper;
  set.id = "set1";
  set.label = "set1 (g.json)";
  set.file = "g.json";
  set.paper_index = 0;
  d.sets = {paper, set};
  d.runs = {{Run(1), Run(0.5)},
            {Run(2), Run(2)},
            {Run(3), Run(5)},
            {Run(4), Run(9, Outcome::kFellOver)},
            {Run(9, Outcome::kDiverged), Run(1)}};
  for (int k = 0; k < 5; ++k)
    d.drawn.push_back(Json{{"x0.0", 0.01 * (k - 2)}, {"plant.l", 0.4 + 0.1 * (4 - k)}});
  return d;
}

TEST_F(ReportFolderTest, ValidateSectionReadsTheRunsBackAndUsesValidatesStatistics) {
  const ValidationData d = SmallValidation();
  Write("validation.json", ValidationJson(d).dump(2));
  Write("samples.csv", ValidationSamplesCsv(d));
  EXPECT_EQ(DetectStudyFolder(tmp_.string()).kind, StudyKind::kValidate);
  Json tables = Json::object();
  const ReportSection s = ValidateSection(tmp_.string(), 3, tables);
  EXPECT_EQ(s.id, "validate-3");
  std::vector<std::string> ids;
  for (const ReportFigure& f : s.figures) ids.push_back(f.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"validate-3-cdf", "validate-3-paired-set1",
                                           "validate-3-influence-set1", "validate-3-box"}));
  EXPECT_THAT(s.verdict_md, HasSubstr("| set1 (g.json) | paper |"));
  // CDF of set1: its ok IAE values ascending, F = rank / all 5 samples.
  const Json& c = tables["validate-3-cdf-set1"];
  EXPECT_EQ(c["iae"], (Json{0.5, 1.0, 2.0, 5.0}));
  EXPECT_EQ(c["F"], (Json{0.2, 0.4, 0.6, 0.8}));
  // Paired: samples 10, 11, 12 (13: set1 fails, 14: the paper fails), (paper, set1).
  const Json& pv = s.figures[1].spec["views"][0];
  EXPECT_EQ(pv["series"][0]["points"], (Json{{1.0, 0.5}, {2.0, 2.0}, {3.0, 5.0}}));
  EXPECT_TRUE(pv["x_axis"]["log"].get<bool>());
  EXPECT_EQ(pv["x_axis"], pv["y_axis"]);
  // Influence: ratios 0.5, 1, 5/3 rise as x0.0 rises (-0.02, -0.01, 0) and plant.l falls; a tie
  // of |rho| goes to the first parameter, x0.0, whose x takes both signs; the |x| form falls.
  const Json& inf = s.figures[2].spec;
  const Json& first = inf["views"][inf["initial"].get<std::size_t>()];
  EXPECT_THAT(first["label"].get<std::string>(), HasSubstr("x0.0 (rho +1.000)"));
  EXPECT_EQ(first["series"][0]["points"][2], (Json{0.0, PlotValue(5.0 / 3.0)}));
  // Box of effort (= 2 iae): paper 2 4 6 8 (type-7 Q1 3.5, median 5, Q3 6.5), as BoxStatistics.
  const Json& box = s.figures[3].spec["panels"][0]["boxes"][0];
  EXPECT_EQ(box["name"], "paper");
  EXPECT_EQ(box["q1"].get<double>(), 3.5);
  EXPECT_EQ(box["median"].get<double>(), 5.0);
  EXPECT_EQ(box["q3"].get<double>(), 6.5);
  const BoxStats ref = BoxStatistics(OkMetricValues(SetRuns(d, 1), "effort"));
  EXPECT_EQ(s.figures[3].spec["panels"][0]["boxes"][1]["whisker_high"].get<double>(),
            ref.whisker_high);
  // The tv_u panel's axis: 101 .. 105 within a decade, linear and fitted.
  const Json& tv = s.figures[3].spec["panels"][1]["y_axis"];
  EXPECT_FALSE(tv["log"].get<bool>());
  EXPECT_NEAR(tv["lo"].get<double>(), 100.5 - 0.05 * 4.5, 1e-9);
}

TEST_F(ReportFolderTest, ValidateSectionRefusesARowOfAnotherSet) {
  const ValidationData d = SmallValidation();
  Write("validation.json", ValidationJson(d).dump(2));
  Write("samples.csv", ValidationSamplesCsv(d) + "10,set9,ok,0,1,0,0,0,2,0,0,,0,,0,0,0,0\n");
  Json tables;
  try {
    (void)ValidateSection(tmp_.string(), 1, tables);
    ADD_FAILURE() << "a row of an unknown set must be refused";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("samples.csv line 12: sample 10 of set \"set9\""));
  }
}

TEST_F(ReportFolderTest, TuneSectionConvergesPerStartAndRanksTheHistory) {
  Write("gains.json", R"({"controller": "SPNFTSM", "tuning": {
      "objective": "iae=1", "found": true, "improved_on_start": true,
      "cost": {"tuned": 0.5, "paper": 1.0},
      "free_parameters": [{"name": "k3", "lo": 1, "hi": 2000, "scale": "log", "paper": 100,
                           "tuned": 120},
                          {"name": "c2", "lo": 0.05, "hi": 0.95, "scale": "linear",
                           "paper": 0.5, "tuned": 0.6}]}})");
  // Start 0: 1.0, 0.8 (infeasible), 0.7; start 1: failed, 0.9, 0.5.
  Write("history.csv",
        "start,stage,index,k3,c2,cost,feasible,outcome,accepted_best,artefact,wall_seconds\n"
        "0,0,0,100,0.5,1,1,ok,1,0,0\n0,0,1,110,0.5,0.8,0,ok,0,0,0\n0,0,2,120,0.6,0.7,1,ok,1,0,0\n"
        "1,0,0,5,0.1,,0,diverged,0,0,0\n1,0,1,50,0.3,0.9,1,ok,1,0,0\n"
        "1,0,2,120,0.6,0.5,1,ok,1,0,0\n");
  EXPECT_EQ(DetectStudyFolder(tmp_.string()).kind, StudyKind::kTune);
  Json tables = Json::object();
  const ReportSection s = TuneSection(tmp_.string(), 1, tables);
  EXPECT_THAT(s.verdict_md, HasSubstr("**SPNFTSM tuned: cost 0.5 against the paper's 1 (-50.0%)"));
  EXPECT_EQ(tables["tune-1-convergence-start0"]["best"], (Json{1.0, 1.0, 0.7}));
  EXPECT_EQ(tables["tune-1-convergence-start0"]["cost"], (Json{1.0, nullptr, 0.7}));
  EXPECT_EQ(tables["tune-1-convergence-start1"]["best"], (Json{nullptr, 0.9, 0.5}));
  EXPECT_EQ(tables["tune-1-convergence-start1"]["evaluation"], (Json{1, 2, 3}));
  // The cost axis: the counting costs 0.5 .. 1 and the paper's 1, linear, padded by 5% of 0.5;
  // the static figure of compare uses the same ConvergenceAxis.
  const Json& y = s.figures[0].spec["y_axis"];
  EXPECT_FALSE(y["log"].get<bool>());
  EXPECT_DOUBLE_EQ(y["lo"].get<double>(), 0.475);
  EXPECT_DOUBLE_EQ(y["hi"].get<double>(), 1.025);
  // Bounds: paper and tuned per free gain, on its own scale.
  const Json& rows = s.figures[1].spec["rows"];
  EXPECT_EQ(rows[0]["values"], (Json{100.0, 120.0}));
  EXPECT_TRUE(rows[0]["log"].get<bool>());
  EXPECT_FALSE(rows[1]["log"].get<bool>());
  // Parallel: the 4 feasible evaluations, worst first (drawn under the best), cost last.
  const Json& lines = s.figures[2].spec["lines"];
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0]["v"], (Json{100.0, 0.5, 1.0}));
  EXPECT_EQ(lines[3]["v"], (Json{120.0, 0.6, 0.5}));
  EXPECT_EQ(lines[3]["c"].get<double>(), 0.0);
  EXPECT_EQ(lines[0]["c"].get<double>(), 1.0);
}

TEST_F(ReportFolderTest, FoldersThatAreNoStudyAreNamed) {
  try {
    (void)DetectStudyFolder(tmp_.string());
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("holds none of comparison.json, validation.json"));
  }
  EXPECT_THROW((void)DetectStudyFolder((tmp_ / "missing").string()), InputError);
  Write("gains.json", "{}");
  Write("history.csv", "start\n");
  Json tables;
  try {
    (void)TuneSection(tmp_.string(), 1, tables);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("gains.json has no \"tuning\" annotation"));
  }
  EXPECT_THROW((void)BuildReportPage({tmp_.string(), tmp_.string() + "/."}), InputError);
}

TEST(ReportLabels, ThePendulumsUnitsAndAnExpressionPlantsUndeclaredInput) {
  const SignalLabels p = SignalLabelsOf(nullptr);
  EXPECT_EQ(SignalLabels::Axis(p.x1_name, p.x1_unit), "angle x1 (rad)");
  EXPECT_EQ(SignalLabels::Axis(p.u_name, p.u_unit), "input u (N)");
  const SignalLabels e = SignalLabelsOf(Json{{"plant", {{"type", "expression"}}}});
  EXPECT_EQ(SignalLabels::Axis(e.u_name, e.u_unit), "input u");
}

}  // namespace
}  // namespace smctune
