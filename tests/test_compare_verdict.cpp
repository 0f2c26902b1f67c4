// `smctune compare`: the verdict that opens report.md (a tuned set, a set that falls over), the
// number formats, and the convergence figure from a tune's history.csv.
#include <algorithm>
#include <string_view>

#include "compare_test_util.hpp"
#include "objectives/cost.hpp"
#include "objectives/metrics.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string FirstLines(const std::string& md, std::size_t n) {
  std::string out;
  std::size_t k = 0;
  for (const std::string& l : Lines(md)) {
    if (k++ == n) break;
    out += l + "\n";
  }
  return out;
}

// The fixture's set with a full tuning annotation: what was tuned and its constraints, one of
// them in a form (>=, a design metric) the runs cannot judge.
void AnnotateTuned(const Fixture& f) {
  Json g = ReadJsonFile(f.gains);
  g["tuning"]["objective"] = "iae=1,ise=0.5";
  g["tuning"]["constraints"] = {"effort<=1x", "tv_u<=1.5x", "u_max<=50", "observer_damping>=0.3"};
  g["tuning"]["free_parameters"] = {{{"name", "k3"}}, {{"name", "alpha2"}}};
  g["tuning"]["provenance"]["budget"] = 5000;
  g["tuning"]["provenance"]["starts"] = 2;
  g["tuning"]["fragile"] = false;
  WriteText(f.gains, g.dump(2));
}

