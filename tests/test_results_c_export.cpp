// Tests of `smctune export`'s generator (results/c_export.hpp): the generated C compiles with
// the system C compiler under -std=c99 -Wall -Wextra -Werror -pedantic, and its replay of a
// discrete-realisation run's trajectory.csv reproduces the simulator's command u_cmd for every
// paper controller, reference filter and plant kind with noise, sensor noise, delay and an input
// limit on; the float export closes the loop with a plant in a small harness (dlopen), and its
// IAE is compared with the double export's. Bad structures are refused naming the field.
#include <dlfcn.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/actuator.hpp"
#include "core/reference.hpp"
#include "core/scenario.hpp"
#include "core/sensor.hpp"
#include "core/simulator.hpp"
#include "objectives/evaluate.hpp"
#include "results/c_export.hpp"
#include "results/c_expression.hpp"
#include "results/run_io.hpp"
#include "temp_dir.hpp"

namespace smctune {
namespace {

namespace fs = std::filesystem;

void WriteText(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

int Shell(const std::string& cmd) { return std::system(cmd.c_str()); }

// The system C compiler with the export's warning contract.
const char* kCFlags = "-std=c99 -Wall -Wextra -Werror -pedantic -O2";

Scenario Noisy(const std::string& base) {
  Scenario sc = LoadScenario(base);
  sc.noise_eta = 1e-4;  // reference noise (paper-4.2's)
  sc.sensor.noise = {SensorNoiseKind::kUniform, 1e-4, 1e-3, 3};
  sc.actuator.delay = 1;
  sc.actuator.u_limit = 40.0;
  return sc;
}

struct ReplayResult {
  long rows = 0;
  double max_rel = 0.0;  // max |u_c - u_cmd| / |u_cmd| (0 where both are 0)
  bool compiled = false;
};

// Simulates c (discrete) on sc, exports it, compiles replay.c with cc, replays trajectory.csv.
ReplayResult ExportAndReplay(ControllerConfig c, const Scenario& sc, const std::string& tag) {
  c.realisation = Realisation::kDiscrete;
  TrajectoryRecorder rec;
  const SimResult res = Simulate(c, sc, SimOptions{}, &rec);
  EXPECT_TRUE(res.ok()) << tag << ": " << res.message;
  const test_util::TempDir tmp("smctune_cexport_" + tag + "_");
  const fs::path& dir = tmp.path();
  WriteText(dir / "trajectory.csv", TrajectoryCsv(rec.samples));
  CExportOptions o;
  o.prefix = "ctl";
  o.gains_label = tag;
  o.scenario_label = sc.name;
  const CExportFiles f = ExportController(c, sc, o);
  WriteText(dir / "ctl.h", f.header);
  WriteText(dir / "ctl.c", f.source);
  WriteText(dir / "replay.c", f.replay);
  ReplayResult out;
  const std::string d = dir.string();
  out.compiled =
      Shell("cd " + d + " && cc " + kCFlags + " replay.c ctl.c -lm -o replay 2> cc.txt") == 0;
  EXPECT_TRUE(out.compiled) << tag << ":\n" << std::ifstream(dir / "cc.txt").rdbuf();
  if (!out.compiled) return out;
  EXPECT_EQ(Shell("cd " + d + " && ./replay trajectory.csv > u.csv"), 0) << tag;
  std::ifstream in(dir / "u.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,u");
  for (std::size_t k = 0; std::getline(in, line); ++k) {
    if (k >= rec.samples.size()) {
      ADD_FAILURE() << tag << ": more rows than samples";
      break;
    }
    const double u = std::strtod(line.c_str() + line.find(',') + 1, nullptr);
    const double ref = rec.samples[k].u_cmd;
    const double diff = std::abs(u - ref);
    out.max_rel = std::max(out.max_rel, diff == 0.0 ? 0.0 : diff / std::abs(ref));
    ++out.rows;
  }
  EXPECT_EQ(out.rows, static_cast<long>(rec.samples.size())) << tag;
  return out;
}

TEST(CExport, ReplayReproducesTheSimulatorForEveryControllerFilterAndPlant) {
  const std::string plants = std::string(SMCTUNE_SOURCE_DIR) + "/examples/plants/";
  const std::vector<std::pair<std::string, std::string>> scenarios = {
      {"builtin", "paper-4.2"}, {"expression", plants + "pendulum-scenario.json"}};
  for (const auto& [kind, file] : scenarios) {
    Scenario sc = Noisy(file);
    if (kind == "expression") sc.reference = BuiltinScenario("paper-4.2").reference;
    for (PaperController p : AllPaperControllers())
      for (ReferenceFilter rf :
           {ReferenceFilter::kNone, ReferenceFilter::kFd, ReferenceFilter::kAtd}) {
        ControllerConfig c = PaperPreset(p);
        c.reference_filter = rf;
        const std::string tag = kind + "_" + ToString(p) + "_" + ToString(rf);
        const ReplayResult r = ExportAndReplay(c, sc, tag);
        EXPECT_EQ(r.rows, 8000) << tag;
        EXPECT_LE(r.max_rel, 1e-12) << tag;
        RecordProperty(tag, FormatNumber("%.3g", r.max_rel));
      }
  }
}

TEST(CExport, ExpressionPlantWithPowersReplays) {
  // The DC motor's f = -(B + K^2/R)/J * x2 exercises ^ -> pow; SPNFTSM tracks eq. 58 on it.
  Scenario sc = Noisy(std::string(SMCTUNE_SOURCE_DIR) + "/examples/plants/dc-motor-scenario.json");
  sc.actuator.u_limit = 1.0;
  for (ReferenceFilter rf : {ReferenceFilter::kFd, ReferenceFilter::kAtd}) {
    ControllerConfig c = PaperPreset(PaperController::kSpnftsm);
    c.reference_filter = rf;
    const std::string tag = "dc_motor_" + ToString(rf);
    const ReplayResult r = ExportAndReplay(c, sc, tag);
    EXPECT_EQ(r.rows, 8000) << tag;
    EXPECT_LE(r.max_rel, 1e-12) << tag;
    RecordProperty(tag, FormatNumber("%.3g", r.max_rel));
  }
}

// ---- float export in the loop (dlopen harness) ------------------------------------------------

// The generated controller compiled as a shared object, in the loop with the scenario's plant:
// RK4 over each period with the applied input held, the simulator's reference noise, sensor and
// actuator. Returns the IAE against the clean reference, or NaN if the pendulum fell.
struct LoadedController {
  void* handle = nullptr;
  void (*init)(void*) = nullptr;
  double (*step_d)(void*, double, double, double) = nullptr;
  float (*step_f)(void*, float, float, float) = nullptr;
  ~LoadedController() {
    if (handle) dlclose(handle);
  }
};

double HarnessIae(const ControllerConfig& c, const Scenario& sc, CReal real,
                  const std::string& tag) {
  const test_util::TempDir tmp("smctune_cexport_" + tag + "_");
  const fs::path& dir = tmp.path();
  CExportOptions o;
  o.prefix = "ctl";
  o.real = real;
  const CExportFiles f = ExportController(c, sc, o);
  WriteText(dir / "ctl.h", f.header);
  WriteText(dir / "ctl.c", f.source);
  const std::string so = (dir / "libctl.so").string();
  EXPECT_EQ(Shell("cd " + dir.string() + " && cc " + kCFlags + " -fPIC -shared ctl.c -lm -o " + so),
            0);
  LoadedController lc;
  lc.handle = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lc.handle) {
    ADD_FAILURE() << dlerror();
    return std::nan("");
  }
  lc.init = reinterpret_cast<void (*)(void*)>(dlsym(lc.handle, "ctl_init"));
  void* step = dlsym(lc.handle, "ctl_step");
  lc.step_d = reinterpret_cast<double (*)(void*, double, double, double)>(step);
  lc.step_f = reinterpret_cast<float (*)(void*, float, float, float)>(step);
  alignas(16) unsigned char state[8192];  // NAME_state: a few hundred bytes here
  lc.init(state);
  const auto plant = sc.MakePlant();
  NoiseSource noise(sc.noise_seed);
  const Sensor sensor(sc.sensor);
  Actuator act(sc.actuator, sc.sample_time);
  const double ts = sc.sample_time;
  double x[2] = {sc.x0[0], sc.x0[1]}, iae = 0.0;
  auto rhs = [&](double t, const double* y, double a, double* dy) {
    const PlantTerms pt = plant->Eval(y[0], y[1], 0.0);
    dy[0] = y[1];
    dy[1] = pt.f + pt.b * a + sc.disturbance(t, y[0]);
  };
  for (long k = 0; k < sc.Steps(); ++k) {
    const double t = static_cast<double>(k) * ts;
    const RefSample ref = sc.reference.Eval(t);
    const double v = ref.r + (sc.noise_eta > 0.0 ? sc.noise_eta * noise.Next() : 0.0);
    const Measurement m =
        sc.sensor.Active() ? sensor.Measure(k, x[0], x[1]) : Measurement{x[0], x[1]};
    const double u =
        real == CReal::kDouble
            ? lc.step_d(state, m.x1, m.x2, v)
            : static_cast<double>(lc.step_f(state, static_cast<float>(m.x1),
                                            static_cast<float>(m.x2), static_cast<float>(v)));
    const double a = act.Apply(u);
    iae += std::abs(x[0] - ref.r) * ts;
    double k1[2], k2[2], k3[2], k4[2], yt[2];
    rhs(t, x, a, k1);
    for (int i = 0; i < 2; ++i) yt[i] = x[i] + 0.5 * ts * k1[i];
    rhs(t + 0.5 * ts, yt, a, k2);
    for (int i = 0; i < 2; ++i) yt[i] = x[i] + 0.5 * ts * k2[i];
    rhs(t + 0.5 * ts, yt, a, k3);
    for (int i = 0; i < 2; ++i) yt[i] = x[i] + ts * k3[i];
    rhs(t + ts, yt, a, k4);
    for (int i = 0; i < 2; ++i) x[i] += ts / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    if (!(std::abs(x[0]) < std::numbers::pi / 2)) return std::nan("");
  }
  return iae;
}

TEST(CExport, FloatControllerInTheLoopAgainstTheDoubleOne) {
  // The double export in this harness is the simulator's discrete run (the plant's sin(omega t)
  // comes from std::sin here and from a rotation there: ~1e-16 apart), which validates the
  // harness; the float export's IAE is then measured against it.
  struct Case {
    const char* scenario;
    PaperController p;
    ReferenceFilter rf;
  };
  for (const Case& cs :
       {Case{"paper-4.1", PaperController::kRbfdospnftsm, ReferenceFilter::kFd},
        Case{"paper-4.1", PaperController::kSpnftsm, ReferenceFilter::kFd},
        Case{"paper-4.2", PaperController::kRbfdospnftsm, ReferenceFilter::kAtd}}) {
    const Scenario sc = BuiltinScenario(cs.scenario);
    ControllerConfig c = PaperPreset(cs.p);
    c.reference_filter = cs.rf;
    c.realisation = Realisation::kDiscrete;
    const std::string tag = std::string(cs.scenario) + "_" + ToString(cs.p) + "_" + ToString(cs.rf);
    const Evaluation sim = Evaluate(c, sc, SimOptions{});
    const double iae_d = HarnessIae(c, sc, CReal::kDouble, tag + "_d");
    const double iae_f = HarnessIae(c, sc, CReal::kFloat, tag + "_f");
    EXPECT_NEAR(iae_d / sim.metrics[MetricId::kIae], 1.0, 1e-9) << tag;
    ASSERT_TRUE(std::isfinite(iae_f)) << tag << ": the float controller let the pendulum fall";
    const double rel = iae_f / iae_d - 1.0;
    std::printf("[ float ] %s: IAE double %.6e, float %.6e, relative difference %+.3e\n",
                tag.c_str(), iae_d, iae_f, rel);
    RecordProperty(tag + "_float_iae_rel", FormatNumber("%.3e", rel));
    // Single precision (24-bit significand) moves the closed loop, not its character: within
    // 5% of the double controller's IAE.
    EXPECT_LT(std::abs(rel), 0.05) << tag;
  }
}

TEST(CExport, RefusesWhatItCannotTranslateNamingTheField) {
  Scenario sc = BuiltinScenario("paper-4.1");
  ExpressionPlantSpec e;
  e.f = "x1 = 2";
  e.b = "1";
  sc.design_model = e;
  const ControllerConfig c = PaperPreset(PaperController::kSpnftsm);
  try {
    ExportController(c, sc, CExportOptions{});
    FAIL();
  } catch (const InputError& err) {
    EXPECT_THAT(err.what(), ::testing::StartsWith("scenario.design_model.f = \"x1 = 2\""));
  }
  // The exported controller has no clock: a model that reads t is refused, naming it.
  e.f = "-x1 + sin(t)";
  sc.design_model = e;
  try {
    ExportController(c, sc, CExportOptions{});
    FAIL();
  } catch (const InputError& err) {
    EXPECT_THAT(err.what(),
                ::testing::StartsWith("scenario.design_model reads the time t; the exported "
                                      "controller has no clock"));
  }
  CExportOptions bad;
  bad.prefix = "9lives";
  try {
    ExportController(c, BuiltinScenario("paper-4.1"), bad);
    FAIL();
  } catch (const InputError& err) {
    EXPECT_THAT(err.what(), ::testing::HasSubstr("--prefix \"9lives\" is not a C identifier"));
  }
}

TEST(CExpression, TranslatesMuParserPrecedence) {
  CExpressionNames n;
  n.literal = [](double v) { return FormatValue(v); };
  n.parameters = {{"K", "plant_K"}};
  auto tr = [&](const std::string& e) { return TranslateExpression(e, n, "f").text; };
  EXPECT_EQ(tr("2^3^2"), "pow(2, pow(3, 2))");
  EXPECT_EQ(tr("-x1^2"), "(-pow(x1, 2))");
  EXPECT_EQ(tr("K*x2 - 1"), "((plant_K * x2) - 1)");
  EXPECT_EQ(tr("log(x1)"), "log(x1)");  // muParser's log is ln
  EXPECT_EQ(tr("rint(x1)"), "floor(x1 + 0.5)");
  EXPECT_EQ(tr("x1 < 1 ? 2 : 3"), "((((double)(x1 < 1))) != 0 ? (2) : (3))");
  EXPECT_EQ(tr("sum(1, x1, x2)"), "(((0 + 1) + x1) + x2)");
  EXPECT_THAT([&] { tr("foo(x1)"); }, ::testing::ThrowsMessage<InputError>(
                                          ::testing::HasSubstr("unknown function \"foo\"")));
  EXPECT_THAT([&] { tr("Q + 1"); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("unknown name \"Q\"")));
}

}  // namespace
}  // namespace smctune
