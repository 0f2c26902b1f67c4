// A scenario's units (core/units.hpp): read over the plant type's defaults, written and read
// back, refused by name when bad, and spoken by every data-file header, plot axis and report
// label (results/plots.hpp, results/html_report.hpp).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cli_test_util.hpp"
#include "core/scenario.hpp"
#include "core/simulator.hpp"
#include "results/html_report.hpp"
#include "results/json_io.hpp"
#include "results/plots.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

const char* kSpring = R"({"plant": {"type": "expression", "parameters": {"k": 4, "c": 0.5},
    "f": "-k*x1 - c*x2", "b": "1"})";

Scenario Spring(const std::string& extra = "") {
  return ScenarioFromJson(Json::parse(std::string(kSpring) + extra + "}"));
}

std::string UnitsError(const std::string& units) {
  try {
    (void)Spring(R"(, "units": )" + units);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ScenarioUnits, DefaultsFollowThePlantTypeAndX2FollowsX1) {
  EXPECT_EQ(BuiltinScenario("paper-4.1").units, SignalUnits::Pendulum());
  EXPECT_EQ(ScenarioFromJson(Json::object()).units, SignalUnits::Pendulum());
  EXPECT_EQ(Spring().units, SignalUnits::Undeclared());
  EXPECT_EQ(Spring().units.x1_unit, "");
  EXPECT_EQ(Spring().units.DUnit(), "");

  const Scenario m = Spring(R"(, "units": {"x1": "m", "u": "N", "x1_name": "position x1"})");
  EXPECT_EQ(m.units.x1_unit, "m");
  EXPECT_EQ(m.units.x2_unit, "m/s");  // follows x1 over t
  EXPECT_EQ(m.units.DUnit(), "m/s^2");
  EXPECT_EQ(m.units.x1_name, "position x1");
  EXPECT_EQ(m.units.x2_name, "x2");  // undeclared names stay
  const Scenario own = Spring(R"(, "units": {"x1": "deg", "x2": "rpm", "t": "ms"})");
  EXPECT_EQ(own.units.x2_unit, "rpm");
  EXPECT_EQ(own.units.DUnit(), "rpm/ms");
  EXPECT_EQ(BuiltinScenario("paper-4.1").units.DUnit(), "rad/s^2");

  // Written in full and read back as itself.
  const Json j = ScenarioToJson(m);
  EXPECT_EQ(j["units"]["x2"], "m/s");
  EXPECT_EQ(ScenarioFromJson(j).units, m.units);
  EXPECT_EQ(SignalUnitsOf(j), m.units);
  EXPECT_EQ(SignalUnitsOf(nullptr), SignalUnits::Pendulum());
}

TEST(ScenarioUnits, BadUnitsAreRefusedByName) {
  EXPECT_THAT(UnitsError(R"({"x3": "m"})"), HasSubstr("scenario.units.x3 is not a known key"));
  EXPECT_THAT(UnitsError(R"({"x1": 1})"), HasSubstr("scenario.units.x1 must be a string"));
  EXPECT_THAT(UnitsError(R"({"u": "N\u0007"})"),
              HasSubstr("scenario.units.u holds a control character (byte 7)"));
  EXPECT_THAT(UnitsError(R"({"x1_name": ""})"),
              HasSubstr("scenario.units.x1_name is empty (a signal needs a name)"));
  EXPECT_THAT(UnitsError("{\"t\": \"" + std::string(65, 's') + "\"}"),
              HasSubstr("scenario.units.t is 65 bytes long, at most 64"));
  EXPECT_THAT(UnitsError(R"("m")"), HasSubstr("scenario.units must be an object"));
}

TEST(ScenarioUnits, HeadersAxesAndReportLabelsSpeakTheScenariosUnits) {
  const SignalUnits m = Spring(R"(, "units": {"x1": "m", "u": "V"})").units;
  Sample s;
  s.t = 0.0;
  const std::string dat = PlotDataText({s}, m);
  EXPECT_THAT(dat, HasSubstr("t[s] x1[m] x2[m/s] r[m]"));
  EXPECT_THAT(dat, HasSubstr("u[V]"));
  EXPECT_THAT(dat, HasSubstr("d[m/s^2]"));
  EXPECT_THAT(PlotDataText({s}, SignalUnits::Undeclared()), HasSubstr("x1[] x2[]"));
  EXPECT_THAT(PlotDataText({s}, SignalUnits::Pendulum()), HasSubstr("x1[rad] x2[rad/s]"));
  EXPECT_THAT(PlotDifferenceText({s}, {s}, m), HasSubstr("t[s] de_r[m] du[V]"));

  PlotRun run{"set", "set.dat", true, "", m};
  const std::vector<PlotFigure> figs = StandardFigures("x", "spring", {run}, {});
  std::vector<std::string> labels;
  for (const PlotFigure& f : figs)
    for (const PlotPanel& p : f.panels) labels.push_back(p.ylabel);
  EXPECT_THAT(labels, ::testing::IsSupersetOf(
                          {"x_1 (m)", "x_2 (m/s)", "u (V)", "d, d_{hat} (m/s^2)", "e_2 (m/s)"}));
  EXPECT_EQ(figs.at(0).panels.at(0).xlabel, "t (s)");
  EXPECT_THAT(figs.at(0).title, HasSubstr("x1 and reference"));
  run.units = SignalUnits::Undeclared();
  EXPECT_EQ(StandardFigures("x", "spring", {run}, {"u"}).at(0).panels.at(0).ylabel, "u");
  EXPECT_EQ(TrackingFigure("t", "spring", {run}).panels.at(0).ylabel, "x_1");

  const SignalLabels L = SignalLabelsOf(ScenarioToJson(Spring(R"(, "units": {"x1": "m"})")));
  EXPECT_EQ(SignalLabels::Axis(L.x1_name, L.x1_unit), "x1 (m)");
  EXPECT_EQ(SignalLabels::Axis(L.u_name, L.u_unit), "input u");
}

// The shipped mass-spring example end to end: a plant in metres with a step reference, its
// ensemble's base named relative to the ensemble file, and every output in its units.
class UnitsCli : public cli_test::TempDirTest {
 public:
  UnitsCli() : TempDirTest("smctune_units_") {}
};

TEST_F(UnitsCli, TheMassSpringExampleSpeaksItsUnitsEndToEnd) {
  const std::string ex = std::string(SMCTUNE_SOURCE_DIR) + "/examples/";
  const std::string sc = ex + "plants/mass-spring-scenario.json";
  const cli_test::CmdResult sim = cli_test::Smctune("simulate --scenario " + sc +
                                                        " --controller SPNFTSM --reference-filter "
                                                        "none --duration 0.6",
                                                    tmp_);
  ASSERT_EQ(sim.code, 0) << sim.err;
  EXPECT_THAT(sim.out, HasSubstr("| arrival_time | never (band 0.001 m) |"));  // step at 0.5 s

  Write("gains.json", R"({"controller": "SPNFTSM"})");
  const std::string gains = (tmp_ / "gains.json").string();
  const cli_test::CmdResult cmp = cli_test::Smctune(
      "compare --gains " + gains + " --scenario " + sc + ":none --out " + (tmp_ / "c").string(),
      tmp_);
  ASSERT_EQ(cmp.code, 0) << cmp.err;
  EXPECT_THAT(cli_test::Slurp(tmp_ / "c" / "plots" / "mass-spring-scenario_none__paper.dat"),
              HasSubstr("# t[s] x1[m] x2[m/s]"));
  EXPECT_THAT(cli_test::Slurp(tmp_ / "c" / "plots" / "mass-spring-scenario_none_angle.gp"),
              HasSubstr("set ylabel 'x_1 (m)'"));

  const cli_test::CmdResult val = cli_test::Smctune(
      "validate --gains " + gains + " --ensemble " + ex + "ensembles/mass-spring-robust.json" +
          " --first 1000 --samples 8 --out " + (tmp_ / "v").string(),
      tmp_);
  ASSERT_EQ(val.code, 0) << val.err;
  std::string scripts;
  for (const auto& f : fs::directory_iterator(tmp_ / "v" / "plots"))
    if (f.path().extension() == ".gp") scripts += cli_test::Slurp(f.path());
  EXPECT_THAT(scripts, HasSubstr("IAE (m s)"));
  EXPECT_THAT(scripts, ::testing::Not(HasSubstr("rad")));
}

}  // namespace
}  // namespace smctune