TEST(CompareVerdict, FirstTwentyLinesSayBetterByHowMuchAtWhatCostAndWhatGotWorse) {
  Fixture f("verdict");
  AnnotateTuned(f);
  std::string md;
  const Json j = ComputeComparison(f.args, &md);
  const std::string head = FirstLines(md, 20);
  const Json& vs = j["verdict"]["sets"][0];
  EXPECT_THAT(head, HasSubstr("set1 (tuned.json) against the paper's RBFDOSPNFTSM gains, on 3 "
                              "scenario(s)"));
  EXPECT_THAT(head, HasSubstr("- Tuned: 2 free gains (k3, alpha2); objective iae=1,ise=0.5; "
                              "constraints effort<=1x, tv_u<=1.5x, u_max<=50, "
                              "observer_damping>=0.3; GN_TEST_PIPE, 4242 evaluations (budget "
                              "5000), 2 start(s), seed 77"));
  EXPECT_THAT(head, HasSubstr("robustness check: robust"));
  ASSERT_EQ(vs["variants"].size(), 3u);
  int counted = 0;
  for (std::size_t v = 0; v < 3; ++v) {
    const Json& vv = vs["variants"][v];
    const Json& var = j["variants"][v];
    ASSERT_EQ(var["runs"][1]["outcome"], "ok");
    const Json& mt = var["runs"][1]["metrics"];
    const Json& mp = var["runs"][0]["metrics"];
    // The cost, recomputed from the metrics: iae/iae_p + 0.5 ise/ise_p against 1.5.
    const double cost = mt["iae"].get<double>() / mp["iae"].get<double>() +
                        0.5 * mt["ise"].get<double>() / mp["ise"].get<double>();
    EXPECT_NEAR(vv["cost"].get<double>(), cost, 1e-12 * cost);
    EXPECT_EQ(vv["paper_cost"].get<double>(), 1.5);
    const double rel = 100.0 * (cost - 1.5) / 1.5;
    // The rule of results/verdict_rule.hpp: the cost, then the run-metric constraints
    // (effort<=1x, tv_u<=1.5x, u_max<=50) and iae's default <=1x (effort has its constraint).
    bool exceeded = false;
    std::vector<std::string> judged;
    for (const Json& l : vv["verdict"]["limits"]) {
      judged.push_back(l["constraint"].get<std::string>());
      exceeded = exceeded || l["within"] == false;
    }
    EXPECT_EQ(judged, (std::vector<std::string>{"effort<=1x", "tv_u<=1.5x", "u_max<=50",
                                                "observer_damping>=0.3", "iae<=1x"}));
    const double r_iae = mt["iae"].get<double>() / mp["iae"].get<double>();
    EXPECT_EQ(vv["verdict"]["limits"][4]["within"], r_iae <= 1.001) << r_iae;
    const std::string status = rel < -0.1  ? (exceeded ? "trades" : "better")
                               : rel > 0.1 ? "worse"
                                           : (exceeded ? "worse" : "equal");
    EXPECT_EQ(vv["status"], status);
    std::string up = status;
    for (char& ch : up) ch = static_cast<char>(ch - 'a' + 'A');
    const std::string text = vv["verdict"]["text"].get<std::string>();
    const std::string line =
        "- " + vv["title"].get<std::string>() + ": **" + up + "**" +
        (text.size() > status.size() + 2 ? " (" + text.substr(status.size() + 2) + ")" : "") +
        ", cost " + FormatTableNumber(vv["cost"]) + " vs 1.5 (" + FormatPercent(rel) + "): iae " +
        FormatTableNumber(mt["iae"]) + " vs " + FormatTableNumber(mp["iae"]) + " (" +
        FormatPercent(vv["objectives"][0]["rel_change_pct"].get<double>()) + "), ise ";
    EXPECT_THAT(head, HasSubstr(line));
    const double effort = 100.0 * (mt["effort"].get<double>() / mp["effort"].get<double>() - 1.0);
    const double tv = 100.0 * (mt["tv_u"].get<double>() / mp["tv_u"].get<double>() - 1.0);
    EXPECT_THAT(head,
                HasSubstr("; effort " + FormatPercent(effort) + ", tv_u " + FormatPercent(tv)));
    // Constraints: g of cost.hpp, met or VIOLATED with its margin; the unknown form is listed.
    const double g_tv = mt["tv_u"].get<double>() / (1.5 * mp["tv_u"].get<double>()) - 1.0;
    EXPECT_NEAR(vv["constraints"][1]["g"].get<double>(), g_tv, 1e-12);
    EXPECT_THAT(head,
                HasSubstr(g_tv <= 0 ? "tv_u<=1.5x met (margin " + FormatPercent(-100 * g_tv, false)
                                    : "tv_u<=1.5x VIOLATED (" + FormatPercent(100 * g_tv, false)));
    // The paper's own g beside it (u_max<=50 is absolute: the paper's gains can break it too).
    EXPECT_NEAR(vv["constraints"][2]["g_paper"].get<double>(), mp["u_max"].get<double>() / 50 - 1,
                1e-12);
    // A design metric of the gains (free gains k3, alpha2 leave the observer at Table 2's:
    // damping a2 b2 / (2 sqrt(a1 b1)) = 0.5, docs/spec.md section 7), g = 1 - 0.5 / 0.3.
    EXPECT_TRUE(vv["constraints"][3]["evaluated"].get<bool>());
    EXPECT_NEAR(vv["constraints"][3]["value"].get<double>(), 0.5, 1e-12);
    EXPECT_NEAR(vv["constraints"][3]["g"].get<double>(), 1.0 - 0.5 / 0.3, 1e-12);
    EXPECT_THAT(head, HasSubstr("observer_damping>=0.3 met (margin 66.7%)"));
    // Worse: exactly the metrics more than 0.1% above the paper's, but for a metric in x1's
    // unit while both values lie within the arrival band (1e-3 rad on the paper's scenarios).
    std::string worse;
    for (const Json& row : var["metrics_table"]) {
      const Json& r = row["sets"][0]["rel_change_pct"];
      const std::string name = row["metric"].get<std::string>();
      const Json &a = row["sets"][0]["value"], &b = row["paper"];
      if (std::string_view(MetricByName(name).unit) == "x1 unit" && a.is_number() &&
          b.is_number() && std::max(a.get<double>(), b.get<double>()) <= 1e-3)
        continue;
      if (r.is_number() && r.get<double>() > 0.1)
        worse += (worse.empty() ? "" : ", ") + row["metric"].get<std::string>() + " " +
                 FormatPercent(r.get<double>());
    }
    if (!worse.empty()) ++counted;
    EXPECT_THAT(head,
                HasSubstr("  - worse: " + (worse.empty() ? std::string("none") : worse) + "\n"))
        << var["variant"];
  }
  EXPECT_GT(counted, 0) << "the modified set got worse somewhere: the test checks a list";
  // Figures in the tables: 4 significant digits, percentages 3.
  for (const std::string& l : Lines(md))
    if (l.rfind("| iae |", 0) == 0) {
      const std::vector<std::string> cells = Cells(l);
      EXPECT_LE(cells[1].size(), 10u) << l;  // e.g. 0.004983
    }
}

