// Tests of core/plant_expression.hpp (plants from muParser expressions) and of the shipped
// examples/plants/ files: the expression pendulum against the built-in one, bad input by
// message, thread safety, the valid region and the JSON paths.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <muParser.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "core/controller.hpp"
#include "core/law_math.hpp"
#include "core/math.hpp"
#include "core/plant_expression.hpp"
#include "core/scenario.hpp"
#include "core/simulator.hpp"
#include "objectives/evaluate.hpp"
#include "results/json_io.hpp"
#include "temp_dir.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;

const std::string kExamples = std::string(SMCTUNE_SOURCE_DIR) + "/examples/plants/";

ExpressionPlantSpec PendulumSpec() {
  return std::get<ExpressionPlantSpec>(PlantSpecFromJson(ReadJsonFile(kExamples + "pendulum.json"),
                                                         "plant", InvertedPendulum::Params{}));
}

std::string ErrorOf(const ExpressionPlantSpec& spec) {
  try {
    ExpressionPlant p(spec, "scenario.plant");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

double Rel(double a, double b) {
  return a == b ? 0.0 : std::abs(a - b) / std::max(std::abs(a), std::abs(b));
}

// pendulum.json writes f and b in the built-in's operation order (1/(mc+mp) and 1/den folded
// to constants or computed once, as InvertedPendulum::EvalWithSin does) and expression sin/cos
// use the built-in's kernels, so the two agree to the last bit. The paper's natural form
// (divisions instead of reciprocals) agrees to rounding: a few ulp.
TEST(ExpressionPlant, PendulumExpressionMatchesBuiltInPointwise) {
  ExpressionPlantSpec natural = PendulumSpec();
  natural.f = "(g*sin(x1) - mp*l*x2^2*cos(x1)*sin(x1)/(mc+mp)) / (l*(4/3 - mp*cos(x1)^2/(mc+mp)))";
  natural.b = "(cos(x1)/(mc+mp)) / (l*(4/3 - mp*cos(x1)^2/(mc+mp)))";
  const ExpressionPlant paper_form(natural);
  const ExpressionPlant expr(PendulumSpec());
  const InvertedPendulum builtin(InvertedPendulum::Params{});
  for (double x1 = -1.5; x1 <= 1.5; x1 += 0.0625)
    for (double x2 = -4.0; x2 <= 4.0; x2 += 0.5) {
      const PlantTerms a = expr.Eval(x1, x2, 0.0), b = builtin.Eval(x1, x2, 0.0);
      EXPECT_EQ(a.f, b.f) << x1 << " " << x2;
      EXPECT_EQ(a.b, b.b) << x1 << " " << x2;
      const PlantTerms n = paper_form.Eval(x1, x2, 0.0);
      EXPECT_LE(std::abs(n.f - b.f), 1e-14 * (1.0 + std::abs(b.f))) << x1 << " " << x2;
      EXPECT_LE(Rel(n.b, b.b), 1e-14) << x1 << " " << x2;
    }
  EXPECT_EQ(expr.type(), "expression");
  EXPECT_TRUE(expr.IsInValidRegion(1.5, 0.0, 0.0));
  EXPECT_FALSE(expr.IsInValidRegion(1.6, 0.0, 0.0));
}

// The shipped scenario embeds pendulum.json verbatim (so the two files cannot drift apart).
TEST(ExpressionPlant, ShippedPendulumScenarioUsesPendulumJson) {
  const Json sc = ReadJsonFile(kExamples + "pendulum-scenario.json");
  EXPECT_EQ(sc["plant"], ReadJsonFile(kExamples + "pendulum.json"));
  const Json dc = ReadJsonFile(kExamples + "dc-motor-scenario.json");
  EXPECT_EQ(dc["plant"], ReadJsonFile(kExamples + "dc-motor.json"));
  std::string err;
  EXPECT_TRUE(ScenarioFromJson(dc).IsValid(&err)) << err;
}

// All five paper controllers on paper-4.1: the expression pendulum reproduces the built-in's
// metrics exactly (f and b agree bitwise, above). Exactness matters: with the paper-form
// expression and libm sin (a few ulp off) RBFSPNFTSM's chattering amplifies rounding into tv_u
// (measured 1e-5 relative) and effort (5e-9), while ISE and IAE still agree to 1e-9.
TEST(ExpressionPlant, PendulumReproducesBuiltInMetricsOnAllPaperControllers) {
  const Scenario builtin = BuiltinScenario("paper-4.1");
  Scenario expr = ScenarioFromJson(ReadJsonFile(kExamples + "pendulum-scenario.json"));
  expr.name = builtin.name;
  for (PaperController pc : AllPaperControllers()) {
    SCOPED_TRACE(ToString(pc));
    const ControllerConfig c = PaperPreset(pc);
    const Evaluation a = Evaluate(c, builtin, SimOptions{}), b = Evaluate(c, expr, SimOptions{});
    ASSERT_TRUE(a.sim.ok()) << a.sim.message;
    ASSERT_TRUE(b.sim.ok()) << b.sim.message;
    EXPECT_EQ(a.metrics.samples, b.metrics.samples);
    for (const MetricDef& def : kMetricTable) {
      const std::optional<double> x = a.metrics.Value(def.id), y = b.metrics.Value(def.id);
      ASSERT_EQ(x.has_value(), y.has_value()) << def.name;
      if (x) EXPECT_EQ(*x, *y) << def.name;
    }
  }
}

TEST(ExpressionPlant, BadInputIsNamedWithPositionTokenOrVariable) {
  const ExpressionPlantSpec good = PendulumSpec();
  ExpressionPlantSpec s = good;
  s.f = "(g*sin(x1) - 1";
  EXPECT_THAT(ErrorOf(s), HasSubstr("scenario.plant.f = \"(g*sin(x1) - 1\" does not parse: "));
  EXPECT_THAT(ErrorOf(s), HasSubstr("position"));
  s.f = "g * * x1";
  EXPECT_THAT(ErrorOf(s), HasSubstr("scenario.plant.f = \"g * * x1\" does not parse: "));
  EXPECT_THAT(ErrorOf(s), HasSubstr("position 4, token \"*\""));
  s = good;
  s.b = "1/(mc + mass)";
  EXPECT_THAT(ErrorOf(s), HasSubstr("scenario.plant.b = \"1/(mc + mass)\" does not parse: "
                                    "unknown variable \"mass\" at position 8 "
                                    "(known: x1, x2, t, mc, mp, l, g)"));
  s = good;
  s.valid = "abs(x3) < 1";
  EXPECT_THAT(ErrorOf(s), HasSubstr("scenario.plant.valid = \"abs(x3) < 1\" does not parse: "
                                    "unknown variable \"x3\""));
  s = good;
  s.f = "x1, x2";
  EXPECT_THAT(ErrorOf(s), HasSubstr("scenario.plant.f = \"x1, x2\" must be one expression"));
  // A huge expression (muParser: "Expression too long") and its token are quoted as excerpts:
  // the message stays short.
  s = good;
  s.f = "-x1";
  for (int i = 0; i < 100000; ++i) s.f += "+x1";
  s.f += "+";
  const std::string huge = ErrorOf(s);
  EXPECT_LT(huge.size(), 600u) << huge.size();
  EXPECT_THAT(huge, HasSubstr("scenario.plant.f = \"-x1+x1+x1"));
  EXPECT_THAT(huge, HasSubstr("...\" does not parse: "));
  s = good;
  s.parameters[2].second = std::numeric_limits<double>::infinity();
  EXPECT_THAT(ErrorOf(s), HasSubstr("scenario.plant.parameters.l = inf violates must be finite"));
  s.parameters[2].second = std::nan("");
  EXPECT_THAT(ErrorOf(s), HasSubstr("scenario.plant.parameters.l = nan violates must be finite"));
  s = good;
  s.parameters.emplace_back("x1", 1.0);
  EXPECT_THAT(
      ErrorOf(s),
      HasSubstr(
          "scenario.plant.parameters.x1: x1, x2 and t are the state and the time, not parameters"));
  s = good;
  s.parameters.emplace_back("g", 9.81);
  EXPECT_THAT(ErrorOf(s), HasSubstr("scenario.plant.parameters.g is given twice"));
  s = good;
  s.parameters.emplace_back("sin", 1.0);
  EXPECT_THAT(ErrorOf(s), HasSubstr("scenario.plant.parameters.sin: \"sin\" is a built-in"));
  s = good;
  s.parameters.emplace_back("_pi", 3.0);
  EXPECT_THAT(ErrorOf(s), HasSubstr("scenario.plant.parameters._pi: \"_pi\" is a built-in"));
  s = good;
  s.parameters.emplace_back("2k", 1.0);
  EXPECT_THAT(ErrorOf(s), HasSubstr("name \"2k\" is not an identifier"));
  s = good;
  s.f.clear();
  EXPECT_THAT(ErrorOf(s), HasSubstr("scenario.plant.f is required for a plant of type expression"));
  s = good;
  s.b.clear();
  EXPECT_THAT(ErrorOf(s), HasSubstr("scenario.plant.b is required for a plant of type expression"));
}

std::string ScenarioError(const std::string& text) {
  try {
    ScenarioFromJson(Json::parse(text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ExpressionPlant, ScenarioRejectsNonFiniteOrZeroBTermsAtX0AndAStartOutsideTheRegion) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"x0": [0, 0], "plant": {"type": "expression", "f": "1/x1", "b": "1"}})",
       "scenario.plant.f = \"1/x1\" evaluates to inf at x0 = [0, 0] (must be finite)"},
      {R"js({"x0": [0, 0], "plant": {"type": "expression", "f": "0", "b": "sqrt(x1 - 1)"}})js",
       "nan at x0 = [0, 0] (must be finite)"},
      {R"js({"x0": [0.5, 0], "plant": {"type": "expression", "f": "0", "b": "1",
           "valid": "abs(x1) < 0.25"}})js",
       "scenario.x0 = [0.5, 0] is outside scenario.plant.valid = \"abs(x1) < 0.25\""},
      {R"({"plant": {"type": "expression", "b": "1"}})",
       "scenario.plant.f is required for a plant of type expression"},
      {R"({"plant": {"type": "expression", "f": "1"}})",
       "scenario.plant.b is required for a plant of type expression"},
      {R"({"plant": {"type": "expression", "f": "1", "b": "1", "mc": 1}})",
       "scenario.plant.mc is not a known key (valid: type, parameters, f, b, valid)"},
      {R"({"plant": {"type": "expression", "f": "1", "b": "1", "parameters": {"k": "2"}}})",
       "scenario.plant.parameters.k must be a number, got string"},
      {R"({"plant": {"type": "expression", "f": "1", "b": 1}})",
       "scenario.plant.b must be a string, got number"},
      {R"({"design_model": {"type": "expression", "f": "k*", "b": "1"}})",
       "scenario.design_model.f = \"k*\" does not parse"},
      {R"({"x0": [0, 0], "design_model": {"type": "expression", "f": "0", "b": "1/x2"}})",
       "scenario.design_model.b = \"1/x2\" evaluates to inf at x0 = [0, 0]"},
      // b = 0 at the start: u has no effect, refused with b's value (not run to non_finite).
      {R"({"x0": [0, 0], "plant": {"type": "expression", "f": "x1", "b": "0"}})",
       "scenario.plant.b = \"0\" evaluates to 0 at x0 = [0, 0]: the plant is uncontrollable "
       "there (b must be non-zero)"},
      {R"({"x0": [0.5, 0], "plant": {"type": "expression", "f": "x1", "b": "cos(x1 * 0) - 1"}})",
       "scenario.plant.b = \"cos(x1 * 0) - 1\" evaluates to 0 at x0 = [0.5, 0]"},
      {R"({"x0": [0, 0], "design_model": {"type": "expression", "f": "0", "b": "x2"}})",
       "scenario.design_model.b = \"x2\" evaluates to 0 at x0 = [0, 0]: the plant is "
       "uncontrollable"},
  };
  for (const auto& [text, message] : cases) {
    SCOPED_TRACE(text);
    EXPECT_THAT(ScenarioError(text), HasSubstr(message));
  }
}

