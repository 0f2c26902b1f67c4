// `smctune compare` plots and the paper figures: data files hold the simulated signals,
// gnuplot renders, scripts without gnuplot.
#include "compare_test_util.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;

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