// A set tuned on an ensemble: its constraints held over the training samples, so on one
// scenario they are read (scope "ensemble"), never counted as VIOLATED in the headline; the
// same limit on a nominally tuned set is judged.
TEST(CompareVerdict, EnsembleConstraintsAreReadNotJudgedOnOneScenario) {
  Fixture f("ensemble_scope");
  Json g = ReadJsonFile(f.gains);
  g["tuning"]["objective"] = "iae=1";
  g["tuning"]["constraints"] = {"effort@quantile:0.9<=0.5x", "observer_damping>=0.3"};
  g["tuning"]["ensemble"] = {
      {"file", "e.json"}, {"train", {{"first", 0}, {"samples", 8}}}, {"aggregate", "geomean"}};
  WriteText(f.gains, g.dump(2));
  std::string md;
  Json j = ComputeComparison(f.args, &md);
  const Json& v0 = j["verdict"]["sets"][0]["variants"][0];
  EXPECT_EQ(v0["constraints"][0]["scope"], "ensemble");
  EXPECT_EQ(v0["constraints"][0]["satisfied"], false);  // half the paper's effort: exceeded
  EXPECT_EQ(v0["constraints"][1]["scope"], "design");
  const std::string head = FirstLines(md, 12);
  EXPECT_THAT(head, Not(HasSubstr("VIOLATED")));
  EXPECT_THAT(head, HasSubstr("effort@quantile:0.9<=0.5x (an ensemble constraint) on this "
                              "scenario alone: "));
  EXPECT_THAT(head, HasSubstr("past the limit"));
  // Without the ensemble annotation the same constraint is the scenario's and is judged.
  g["tuning"].erase("ensemble");
  WriteText(f.gains, g.dump(2));
  j = ComputeComparison(f.args, &md);
  EXPECT_EQ(j["verdict"]["sets"][0]["variants"][0]["constraints"][0]["scope"], "scenario");
  EXPECT_THAT(FirstLines(md, 12), HasSubstr("constraints VIOLATED on 3"));
}

TEST(CompareVerdict, FormatsHaveThreeOrFourSignificantDigits) {
  EXPECT_EQ(FormatPercent(-0.591082), "-0.591%");
  EXPECT_EQ(FormatPercent(103.41), "+103%");
  EXPECT_EQ(FormatPercent(-13.449), "-13.4%");
  EXPECT_EQ(FormatPercent(0.000123456), "+0.000123%");
  EXPECT_EQ(FormatPercent(1234.4), "+1234%");
  EXPECT_EQ(FormatPercent(0.0), "+0%");
  EXPECT_EQ(FormatPercent(-7.04, false), "7.04%");
  EXPECT_EQ(FormatTableNumber(Json(0.000153685)), "0.0001537");
  EXPECT_EQ(FormatTableNumber(Json(53.6149)), "53.61");
  EXPECT_EQ(FormatTableNumber(Json(4242)), "4242");
  EXPECT_EQ(MarkdownText("a|b\nc\x01"), "a\\|b\\nc\\x01");
}

// The one Markdown escaper: no label makes a heading, a quote, code or HTML, or breaks a table
// row; text that is none of these stays as it is.
TEST(CompareVerdict, MarkdownTextEscapesWhatMarkdownWouldInterpret) {
  EXPECT_EQ(MarkdownText("# heading"), "\\# heading");
  EXPECT_EQ(MarkdownText("> quote"), "\\> quote");
  EXPECT_EQ(MarkdownText("<img src=x onerror=alert(1)>"), "\\<img src=x onerror=alert(1)>");
  EXPECT_EQ(MarkdownText("</td><!-- x --><?php"), "\\</td>\\<!-- x -->\\<?php");
  EXPECT_EQ(MarkdownText("&lt; &#60;"), "\\&lt; \\&#60;");
  EXPECT_EQ(MarkdownText("`code` a\\|b"), "\\`code\\` a\\\\\\|b");
  EXPECT_EQ(MarkdownText("line\n# two"), "line\\n# two");  // one line: no heading can start
  for (const char* plain :
       {"u_max<=50", "observer_damping>=0.3", "a < b & c", "g#1.json", "set1 (gains.json)", "x>y"})
    EXPECT_EQ(MarkdownText(plain), plain);
}

TEST(CompareVerdict, ASetThatFallsOverIsFailedNeverAPercentage) {
  Fixture f("failed");
  Json g = ReadJsonFile(f.gains);
  g["gains"]["alpha2"] = 0.0001;  // falls over within milliseconds on paper-4.1's x0
  WriteText(f.gains, g.dump(2));
  f.args.scenarios = {f.s41};
  std::string md;
  const Json j = ComputeComparison(f.args, &md);
  const Json& var = j["variants"][0];
  ASSERT_EQ(var["runs"][0]["outcome"], "ok");
  const std::string outcome = var["runs"][1]["outcome"].get<std::string>();
  ASSERT_NE(outcome, "ok");
  // The partial run's ISE is far below the paper's: the old report printed it as a gain.
  EXPECT_LT(var["runs"][1]["metrics"]["ise"].get<double>(),
            0.5 * var["runs"][0]["metrics"]["ise"].get<double>());
  for (const Json& row : var["metrics_table"])
    EXPECT_TRUE(row["sets"][0]["rel_change_pct"].is_null());
  const Json& vv = j["verdict"]["sets"][0]["variants"][0];
  EXPECT_EQ(vv["status"], "failed");
  EXPECT_TRUE(vv["cost"].is_null());
  const std::string head = FirstLines(md, 20);
  EXPECT_THAT(head, HasSubstr("FAILED on 1 (short41.json)"));
  EXPECT_THAT(head, HasSubstr("- short41.json: **FAILED** (" + outcome + " at t = "));
  EXPECT_THAT(head, HasSubstr("the paper's gains: ok"));
  // No percentage anywhere about this run: the verdict line and the metric rows.
  for (const std::string& l : Lines(md)) {
    if (l.rfind("- short41.json:", 0) == 0) {
      EXPECT_EQ(l.find('%'), std::string::npos) << l;
    }
    if (l.rfind("| ise |", 0) == 0 || l.rfind("| iae |", 0) == 0) {
      EXPECT_THAT(l, HasSubstr("| FAILED | " + outcome + " |"));
      EXPECT_EQ(l.find('%'), std::string::npos) << l;
    }
  }
}

