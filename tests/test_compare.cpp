// `smctune compare` and the paper figures: report generation, JSON/Markdown agreement,
// determinism, plot data, bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/math.hpp"
#include "results/compare_report.hpp"
#include "results/json_io.hpp"
#include "results/plots.hpp"
#include "results/run_io.hpp"
#include "cli/cli_compare.hpp"

namespace smctune {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path MakeTempDir(const std::string& tag) {
  static int counter = 0;
  const fs::path p =
      fs::temp_directory_path() / ("smctune_compare_" + tag + "_" + std::to_string(::getpid()) +
                                   "_" + std::to_string(counter++));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteText(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

std::string Fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// A temporary directory with two short scenarios (0.5 s; one with the noisy paper-4.2
// reference) and a modified gain set carrying a "tuning" annotation.
struct Fixture {
  fs::path dir;
  std::string s41, s42, gains;
  CompareArgs args;

  explicit Fixture(const std::string& tag) : dir(MakeTempDir(tag)) {
    s41 = (dir / "short41.json").string();
    s42 = (dir / "short42.json").string();
    gains = (dir / "tuned.json").string();
    WriteText(s41, R"({"name": "short41", "duration": 0.5})");
    WriteText(s42, R"({"name": "short42", "duration": 0.5, "reference": {"type": "paper-eq58"},
                      "noise": {"eta": 1e-4, "seed": 3}})");
    Json g = GainSetToJson(PaperPreset(PaperController::kRbfdospnftsm));
    g["gains"]["k3"] = 150.0;
    g["gains"]["alpha2"] = 0.03;
    g["tuning"] = {
        {"checks", {{"all_passed", true}}},
        {"provenance", {{"pipeline", "GN_TEST_PIPE"}, {"evaluations", 4242}, {"seed", 77}}}};
    WriteText(gains, g.dump(2));
    args.gains_files = {gains};
    args.scenarios = {s41, s42 + ":atd", s42 + ":fd"};
    args.out_dir = (dir / "out").string();
  }
  ~Fixture() { fs::remove_all(dir); }
};

// Every string the report may print for a JSON number under j.
void CollectFormatted(const Json& j, std::set<std::string>& out) {
  if (j.is_object() || j.is_array()) {
    for (const Json& x : j) CollectFormatted(x, out);
    return;
  }
  if (!j.is_number()) return;
  out.insert(FormatJsonNumber(j));
  if (j.is_number_float()) {
    out.insert(Fmt(kPercentFormat, j.get<double>()));
    out.insert(Fmt(kMagnitudePercentFormat, j.get<double>()));
  }
}

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string c;
  std::getline(ss, c, '|');  // before the first bar
  while (std::getline(ss, c, '|')) {
    const auto b = c.find_first_not_of(' ');
    const auto e = c.find_last_not_of(' ');
    cells.push_back(b == std::string::npos ? "" : c.substr(b, e - b + 1));
  }
  return cells;
}

bool IsNumberCell(std::string c) {
  if (c.size() > 4 && c.substr(0, 2) == "**" && c.substr(c.size() - 2) == "**")
    c = c.substr(2, c.size() - 4);
  if (!c.empty() && c.back() == '%') c.pop_back();
  if (c.empty()) return false;
  char* end = nullptr;
  std::strtod(c.c_str(), &end);
  return *end == '\0';
}

std::string StripBold(std::string c) {
  if (c.size() > 4 && c.substr(0, 2) == "**") c = c.substr(2, c.size() - 4);
  return c;
}

std::vector<std::string> Lines(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string l;
  while (std::getline(ss, l)) out.push_back(l);
  return out;
}

// The comparison of the fixture computed in-process (no files).
Json ComputeComparison(const CompareArgs& a, std::string* md) {
  CompareData d = PrepareCompare(a);
  RunCompareSimulations(d);
  const Json j = ComparisonJson(d, PlotOutput{});
  *md = CompareReportMarkdown(j);
  return j;
}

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
  EXPECT_EQ(c["stiffness"]["variants"].size(), 3u);
  EXPECT_EQ(c["integrator_validity"]["variants"].size(), 3u);
  EXPECT_EQ(c["sample_rate_sensitivity"]["entries"].size(), 6u);  // ise, iae per variant
  EXPECT_EQ(c["all_passed"].get<bool>(),
            c["stiffness"]["pass"].get<bool>() && c["integrator_validity"]["pass"].get<bool>());
  EXPECT_TRUE(c["stiffness"]["pass"].get<bool>());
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
        return x.is_null() ? std::string(m == "arrival_time" ? "never" : "n/a")
                           : Fmt(kValueFormat, x.get<double>());
      };
      EXPECT_EQ(cells[1], value(row["paper"])) << *r;
      EXPECT_EQ(cells[2], value(row["sets"][0]["value"])) << *r;
      const Json& rel = row["sets"][0]["rel_change_pct"];
      EXPECT_EQ(cells[3], rel.is_null() ? "n/a" : Fmt(kPercentFormat, rel.get<double>())) << *r;
    }
  }
  // Sample-rate sensitivity and stiffness numbers appear as printed from the JSON.
  for (const Json& c : j["checks"]) {
    for (const Json& e : c["sample_rate_sensitivity"]["entries"]) {
      const std::string row =
          "| " + e["variant"].get<std::string>() + " | " + e["metric"].get<std::string>() + " | " +
          FormatJsonNumber(e["value"]) + " | " + FormatJsonNumber(e["value_half_ts"]) + " | " +
          Fmt(kPercentFormat, e["rel_change_pct"].get<double>()) + " |";
      EXPECT_THAT(md, HasSubstr(row));
    }
    for (const Json& s : c["stiffness"]["variants"])
      EXPECT_THAT(md, HasSubstr(FormatJsonNumber(s["observer_lambda_h"])));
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
                            FormatJsonNumber(t3["rows"][0]["paper_gains"]) + " | "));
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