// Every parameter is written and addressable by path; design_model overlays parameters by name.
TEST(ExpressionPlant, JsonWritesEveryParameterAndOverridesByPath) {
  Json j = ReadJsonFile(kExamples + "pendulum-scenario.json");
  const Scenario s = ScenarioFromJson(j);
  const Json back = ScenarioToJson(s);
  EXPECT_EQ(back["plant"], j["plant"]);
  ApplySetOverride(j, "plant.parameters.l=0.6");
  j["design_model"] = Json::parse(R"({"parameters": {"mp": 0.2}})");
  const Scenario o = ScenarioFromJson(j);
  const auto& p = std::get<ExpressionPlantSpec>(o.plant);
  EXPECT_EQ(p.parameters[2], (std::pair<std::string, double>("l", 0.6)));
  const auto& d = std::get<ExpressionPlantSpec>(*o.design_model);
  EXPECT_EQ(d.parameters[1].second, 0.2);  // its own
  EXPECT_EQ(d.parameters[2].second, 0.6);  // the plant's
  EXPECT_EQ(d.f, p.f);
  InvertedPendulum::Params ip;
  ip.l = 0.6;
  EXPECT_LE(Rel(o.MakePlant()->Eval(0.3, 1.0, 0.0).f, InvertedPendulum(ip).Eval(0.3, 1.0, 0.0).f),
            1e-14);
  EXPECT_EQ(ScenarioFromJson(ScenarioToJson(o)).design_model.has_value(), true);
}

