// `smctune compare` plots and the paper figures: data files hold the simulated signals,
// gnuplot renders, scripts without gnuplot.
#include "compare_test_util.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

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
  const std::vector<std::size_t> rows = PlotDataRows(ev.trajectory);
  std::ifstream in(fs::path(f.args.out_dir) / "plots" / "short42_atd__set1.dat");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "# t[s] x1[rad] x2[rad/s] r[rad] v[rad] xd[rad] e1[rad] e2[rad/s] u[N] s[rad] "
            "d[rad/s^2] d_hat[rad/s^2] r_dot[rad/s] e_r[rad] d_err[rad/s^2]");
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
    EXPECT_TRUE(close(d[PlotColumn("e_r") - 1], s.x1 - s.r)) << k;
    EXPECT_TRUE(close(d[PlotColumn("d_err") - 1], s.d_hat - s.d)) << k;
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
  EXPECT_THAT(md, HasSubstr("![short41.json: angle x1"));
}

TEST(ComparePlots, WithoutGnuplotWritesDataAndScripts) {
  const test_util::TempDir tmp("smctune_compare_nognuplot_");
  const fs::path& dir = tmp.path();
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
  EXPECT_THAT(gp, HasSubstr("set output 'fig.png'"));
  EXPECT_THAT(gp, HasSubstr("'run.dat' using 1:2 with lines"));
  EXPECT_THAT(gp, HasSubstr("set ylabel 'x_1 (rad)'"));
}

TEST(ComparePlots, MinMaxDecimationKeepsEveryExtremeInTimeOrder) {
  // Three columns: time, a noisy signal with a spike in the middle of a bin, and a sawtooth.
  const std::size_t n = 5000;
  std::vector<std::vector<double>> cols(3, std::vector<double>(n));
  unsigned state = 12345;
  for (std::size_t k = 0; k < n; ++k) {
    state = state * 1103515245u + 12345u;
    cols[0][k] = 1e-3 * static_cast<double>(k);
    cols[1][k] = static_cast<double>((state >> 8) % 1000) / 1000.0 - 0.5;
    cols[2][k] = static_cast<double>(k % 37);
  }
  cols[1][2345] = 5673.0;   // the peak, off the bin grid
  cols[1][4001] = -5554.0;  // and a trough
  const std::vector<std::size_t> rows = MinMaxRows(cols, 100, 16);
  EXPECT_TRUE(std::is_sorted(rows.begin(), rows.end()));
  EXPECT_EQ(std::adjacent_find(rows.begin(), rows.end()), rows.end()) << "duplicates";
  EXPECT_EQ(rows.front(), 0u);
  EXPECT_EQ(rows.back(), n - 1);
  EXPECT_LT(rows.size(), n / 2) << "it decimates";
  for (std::size_t c = 1; c < 3; ++c) {
    double kmax = -1e300, kmin = 1e300;
    for (std::size_t r : rows) {
      kmax = std::max(kmax, cols[c][r]);
      kmin = std::min(kmin, cols[c][r]);
    }
    EXPECT_EQ(kmax, *std::max_element(cols[c].begin(), cols[c].end())) << c;
    EXPECT_EQ(kmin, *std::min_element(cols[c].begin(), cols[c].end())) << c;
  }
  // Every bin keeps its own extremes too (the envelope, not only the global ones).
  for (std::size_t b = 100; b < n; b += 16) {
    const std::size_t e = std::min(n, b + 16);
    const auto mx = std::max_element(cols[1].begin() + b, cols[1].begin() + e) - cols[1].begin();
    EXPECT_TRUE(std::binary_search(rows.begin(), rows.end(), static_cast<std::size_t>(mx))) << b;
  }
}