TEST(ComparePlots, DataFilesHoldTheSimulatedSignals) {
  Fixture f("data");
  std::ostringstream out, err;
  ASSERT_EQ(RunCompareCommand(f.args, out, err), 0) << err.str();
  // set1 on short42:atd, simulated directly.
  ControllerConfig c = GainSetFromJson([&] {
    Json g = ReadJsonFile(f.gains);
    g.erase("tuning");
    return g;
  }());
  c.reference_filter = ReferenceFilter::kAtd;
  const Evaluation ev = Evaluate(c, LoadScenario(f.s42), SimOptions{}, true);
  ASSERT_TRUE(ev.sim.ok());
  const std::vector<std::size_t> rows = PlotDataRows(ev.trajectory.size());
  std::ifstream in(fs::path(f.args.out_dir) / "plots" / "short42_atd__set1.dat");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "# t x1 x2 r v xd e1 e2 u s d d_hat r_dot");
  std::vector<std::vector<double>> data;
  std::string line;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<double> v;
    double x;
    while (ss >> x) v.push_back(x);
    ASSERT_EQ(v.size(), kPlotColumns.size()) << line;
    data.push_back(v);
  }
  ASSERT_EQ(data.size(), rows.size());
  EXPECT_EQ(rows.front(), 0u);
  EXPECT_EQ(rows.back(), ev.trajectory.size() - 1);
  auto close = [](double a, double b) {
    return std::abs(a - b) <= 1e-8 * std::max(1.0, std::abs(b));
  };
  for (std::size_t k : {std::size_t{0}, std::size_t{37}, std::size_t{150}, data.size() - 1}) {
    const Sample& s = ev.trajectory[rows[k]];
    const std::vector<double>& d = data[k];
    EXPECT_TRUE(close(d[PlotColumn("t") - 1], s.t)) << k;
    EXPECT_TRUE(close(d[PlotColumn("x1") - 1], s.x1)) << k;
    EXPECT_TRUE(close(d[PlotColumn("x2") - 1], s.x2)) << k;
    EXPECT_TRUE(close(d[PlotColumn("r") - 1], s.r)) << k;
    EXPECT_TRUE(close(d[PlotColumn("xd") - 1], s.xd)) << k;
    EXPECT_TRUE(close(d[PlotColumn("u") - 1], s.u)) << k;
    EXPECT_TRUE(close(d[PlotColumn("s") - 1], s.s)) << k;
    EXPECT_TRUE(close(d[PlotColumn("d_hat") - 1], s.d_hat)) << k;
    EXPECT_TRUE(close(d[PlotColumn("e1") - 1], s.e1)) << k;
  }
}