// Two threads simulating the same const plant object concurrently get identical results (each
// uses its own compiled evaluator), equal to a run on this thread.
TEST(ExpressionPlant, ConcurrentRunsOnOneSharedPlantAreIdentical) {
  const Scenario sc = ScenarioFromJson(ReadJsonFile(kExamples + "pendulum-scenario.json"));
  const auto plant = sc.MakePlant();
  const ControllerConfig c = PaperPreset(PaperController::kRbfdospnftsm);
  auto run = [&](std::vector<Sample>* out) {
    TrajectoryRecorder rec;
    Simulate(*plant, c, sc, SimOptions{}, &rec);
    *out = std::move(rec.samples);
  };
  std::vector<Sample> ref, a, b;
  run(&ref);
  std::thread ta(run, &a), tb(run, &b);
  ta.join();
  tb.join();
  ASSERT_EQ(a.size(), ref.size());
  ASSERT_EQ(b.size(), ref.size());
  for (std::size_t k = 0; k < ref.size(); ++k) {
    ASSERT_EQ(a[k].x1, ref[k].x1) << k;
    ASSERT_EQ(b[k].x1, ref[k].x1) << k;
    ASSERT_EQ(a[k].u, ref[k].u) << k;
    ASSERT_EQ(b[k].u, ref[k].u) << k;
  }
}