TEST(ComparePlots, PlottedPeakIsTheTablesUMax) {
  Fixture f("peak");
  std::ostringstream out, err;
  ASSERT_EQ(RunCompareCommand(f.args, out, err), 0) << err.str();
  const Json j = ReadJsonFile((fs::path(f.args.out_dir) / "comparison.json").string());
  for (const Json& v : j["variants"])
    for (const Json& run : v["runs"]) {
      const std::string file =
          v["slug"].get<std::string>() + "__" + run["set"].get<std::string>() + ".dat";
      std::ifstream in(fs::path(f.args.out_dir) / "plots" / file);
      std::string line;
      std::getline(in, line);
      double peak = 0.0;
      std::size_t nrows = 0;
      while (std::getline(in, line)) {
        std::stringstream ss(line);
        std::vector<double> x;
        double y;
        while (ss >> y) x.push_back(y);
        peak = std::max(peak, std::abs(x[PlotColumn("u") - 1]));
        ++nrows;
      }
      const double u_max = run["metrics"]["u_max"].get<double>();
      EXPECT_NEAR(peak, u_max, 1e-8 * u_max) << file;
      EXPECT_LT(nrows, 500u) << file << ": 500 instants, decimated";
    }
}

TEST(ComparePlots, FiguresThatShowTheDifference) {
  Fixture f("difffigs");
  std::ostringstream out, err;
  ASSERT_EQ(RunCompareCommand(f.args, out, err), 0) << err.str();
  const fs::path p = fs::path(f.args.out_dir) / "plots";
  const std::string abs_e = Slurp(p / "short41_abs_e.gp");
  EXPECT_THAT(abs_e, HasSubstr("set logscale y"));
  EXPECT_THAT(abs_e, HasSubstr("abs($" + std::to_string(PlotColumn("e_r"))));
  const std::string tr = Slurp(p / "short41_transient.gp");
  // Zoom: 1.5 x the latest arrival, within [0.1, 1] s and the 0.5 s duration.
  EXPECT_THAT(tr, HasSubstr("set xrange [0:"));
  const std::string diff = Slurp(p / "short41_diff.gp");
  EXPECT_THAT(diff, HasSubstr("'short41__set1-minus-paper.dat' using 1:2"));
  EXPECT_THAT(diff, HasSubstr("'short41__set1-minus-paper.dat' using 1:3"));
  // Margins: the y range is padded, so a peak is not drawn on the frame.
  EXPECT_THAT(Slurp(p / "short41_u.gp"),
              HasSubstr("set offsets graph 0, graph 0, graph 0.06, graph 0.06"));
  // Coinciding lines: the paper's line solid and widest, the set's dashed and narrower.
  const std::string u = Slurp(p / "short41_u.gp");
  EXPECT_THAT(u, HasSubstr("lw " + FormatNumber("%g", PlotWidth(0)) + " dt 1 "));
  EXPECT_THAT(u, HasSubstr("lw " + FormatNumber("%g", PlotWidth(1)) + " dt 2 "));
  EXPECT_GT(PlotWidth(0), PlotWidth(1));
  // The difference file holds set minus paper at the same instants.
  std::ifstream in(p / "short41__set1-minus-paper.dat");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "# t[s] de_r[rad] du[N]");
}

TEST(ComparePlots, ControlCharactersNeverReachAScriptRaw) {
  // Single-quoted: backslashes and double quotes are literal, a single quote is doubled.
  EXPECT_EQ(GnuplotQuote("a\"b\\c'd"), "'a\"b\\c''d'");
  EXPECT_EQ(GnuplotQuote("x\ny\tz\x01\x7f"), "'x\\ny\\tz\\x01\\x7f'");
  EXPECT_EQ(GnuplotQuote("`touch p` $(touch q) @m"), "'`touch p` $(touch q) @m'");
  const test_util::TempDir tmp("smctune_compare_inject_");
  const fs::path& dir = tmp.path();
  const std::string pwned = (dir / "pwned").string();
  PlotFigure fig;
  fig.name = "fig";
  fig.title = "t\"\nsystem \"touch " + pwned + "\"\n#\r\x01\x1b";
  fig.panels.push_back({"t (s)", "x\ny", {{"run.dat", "1", "2", "leg\nend\x02", "#000000"}}});
  const std::string gp = GnuplotScript(fig);
  for (char ch : gp) {
    const auto u = static_cast<unsigned char>(ch);
    EXPECT_TRUE(ch == '\n' || (u >= 0x20 && u != 0x7f)) << static_cast<int>(u);
  }
  EXPECT_THAT(gp, Not(HasSubstr("\nsystem")));
  if (GnuplotOnPath()) {
    std::ostringstream log;
    const PlotOutput o = WritePlots(dir.string(), {{"run.dat", "# t x\n0 1\n1 2\n"}}, {fig}, log);
    EXPECT_TRUE(o.failures.empty()) << o.failures[0];
    EXPECT_FALSE(fs::exists(pwned)) << "the title was executed";
  }
}