TEST(ComparePlots, GnuplotRendersPngs) {
  if (!GnuplotOnPath()) GTEST_SKIP() << "gnuplot not on PATH";
  Fixture f("png");
  std::ostringstream out, err;
  ASSERT_EQ(RunCompareCommand(f.args, out, err), 0) << err.str();
  const Json j = ReadJsonFile((fs::path(f.args.out_dir) / "comparison.json").string());
  EXPECT_TRUE(j["plots"]["rendered"].get<bool>());
  int pngs = 0;
  for (const Json& fig : j["plots"]["figures"]) {
    ASSERT_TRUE(fig["png"].is_string()) << fig.dump();
    const std::string bytes = Slurp(fs::path(f.args.out_dir) / fig["png"].get<std::string>());
    ASSERT_GE(bytes.size(), 8u);
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_TRUE(fs::exists(fs::path(f.args.out_dir) / fig["svg"].get<std::string>()));
    ++pngs;
  }
  EXPECT_GE(pngs, 8);
  const std::string md = Slurp(fs::path(f.args.out_dir) / "report.md");
  EXPECT_THAT(md, HasSubstr("](plots/short41_angle.png)"));
  EXPECT_THAT(md, HasSubstr("![short42.json: tracking with (atd) and without (fd)"));
  EXPECT_THAT(md, HasSubstr("![short41.json: pendulum angle"));
}

TEST(ComparePlots, WithoutGnuplotWritesDataAndScripts) {
  const fs::path dir = MakeTempDir("nognuplot");
  const std::string old_path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", (dir / "empty").string().c_str(), 1);
  std::ostringstream log;
  PlotFigure fig;
  fig.name = "fig";
  fig.title = "a figure";
  fig.panels.push_back({"t (s)", "x_1 (rad)", {{"run.dat", "1", "2", "x1", "#000000"}}});
  const PlotOutput o = WritePlots(dir.string(), {{"run.dat", "# t x1\n0 1\n1 2\n"}}, {fig}, log);
  ::setenv("PATH", old_path.c_str(), 1);
  EXPECT_FALSE(o.gnuplot_found);
  EXPECT_TRUE(o.pngs.empty());
  EXPECT_EQ(log.str(), "gnuplot not found: wrote data and scripts to " + dir.string() +
                           "; install gnuplot-nox to render\n");
  EXPECT_TRUE(fs::exists(dir / "run.dat"));
  const std::string gp = Slurp(dir / "fig.gp");
  EXPECT_THAT(gp, HasSubstr("set terminal pngcairo size 1000,600"));
  EXPECT_THAT(gp, HasSubstr("set terminal svg"));
  EXPECT_THAT(gp, HasSubstr("set output \"fig.png\""));
  EXPECT_THAT(gp, HasSubstr("\"run.dat\" using 1:2 with lines"));
  EXPECT_THAT(gp, HasSubstr("set ylabel \"x_1 (rad)\""));
  fs::remove_all(dir);
}

// Bad input: one InputError naming the cause, and nothing written.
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

TEST(ComparePaperFigures, WritesFigures3To15) {
  const fs::path dir = MakeTempDir("paperfigs");
  std::ostringstream log;
  const PlotOutput o = WritePaperFigures(dir.string(), log);
  EXPECT_TRUE(o.failures.empty()) << log.str();
  for (const char* n :
       {"fig03_angle", "fig04_rate", "fig05_s", "fig06_phase", "fig07_u", "fig08_dhat",
        "fig09_angle_fd", "fig10_rate_fd", "fig11_angle_atd", "fig12_rate_atd", "fig13_s_atd",
        "fig14_phase_atd", "fig15_u_atd", "fig09_11_tracking"}) {
    EXPECT_TRUE(fs::exists(dir / "plots" / (std::string(n) + ".gp"))) << n;
    if (o.gnuplot_found) {
      EXPECT_TRUE(fs::exists(dir / "plots" / (std::string(n) + ".png"))) << n;
    }
  }
  // The five controllers are on figure 3.
  const std::string gp = Slurp(dir / "plots" / "fig03_angle.gp");
  for (PaperController pc : AllPaperControllers())
    EXPECT_THAT(gp, HasSubstr("paper-4.1_" + ToString(pc) + ".dat"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace smctune