// Many plants in turn: each evaluates its own expression (the program holds its constants).
TEST(ExpressionPlant, ManyPlantsInTurnEachEvaluateTheirOwn) {
  std::vector<ExpressionPlant> plants;
  for (int i = 0; i < 7; ++i)
    plants.emplace_back(ExpressionPlantSpec{{{"k", double(i)}}, "k*x1 + x2", "k + 1", ""});
  for (int round = 0; round < 3; ++round)
    for (int i = 0; i < 7; ++i) {
      const PlantTerms t = plants[i].Eval(2.0, 0.5, 0.0);
      EXPECT_EQ(t.f, 2.0 * i + 0.5);
      EXPECT_EQ(t.b, i + 1.0);
    }
}

// muParser's own evaluation as the plant evaluated before the program: "(f),(b)" and "valid"
// compiled by a default mu::Parser whose sin and cos are the built-in pendulum's kernels.
struct MuReference {
  explicit MuReference(const ExpressionPlantSpec& s) {
    for (mu::Parser* p : {&terms, &valid}) {
      p->DefineVar("x1", &x1);
      p->DefineVar("x2", &x2);
      p->DefineVar("t", &t);
      p->DefineFun("sin", &Sin);
      p->DefineFun("cos", &Cos);
      for (const auto& [name, value] : s.parameters) p->DefineConst(name, value);
    }
    terms.SetExpr("(" + s.f + "),(" + s.b + ")");
    if (!s.valid.empty()) valid.SetExpr(s.valid);
    has_valid = !s.valid.empty();
  }
  static double Sin(double v) {
    double s, c;
    law::SinCosSmall(v, &s, &c);
    return s;
  }
  static double Cos(double v) {
    double s, c;
    law::SinCosSmall(v, &s, &c);
    return c;
  }
  void At(double a, double b, double at, double* f, double* g, bool* inside) {
    x1 = a;
    x2 = b;
    t = at;
    int n = 0;
    const double* v = terms.Eval(n);
    *f = v[0];
    *g = v[1];
    const double r = has_valid ? valid.Eval() : 1.0;
    *inside = r != 0.0 && !std::isnan(r);
  }
  mu::Parser terms, valid;
  double x1 = 0.0, x2 = 0.0, t = 0.0;
  bool has_valid = false;
};

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The compiled program computes muParser's bits: the shipped plants and expressions that use
// every operator, every function, muParser's bytecode rewrites (x^2, x*2, 2*(3*x1+1), 4*x1/2,
// constant folding) and "c ? a : b", over a grid of states with zeros of both signs, huge,
// tiny and non-finite values.
TEST(ExpressionPlant, ProgramGivesMuParsersBitsEverywhere) {
  std::vector<ExpressionPlantSpec> specs = {
      PendulumSpec(),
      std::get<ExpressionPlantSpec>(PlantSpecFromJson(ReadJsonFile(kExamples + "dc-motor.json"),
                                                      "plant", InvertedPendulum::Params{}))};
  const std::vector<std::pair<std::string, std::string>> exprs = {
      {"(g*sin(x1) - mp*l*x2^2*cos(x1)*sin(x1)/(mc+mp)) / (l*(4/3 - mp*cos(x1)^2/(mc+mp)))",
       "(cos(x1)/(mc+mp)) / (l*(4/3 - mp*cos(x1)^2/(mc+mp)))"},
      {"x1^2 + x2^3 - x1^4 + x2^2.5 + x1^0 + x2^1 + (x1+1)^2 + 2^x1", "-x1 + +x2 - -2*x1"},
      {"x1*2 + 2*x1 + x1*mc*mp + mc*x1*mp + 2*(3*x1+1) + (3*x2+1)*2 + 4*x1/2 + x1 - 3 + 3 - x2",
       "x1 + x1 + x2*x2 + (x1*2) - (x1*2) + (x1+2) - x1"},
      {"tan(x1) + asin(x1/8) + acos(x2/8) + atan(x1) + atan2(x1, x2) + sinh(x1) + cosh(x2)",
       "tanh(x1) + asinh(x2) + acosh(abs(x1)+1) + atanh(x1/9) + log2(abs(x2)+1) + "
       "log10(abs(x1)+1) + ln(abs(x2)+2) + log(abs(x1)+3) + exp(x2/4) + sqrt(abs(x1))"},
      {"abs(x1) + sign(x2) + rint(x1) + min(x1, x2, 1) + max(x2, x1) + sum(x1, x2, 3) + "
       "avg(x1, x2) + sin(2*x1) + cos(x2) + sin(x2)*cos(x1)",
       "x1 < x2 ? (x1 > 0 ? x1 : -x1) : x2 >= 1 ? 3 : x1 <= 0 && x2 != 0 || x1 == 1"},
      {"sin(1) + cos(_pi/3) + _e^2 + 1/(mc+mp) + sqrt(2) + (x1 > 0) * x2", "0*x1 + 1/x1 - x2/0"},
      {"x1*t + sin(t) + t^2 - (t > 1 ? x2 : 0) + 2*t + t*mc", "1 + cos(t)*x1 + t*t*mc - exp(-t)"},
  };
  for (const auto& [f, b] : exprs) {
    ExpressionPlantSpec s = PendulumSpec();
    s.f = f;
    s.b = b;
    s.valid = "abs(x1) < _pi/2 && x2*x2 < 1e6 && t < 2";
    specs.push_back(s);
  }
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> values = {0.0,  -0.0, 1e-300,      -1e-300, 0.05235987755982988,
                                      -0.3, 0.5,  1.0,         1.5,     -1.5707963,
                                      2.0,  3.5,  -7.25,       1e10,    -1e300,
                                      inf,  -inf, std::nan("")};
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const ExpressionPlant plant(specs[k]);
    MuReference mu(specs[k]);
    for (double time : {0.0, 0.7, 2.5})
      for (double x1 : values)
        for (double x2 : values) {
          double f, b;
          bool inside;
          mu.At(x1, x2, time, &f, &b, &inside);
          const PlantTerms t = plant.Eval(x1, x2, time);
          ASSERT_TRUE(SameBits(t.f, f)) << "spec " << k << " f at (" << x1 << ", " << x2 << ", "
                                        << time << "): " << t.f << " vs " << f;
          ASSERT_TRUE(SameBits(t.b, b)) << "spec " << k << " b at (" << x1 << ", " << x2 << ", "
                                        << time << "): " << t.b << " vs " << b;
          ASSERT_EQ(plant.IsInValidRegion(x1, x2, time), inside) << k << " " << x1 << " " << x2;
        }
  }
}