// A history.csv as `smctune tune` writes it: two starts, two stages in start 0, a failed, an
// infeasible and an artefact row that must not count.
const char* kHistory =
    "start,stage,index,k3,cost,feasible,outcome,paper-4.1.iae,accepted_best,artefact,wall_seconds\n"
    "0,0,0,100,3,1,ok,0.1,1,0,0.001\n"
    "0,0,1,120,2,0,ok,0.1,0,0,0.002\n"
    "0,0,2,130,,0,diverged,,0,0,0.003\n"
    "0,0,3,140,2.5,1,ok,0.1,1,0,0.004\n"
    "0,1,4,150,1.5,1,ok,0.1,0,1,0.005\n"
    "0,1,5,160,1.8,1,ok,0.1,1,0,0.006\n"
    "1,0,0,90,4,1,ok,0.1,1,0,0.007\n"
    "1,0,1,95,1,1,ok,0.1,1,0,0.008\n";

TEST(CompareConvergence, BestFeasibleCostPerStartAndStage) {
  Fixture f("history");
  WriteText(f.dir / "history.csv", kHistory);
  const TuneHistory h = ReadTuneHistory((f.dir / "history.csv").string());
  ASSERT_EQ(h.rows.size(), 8u);
  const std::vector<double> best = BestSoFar(h);
  const std::vector<double> want = {3, 3, 3, 2.5, 2.5, 1.8, 4, 1};
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(best[i], want[i]) << i;
  Json tuning = {{"cost", {{"tuned", 1.0}, {"paper", 2.0}}},
                 {"provenance", {{"stages", {{{"algorithm", "GN_A"}}, {{"algorithm", "LN_B"}}}}}}};
  const Json hj = HistoryJson("set1", h, tuning, "d.dat", "fig");
  EXPECT_EQ(hj["best_cost"].get<double>(), 1.0);
  EXPECT_EQ(hj["best_start"], 1);
  EXPECT_EQ(hj["best_index"], 1);
  EXPECT_EQ(hj["counted"], 5);
  ASSERT_EQ(hj["starts"][0]["stages"].size(), 2u);
  EXPECT_EQ(hj["starts"][0]["stages"][1]["algorithm"], "LN_B");
  EXPECT_EQ(hj["starts"][0]["stages"][0]["best_cost"].get<double>(), 2.5);
  EXPECT_EQ(hj["starts"][0]["stages"][1]["first_index"], 4);
  // compare finds it beside the gains file: data, figure and table.
  std::ostringstream out, err;
  ASSERT_EQ(RunCompareCommand(f.args, out, err), 0) << err.str();
  const fs::path o = f.args.out_dir;
  const Json j = ReadJsonFile((o / "comparison.json").string());
  ASSERT_EQ(j["convergence"].size(), 1u);
  EXPECT_EQ(j["convergence"][0]["file"], (f.dir / "history.csv").string());
  EXPECT_TRUE(fs::exists(o / "plots" / "set1_convergence.dat"));
  const std::string gp = Slurp(o / "plots" / "set1_convergence.gp");
  EXPECT_THAT(gp, HasSubstr("(($1==0 && $2==1) ? $5 : 1/0)"));
  EXPECT_THAT(gp, HasSubstr("with steps"));
  EXPECT_THAT(gp, HasSubstr("set yrange ["));  // fitted to the costs (ConvergenceAxis)
  const std::string md = Slurp(o / "report.md");
  EXPECT_THAT(md, HasSubstr("## Convergence of the tunes"));
  EXPECT_THAT(md, HasSubstr("| set1 | " + (f.dir / "history.csv").string() +
                            " | 0 | 1 | n/a | 4..5 | 1.8 |"));
  // A malformed history is bad input naming the file and the line.
  WriteText(f.dir / "history.csv", std::string(kHistory) + "1,0,2,95,abc,1,ok,0.1,1,0,0.009\n");
  try {
    ReadTuneHistory((f.dir / "history.csv").string());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("history.csv line 10 cost"));
  }
  WriteText(f.dir / "history.csv", "start,stage,index,cost\n");
  EXPECT_THROW(ReadTuneHistory((f.dir / "history.csv").string()), InputError);
}

}  // namespace
}  // namespace smctune
