// `smctune compare`: report generation, JSON/Markdown agreement, determinism, bad input.
// The plots and paper figures are in test_compare_plots.cpp.
#include "compare_test_util.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;

TEST(CompareVariants, ParsesNameAndFilter) {
  const CompareVariant a = ParseCompareVariant("paper-4.2:atd");
  EXPECT_EQ(a.scenario_arg, "paper-4.2");
  ASSERT_TRUE(a.filter.has_value());
  EXPECT_EQ(*a.filter, ReferenceFilter::kAtd);
  EXPECT_EQ(a.slug, "paper-4.2_atd");
  const CompareVariant b = ParseCompareVariant("paper-4.1");
  EXPECT_FALSE(b.filter.has_value());
  EXPECT_EQ(b.slug, "paper-4.1");
  EXPECT_THROW(ParseCompareVariant("paper-4.2:xyz"), InputError);
  EXPECT_THROW(ParseCompareVariant("no-such-scenario"), InputError);
  EXPECT_EQ(DefaultCompareVariants(),
            (std::vector<std::string>{"paper-4.1", "paper-4.2:atd", "paper-4.2:fd"}));
}

TEST(CompareVariants, PaperSetFollowsTheFirstSet) {
  EXPECT_EQ(PaperSetFor(PaperPreset(PaperController::kNftsm)).name, "NFTSM");
  ControllerConfig custom = PaperPreset(PaperController::kNtsm);
  custom.name = "custom";
  EXPECT_EQ(PaperSetFor(custom).name, "RBFDOSPNFTSM");
}

TEST(CompareReport, TablesHoldEveryMetricForEverySet) {
  Fixture f("tables");
  std::string md;
  const Json j = ComputeComparison(f.args, &md);
  ASSERT_EQ(j["sets"].size(), 2u);
  EXPECT_EQ(j["sets"][0]["id"], "paper");
  EXPECT_EQ(j["sets"][1]["file"], f.gains);
  ASSERT_EQ(j["variants"].size(), 3u);
  EXPECT_EQ(j["variants"][1]["filter"], "atd");
  EXPECT_EQ(j["variants"][2]["runs"][1]["reference_filter"], "fd");
  for (const Json& v : j["variants"]) {
    std::set<std::string> names;
    for (const Json& row : v["metrics_table"]) names.insert(row["metric"].get<std::string>());
    for (const std::string& m : MetricNames()) EXPECT_TRUE(names.count(m)) << m;  // observer
    for (const Json& row : v["metrics_table"]) {
      const Json& p = row["paper"];
      const Json& cell = row["sets"][0];
      if (p.is_number() && cell["value"].is_number() && p.get<double>() != 0.0) {
        EXPECT_NEAR(
            cell["rel_change_pct"].get<double>(),
            100.0 * (cell["value"].get<double>() - p.get<double>()) / std::abs(p.get<double>()),
            1e-9);
      }
    }
  }
  // The modified gains are flagged in the side-by-side table.
  bool k3 = false;
  for (const Json& row : j["gains"]["rows"])
    if (row["key"] == "gains.k3") {
      k3 = true;
      EXPECT_EQ(row["paper"], 100.0);
      EXPECT_EQ(row["sets"][0]["value"], 150.0);
      EXPECT_TRUE(row["sets"][0]["changed"].get<bool>());
    }
  EXPECT_TRUE(k3);
  EXPECT_THAT(md, HasSubstr("| gains.k3 | 100 | **150** |"));
  // Checks computed here, and the file's annotation.
  ASSERT_EQ(j["checks"].size(), 2u);
  const Json& c = j["checks"][1];
  ASSERT_EQ(c["variants"].size(), 3u);
  bool stiff = true, valid = true;
  for (const Json& v : c["variants"]) {
    // Each variant's reports in the one form of results/checks_json.hpp, read back whole.
    const StiffnessReport st = StiffnessFromJson(v["stiffness"], "stiffness");
    const ValidityReport iv = ValidityFromJson(v["integrator_validity"], "integrator_validity");
    EXPECT_EQ(SensitivityFromJson(v["sample_rate_sensitivity"], "sensitivity").size(), 2u);
    EXPECT_EQ(st.margin, kCompareStiffnessMargin);
    EXPECT_EQ(iv.metrics, CompareValidityMetrics());
    EXPECT_NEAR(iv.tolerance, kCompareValidityTolerance, 1e-17);
    stiff = stiff && st.pass;
    valid = valid && iv.pass;
  }
  EXPECT_EQ(c["stiffness_pass"].get<bool>(), stiff);
  EXPECT_EQ(c["validity_pass"].get<bool>(), valid);
  EXPECT_EQ(c["all_passed"].get<bool>(), stiff && valid);
  EXPECT_TRUE(stiff);
  EXPECT_EQ(c["tuning"]["pipeline"], "GN_TEST_PIPE");
  EXPECT_EQ(c["tuning"]["evaluations"], 4242);
  EXPECT_TRUE(j["checks"][0]["tuning"].is_null());
  EXPECT_THAT(md, HasSubstr("| set1 | pass | "));
  EXPECT_THAT(md, HasSubstr("| true | GN_TEST_PIPE | 4242 | 77 |"));
}