// Assignment and other muParser tokens the program has no instruction for are refused, naming
// the field.
TEST(ExpressionPlant, AssignmentIsRefusedNamingTheField) {
  ExpressionPlantSpec s = PendulumSpec();
  s.b = "x1 = 2";
  EXPECT_EQ(ErrorOf(s),
            "scenario.plant.b = \"x1 = 2\" cannot be evaluated: it assigns to a variable (\"=\"); "
            "a plant expression only computes a value");
}

// Leaving the valid region is its own outcome, checked after every step.
TEST(ExpressionPlant, LeavingTheValidRegionStopsTheRun) {
  const ControllerConfig c = PaperPreset(PaperController::kNtsm);
  Scenario sc = ScenarioFromJson(ReadJsonFile(kExamples + "pendulum-scenario.json"));
  // From x1(0) = pi/60 at rest the controller swings the pendulum back: x2 goes negative.
  std::get<ExpressionPlantSpec>(sc.plant).valid = "x2 > -0.01";
  TrajectoryRecorder rec;
  const SimResult r = Simulate(c, sc, SimOptions{}, &rec);
  EXPECT_EQ(r.outcome, Outcome::kLeftValidRegion);
  EXPECT_EQ(ToString(r.outcome), "left_valid_region");
  EXPECT_THAT(r.message, HasSubstr("left the plant's valid region x2 > -0.01 at t = "));
  EXPECT_LT(r.t_end, 1.0);
  ASSERT_FALSE(rec.samples.empty());
  for (const Sample& s : rec.samples) EXPECT_GT(s.x2, -0.01) << s.t;  // it stops at the exit
  EXPECT_EQ(Evaluate(c, sc, SimOptions{}).sim.outcome, Outcome::kLeftValidRegion);

  // Where the built-in pendulum reports fell_over, the expression one (valid |x1| < pi/2)
  // reports left_valid_region at the same instant.
  ControllerConfig weak = PaperPreset(PaperController::kSpnftsm);
  weak.reaching.k3 = 1e-3;
  weak.reaching.k4 = 1e-3;
  Scenario expr = ScenarioFromJson(ReadJsonFile(kExamples + "pendulum-scenario.json"));
  Scenario builtin = BuiltinScenario("paper-4.1");
  expr.x0 = builtin.x0 = {1.5, 0.0};
  const SimResult a = Simulate(weak, builtin, SimOptions{}), b = Simulate(weak, expr, SimOptions{});
  EXPECT_EQ(a.outcome, Outcome::kFellOver) << a.message;
  EXPECT_EQ(b.outcome, Outcome::kLeftValidRegion) << b.message;
  EXPECT_EQ(a.t_end, b.t_end);
}