TEST(ComparePlots, AGainsFileNameWithANewlineIsEscapedEverywhere) {
  if (!GnuplotOnPath()) GTEST_SKIP() << "gnuplot not on PATH";
  Fixture f("newline");
  // gnuplot runs inside the plots directory: a raw newline would create plots/pwned.
  const fs::path odd = f.dir / "x\nsystem \"touch pwned\"\n\x01.json";
  fs::copy_file(f.gains, odd);
  f.args.gains_files = {odd.string()};
  f.args.scenarios = {f.s41};
  std::ostringstream out, err;
  ASSERT_EQ(RunCompareCommand(f.args, out, err), 0) << err.str();
  const fs::path plots = fs::path(f.args.out_dir) / "plots";
  EXPECT_FALSE(fs::exists(plots / "pwned")) << "a file name was executed by gnuplot";
  EXPECT_THAT(Slurp(plots / "short41_u.gp"),
              HasSubstr("set1 (x\\nsystem \"touch pwned\"\\n\\x01.json)"));
  const std::string md = Slurp(fs::path(f.args.out_dir) / "report.md");
  EXPECT_THAT(md, HasSubstr("set1 (x\\nsystem \"touch pwned\"\\n\\x01.json)"));
  EXPECT_EQ(Lines(md)[0], "# Tuned gains vs the paper's gains");
}

TEST(ComparePlots, BackquotesAndDollarsInAFileNameRunNothing) {
  if (!GnuplotOnPath()) GTEST_SKIP() << "gnuplot not on PATH";
  Fixture f("backquote");
  // gnuplot runs inside the plots directory; gnuplot 5.4 runs a backquoted command inside a
  // double-quoted string, and '' ends nothing in a single-quoted one.
  const fs::path odd = f.dir / "g`touch PWNED1`$(touch PWNED2)'x'`touch PWNED3`.json";
  fs::copy_file(f.gains, odd);
  f.args.gains_files = {odd.string()};
  f.args.scenarios = {f.s41};
  std::ostringstream out, err;
  ASSERT_EQ(RunCompareCommand(f.args, out, err), 0) << err.str();
  const fs::path plots = fs::path(f.args.out_dir) / "plots";
  for (const char* p : {"PWNED1", "PWNED2", "PWNED3"}) {
    EXPECT_FALSE(fs::exists(plots / p)) << p << ": a file name was executed by gnuplot";
    EXPECT_FALSE(fs::exists(f.dir / p)) << p;
    EXPECT_FALSE(fs::exists(fs::current_path() / p)) << p;
  }
  EXPECT_TRUE(fs::exists(plots / "short41_u.png"));
  EXPECT_THAT(Slurp(plots / "short41_u.gp"),
              HasSubstr("set1 (g`touch PWNED1`$(touch PWNED2)''x''`touch PWNED3`.json)"));
}

TEST(ComparePaperFigures, WritesFigures3To15) {
  const test_util::TempDir tmp("smctune_compare_paperfigs_");
  const fs::path& dir = tmp.path();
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
}

}  // namespace
}  // namespace smctune