TEST(CompareReport, EveryNumberInTheMarkdownComesFromTheJson) {
  Fixture f("numbers");
  std::string md;
  const Json j = ComputeComparison(f.args, &md);
  std::set<std::string> formatted;
  CollectFormatted(j, formatted);
  // Markdown -> JSON: every numeric table cell is a formatted JSON number.
  int numeric_cells = 0;
  for (const std::string& line : Lines(md)) {
    if (line.empty() || line[0] != '|' || line.find("---") != std::string::npos) continue;
    for (const std::string& cell : Cells(line)) {
      if (!IsNumberCell(cell)) continue;
      ++numeric_cells;
      EXPECT_TRUE(formatted.count(StripBold(cell))) << "cell " << cell << " in: " << line;
    }
  }
  EXPECT_GT(numeric_cells, 150);
  // JSON -> Markdown: each metric row shows exactly the JSON values, in the JSON's format.
  const std::vector<std::string> lines = Lines(md);
  for (const Json& v : j["variants"]) {
    const std::string head = "## Scenario " + v["variant"].get<std::string>();
    auto it = std::find(lines.begin(), lines.end(), head);
    ASSERT_NE(it, lines.end()) << head;
    for (const Json& row : v["metrics_table"]) {
      const std::string m = row["metric"].get<std::string>();
      auto r = std::find_if(it, lines.end(),
                            [&](const std::string& l) { return l.rfind("| " + m + " |", 0) == 0; });
      ASSERT_NE(r, lines.end()) << m;
      const std::vector<std::string> cells = Cells(*r);
      ASSERT_EQ(cells.size(), 4u) << *r;
      auto value = [&](const Json& x) {
        return x.is_null() ? std::string(MayNeverHappen(MetricByName(m).fold) ? "never" : "n/a")
                           : FormatTableNumber(x);
      };
      EXPECT_EQ(cells[1], value(row["paper"])) << *r;
      EXPECT_EQ(cells[2], value(row["sets"][0]["value"])) << *r;
      const Json& rel = row["sets"][0]["rel_change_pct"];
      EXPECT_EQ(cells[3], rel.is_null() ? "n/a" : FormatPercent(rel.get<double>())) << *r;
    }
  }
  // Sample-rate sensitivity and stiffness numbers appear as printed from the JSON.
  for (const Json& c : j["checks"]) {
    for (const Json& v : c["variants"]) {
      for (const Json& e : v["sample_rate_sensitivity"]) {
        const std::string row =
            "| " + v["variant"].get<std::string>() + " | " + e["metric"].get<std::string>() +
            " | " + FormatTableNumber(e["value"]) + " | " + FormatTableNumber(e["value_half_ts"]) +
            " | " + FormatPercent(e["rel_change_pct"].get<double>()) + " |";
        EXPECT_THAT(md, HasSubstr(row));
      }
      const Json& s = v["stiffness"];
      EXPECT_THAT(md, HasSubstr("| " + v["variant"].get<std::string>() + " | " +
                                FormatTableNumber(s["rk4_step"]) + " | " +
                                FormatTableNumber(s["observer_max_abs_lambda_h"]) + " | " +
                                FormatTableNumber(s["differentiator_max_abs_lambda_h"]) + " | "));
    }
  }
}

TEST(CompareReport, PaperTable3BesideTheRegeneratedValues) {
  Fixture f("table3");
  f.args.scenarios = {"paper-4.1"};
  std::string md;
  const Json j = ComputeComparison(f.args, &md);
  ASSERT_TRUE(j["variants"][0].contains("paper_table3"));
  const Json& t3 = j["variants"][0]["paper_table3"];
  EXPECT_EQ(t3["controller"], "RBFDOSPNFTSM");
  EXPECT_EQ(t3["rows"][0]["metric"], "ise");
  EXPECT_DOUBLE_EQ(t3["rows"][0]["table3"].get<double>(), 1.5375e-04);
  EXPECT_DOUBLE_EQ(t3["rows"][1]["table3"].get<double>(), 0.0050);
  // Table 2 gains reproduce Table 3 (docs/spec.md section 12) within a few percent.
  EXPECT_LT(std::abs(t3["rows"][0]["diff_pct"].get<double>()), 5.0);
  EXPECT_THAT(md, HasSubstr("the paper's Table 3 beside the regenerated values"));
  EXPECT_THAT(md, HasSubstr("| ise | 0.00015375 | " +
                            FormatTableNumber(t3["rows"][0]["paper_gains"]) + " | "));
  EXPECT_THAT(md, HasSubstr("| iae | 0.005 | "));
  // Short scenario files are not the built-in paper-4.1: no Table 3 block.
  Fixture g("table3b");
  std::string md2;
  const Json j2 = ComputeComparison(g.args, &md2);
  EXPECT_FALSE(j2["variants"][0].contains("paper_table3"));
}