// The command line end to end: simulate --out on the shipped scenario writes a summary.json
// that records the expression plant and the resolved design model, and replays to the same
// metrics.
TEST(ExpressionPlant, SimulateSummaryRecordsThePlantAndReplays) {
  const test_util::TempDir tmp("smctune_expr_");
  const std::filesystem::path& dir = tmp.path();
  const std::string exe = SMCTUNE_EXE;
  const std::string a = (dir / "a").string(), b = (dir / "b").string();
  ASSERT_EQ(std::system((exe + " simulate --controller spnftsm --scenario " + kExamples +
                         "dc-motor-scenario.json --out " + a + " > /dev/null")
                            .c_str()),
            0);
  const Json s = ReadJsonFile(a + "/summary.json");
  EXPECT_EQ(s["scenario"]["plant"], ReadJsonFile(kExamples + "dc-motor.json"));
  EXPECT_EQ(s["design_model"], s["scenario"]["plant"]);
  ASSERT_EQ(std::system((exe + " simulate --gains " + a + "/summary.json --scenario " + a +
                         "/summary.json --out " + b + " > /dev/null")
                            .c_str()),
            0);
  EXPECT_EQ(ReadJsonFile(b + "/summary.json")["metrics"], s["metrics"]);
}

}  // namespace
}  // namespace smctune