TEST(CompareReport, WritesFilesAndIsDeterministic) {
  Fixture f("determinism");
  std::ostringstream out, err;
  ASSERT_EQ(RunCompareCommand(f.args, out, err), 0) << err.str();
  const fs::path o = f.args.out_dir;
  const std::string md1 = Slurp(o / "report.md"), js1 = Slurp(o / "comparison.json");
  ASSERT_FALSE(md1.empty());
  ASSERT_FALSE(js1.empty());
  // report.md is CompareReportMarkdown of comparison.json, byte for byte.
  EXPECT_EQ(CompareReportMarkdown(ReadJsonFile((o / "comparison.json").string())), md1);
  EXPECT_EQ(md1.find(f.dir.string() + "/out"), std::string::npos) << "no output paths";
  std::ostringstream out2, err2;
  f.args.force = true;  // a second run into the same folder replaces it (cli/study_dir.hpp)
  ASSERT_EQ(RunCompareCommand(f.args, out2, err2), 0) << err2.str();
  EXPECT_EQ(Slurp(o / "report.md"), md1);
  EXPECT_EQ(Slurp(o / "comparison.json"), js1);
  // One data file per run and one script per figure.
  EXPECT_TRUE(fs::exists(o / "plots" / "short41__paper.dat"));
  EXPECT_TRUE(fs::exists(o / "plots" / "short42_atd__set1.dat"));
  for (const char* n : {"short41_angle", "short41_rate", "short41_s", "short41_u", "short41_phase",
                        "short41_dhat", "short42_fd_angle", "short42_tracking_atd_vs_fd"})
    EXPECT_TRUE(fs::exists(o / "plots" / (std::string(n) + ".gp"))) << n;
  // No temporaries left behind.
  for (const auto& e : fs::recursive_directory_iterator(o))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

void ExpectFailsWritingNothing(const CompareArgs& a, const std::string& needle) {
  std::ostringstream out, err;
  try {
    RunCompareCommand(a, out, err);
    ADD_FAILURE() << "no error for " << needle;
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(needle));
  }
  EXPECT_TRUE(!fs::exists(a.out_dir) || fs::is_empty(a.out_dir)) << a.out_dir;
}

TEST(CompareInput, MissingGainsFileFailsNamingItAndWritesNothing) {
  Fixture f("missing");
  CompareArgs a = f.args;
  a.gains_files = {f.gains, (f.dir / "nope.json").string()};
  ExpectFailsWritingNothing(a, (f.dir / "nope.json").string());
}

TEST(CompareInput, MalformedGainsFileFailsNamingItAndWritesNothing) {
  Fixture f("malformed");
  const std::string bad = (f.dir / "bad.json").string();
  WriteText(bad, "{\"controller\": \"RBFDOSPNFTSM\", \"gains\": {\"k3\": ");
  CompareArgs a = f.args;
  a.gains_files = {bad};
  ExpectFailsWritingNothing(a, bad);
  // Valid JSON, invalid gain set.
  WriteText(bad, R"({"controller": "RBFDOSPNFTSM", "gains": {"c2": 1.5}})");
  ExpectFailsWritingNothing(a, bad);
}

TEST(CompareInput, UnknownScenarioOrFilterWritesNothing) {
  Fixture f("scenario");
  CompareArgs a = f.args;
  a.scenarios = {"paper-4.1", "paper-4.2:xyz"};
  ExpectFailsWritingNothing(a, "xyz");
  a.scenarios = {"paper-9.9"};
  ExpectFailsWritingNothing(a, "paper-9.9");
  a.scenarios = {"paper-4.1", "paper-4.1"};
  ExpectFailsWritingNothing(a, "given twice");
  a.scenarios = {};
  a.gains_files = {};
  ExpectFailsWritingNothing(a, "--gains");
}

TEST(CompareInput, UnwritableOutputDirectory) {
  Fixture f("unwritable");
  WriteText(f.dir / "file", "x");
  CompareArgs a = f.args;
  a.out_dir = (f.dir / "file" / "out").string();
  std::ostringstream out, err;
  EXPECT_THROW(RunCompareCommand(a, out, err), InputError);
  EXPECT_FALSE(fs::exists(a.out_dir));
}

#ifdef SMCTUNE_EXE
TEST(CompareCli, BadInputExitsWithCode2AndOneLine) {
  Fixture f("cli");
  const fs::path e = f.dir / "stderr.txt";
  const std::string cmd = std::string(SMCTUNE_EXE) + " compare --gains " +
                          (f.dir / "nope.json").string() + " --out " + (f.dir / "cliout").string() +
                          " >/dev/null 2>" + e.string();
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 2);
  const std::string msg = Slurp(e);
  EXPECT_THAT(msg, HasSubstr("nope.json"));
  EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 1) << msg;
  EXPECT_FALSE(fs::exists(f.dir / "cliout"));
}
#endif

}  // namespace
}  // namespace smctune
