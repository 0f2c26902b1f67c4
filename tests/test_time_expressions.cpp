// Tests of the time t in expressions: a time-varying expression plant (core/plant_expression.hpp)
// and a disturbance expression over t, x1 and x2 (core/disturbance.hpp): exact values, the
// closed loop against the same ODE written another way, the JSON reader and writer, bad input by
// message. The lanes' bits are tested in test_core_batch_simulator.cpp.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/controller.hpp"
#include "core/math.hpp"
#include "core/plant_expression.hpp"
#include "core/scenario.hpp"
#include "core/simulator.hpp"
#include "results/json_io.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;

const std::string kExamples = std::string(SMCTUNE_SOURCE_DIR) + "/examples/plants/";

TEST(TimeExpressions, PlantReadsTheTimeExactly) {
  ExpressionPlantSpec s;
  s.parameters = {{"k", 3.0}};
  s.f = "2*t + x1";
  s.b = "k + t*t";
  s.valid = "t < 1";
  const ExpressionPlant p(s);
  EXPECT_TRUE(p.ReadsTime());
  EXPECT_EQ(p.Eval(1.0, 0.0, 1.5).f, 4.0);  // 2*1.5 + 1, exact in binary
  EXPECT_EQ(p.Eval(1.0, 0.0, 1.5).b, 5.25);
  EXPECT_TRUE(p.IsInValidRegion(0.0, 0.0, 0.5));
  EXPECT_FALSE(p.IsInValidRegion(0.0, 0.0, 1.0));
  s.f = "x1";
  s.b = "k";
  s.valid.clear();
  EXPECT_FALSE(ExpressionPlant(s).ReadsTime());
  s.parameters = {{"t", 1.0}};
  try {
    ExpressionPlant bad(s, "scenario.plant");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "scenario.plant.parameters.t: x1, x2 and t are the state and the time, not "
                 "parameters");
  }
}

TEST(TimeExpressions, DisturbanceExpressionValueAndBadInput) {
  Disturbance d = Disturbance::None();
  EXPECT_EQ(d.ExpressionPart(1.0, 2.0, 3.0), 0.0);
  d.SetExpression("t + 10*x1 + 100*x2");
  EXPECT_EQ(d.ExpressionPart(1.0, 2.0, 3.0), 321.0);
  std::string err;
  EXPECT_TRUE(d.IsValid(&err)) << err;
  d.SetExpression("");
  EXPECT_FALSE(d.program);
  try {
    d.SetExpression("sin(t) + mass");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("scenario.disturbance.expression = \"sin(t) + mass\" does not "
                                    "parse: unknown variable \"mass\" at position 9 (known: x1, "
                                    "x2, t)"));
  }
}

// Largest |x1| difference between two runs of the same length.
double MaxDiff(const TrajectoryRecorder& a, const TrajectoryRecorder& b) {
  EXPECT_EQ(a.samples.size(), b.samples.size());
  double m = 0.0;
  for (std::size_t k = 0; k < std::min(a.samples.size(), b.samples.size()); ++k)
    m = std::max(m, std::abs(a.samples[k].x1 - b.samples[k].x1));
  return m;
}

// The paper's disturbance sin x1 + 5 sin(pi t) written as an expression, and folded into a
// time-varying expression plant's f, drive the same ODE as the parametric disturbance. The
// sines come from different routines (the disturbance clock's rotation, the expression's
// kernels; each within 1 ulp of glibc) and the sums are taken in another order, so the runs
// differ by rounding only: the loop is stable and x1 stays within 1e-9 rad (its scale 0.05 rad)
// over the 10 s.
TEST(TimeExpressions, TheSameOdeWrittenThreeWaysTracksAlike) {
  const ControllerConfig c = PaperPreset(PaperController::kRbfdospnftsm);
  const Scenario base = ScenarioFromJson(ReadJsonFile(kExamples + "pendulum-scenario.json"));
  Scenario parametric = base;
  parametric.disturbance = Disturbance{};  // sin x1 + 5 sin(pi t)
  Scenario expression = base;
  expression.disturbance = Disturbance::None();
  expression.disturbance.SetExpression("sin(x1) + 5*sin(_pi*t)");
  Scenario in_plant = base;
  in_plant.disturbance = Disturbance::None();
  in_plant.design_model = base.plant;  // the controller's model stays the time-free one
  auto& spec = std::get<ExpressionPlantSpec>(in_plant.plant);
  spec.f = "(" + spec.f + ") + sin(x1) + 5*sin(_pi*t)";
  TrajectoryRecorder a, b, p;
  const SimResult ra = Simulate(c, parametric, SimOptions{}, &a);
  const SimResult rb = Simulate(c, expression, SimOptions{}, &b);
  Simulate(c, in_plant, SimOptions{}, &p);
  ASSERT_EQ(ra.outcome, Outcome::kOk) << ra.message;
  EXPECT_EQ(rb.outcome, Outcome::kOk) << rb.message;
  EXPECT_LT(MaxDiff(a, b), 1e-9);
  EXPECT_LT(MaxDiff(a, p), 1e-9);
  // The sampled true disturbance includes the expression part.
  for (std::size_t k = 0; k < a.samples.size(); k += 997)
    EXPECT_NEAR(b.samples[k].d, a.samples[k].d, 1e-9) << k;
  EXPECT_NE(a.samples[200].d, 0.0);
}

TEST(TimeExpressions, ScenarioJsonReadsWritesAndRefuses) {
  // On the pendulum, an expression replaces the default disturbance: the parametric parts are
  // what the file gives, zero otherwise.
  const Scenario s = ScenarioFromJson(
      ParseJsonText(R"js({"disturbance": {"expression": "0.5*sin(2*t)", "offset": 0.1}})js", "s"));
  EXPECT_EQ(s.disturbance.expression, "0.5*sin(2*t)");
  EXPECT_EQ(s.disturbance.state_gain, 0.0);
  EXPECT_EQ(s.disturbance.amplitude, 0.0);
  EXPECT_EQ(s.disturbance.offset, 0.1);
  const Json j = ScenarioToJson(s);
  EXPECT_EQ(j["disturbance"]["expression"], "0.5*sin(2*t)");
  const Scenario back = ScenarioFromJson(j);
  EXPECT_EQ(back.disturbance.expression, s.disturbance.expression);
  EXPECT_EQ(back.disturbance.offset, 0.1);
  EXPECT_FALSE(ScenarioToJson(BuiltinScenario("paper-4.1"))["disturbance"].contains("expression"));
  // Without an expression the pendulum keeps its paper disturbance.
  const Scenario plain =
      ScenarioFromJson(ParseJsonText(R"({"disturbance": {"offset": 0.1}})", "s"));
  EXPECT_EQ(plain.disturbance.amplitude, 5.0);
  try {
    ScenarioFromJson(ParseJsonText(R"js({"disturbance": {"expression": "sin(t"}})js", "s"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("scenario.disturbance.expression = \"sin(t\" does not parse"));
  }
  try {
    ScenarioFromJson(ParseJsonText(R"({"disturbance": {"expression": 3}})", "s"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("scenario.disturbance.expression"));
  }
  // A time-varying plant's start checks say at which time they were made.
  Scenario zero_b = ScenarioFromJson(ReadJsonFile(kExamples + "pendulum-scenario.json"));
  std::get<ExpressionPlantSpec>(zero_b.plant).b = "t";
  std::string err;
  EXPECT_FALSE(zero_b.IsValid(&err));
  EXPECT_THAT(err, HasSubstr("evaluates to 0 at x0 = [0.05235987755982988, 0] and t = 0"));
}

// An expression reference: the given derivatives as written; the missing ones by central
// differences, within their truncation error (h^2/6 |x'''| for x_d' and h^2/12 |x''''| for
// x_d'', h = 2^-13 s: 1.4e-8 and 2e-8 for 0.2 sin 3t) plus rounding (1e-12 and 2e-8):
// tolerances 1e-7 and 1e-6.
TEST(TimeExpressions, ExpressionReferenceAndItsDerivatives) {
  ReferenceSpec given;
  given.SetExpression("0.1*(1 - exp(-2*t))", "0.2*exp(-2*t)", "-0.4*exp(-2*t)");
  EXPECT_EQ(given.kind, ReferenceKind::kExpression);
  for (double t : {0.0, 0.3, 1.7, 9.0}) {
    const RefSample r = given.Eval(t);
    EXPECT_DOUBLE_EQ(r.r, 0.1 * (1.0 - std::exp(-2.0 * t))) << t;
    EXPECT_DOUBLE_EQ(r.r_dot, 0.2 * std::exp(-2.0 * t)) << t;
    EXPECT_DOUBLE_EQ(r.r_ddot, -0.4 * std::exp(-2.0 * t)) << t;
  }
  ReferenceSpec diff;
  diff.SetExpression("0.2*sin(3*t)");
  for (double t : {0.0, 0.3, 1.7, 9.0}) {
    const RefSample r = diff.Eval(t);
    EXPECT_NEAR(r.r, 0.2 * std::sin(3.0 * t), 1e-16) << t;
    EXPECT_NEAR(r.r_dot, 0.6 * std::cos(3.0 * t), 1e-7) << t;
    EXPECT_NEAR(r.r_ddot, -1.8 * std::sin(3.0 * t), 1e-6) << t;
  }
  // Compiled twice, one reference (the lanes group runs whose references are equal).
  ReferenceSpec again;
  again.SetExpression("0.2*sin(3*t)");
  EXPECT_TRUE(again == diff);
  again.SetExpression("0.2*sin(3*t)", "0.6*cos(3*t)");
  EXPECT_FALSE(again == diff);
  try {
    ReferenceSpec bad;
    bad.SetExpression("0.1*x1");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "scenario.reference.expression = \"0.1*x1\" reads the state: a reference is a "
                 "function of t alone");
  }
}

// The JSON of an expression reference, and a closed loop on it against the same signal as a
// `sine` reference (libm's sine there, the expression's kernels here: within 1 ulp, so the runs
// agree to rounding; 1e-9 rad on a 0.1 rad signal).
TEST(TimeExpressions, ExpressionReferenceInAScenario) {
  const Scenario s = ScenarioFromJson(ParseJsonText(
      R"js({"reference": {"type": "expression", "expression": "0.1*sin(_pi*t)",
                          "dot": "0.1*_pi*cos(_pi*t)", "ddot": "-0.1*_pi^2*sin(_pi*t)"}})js",
      "s"));
  EXPECT_EQ(s.reference.kind, ReferenceKind::kExpression);
  const Json j = ScenarioToJson(s);
  EXPECT_EQ(j["reference"]["expression"], "0.1*sin(_pi*t)");
  EXPECT_TRUE(ScenarioFromJson(j).reference == s.reference);
  Scenario sine = s;
  sine.reference = ReferenceSpec{};
  sine.reference.kind = ReferenceKind::kSine;
  sine.reference.sines = {{0.1, 0.5, 0.0}};
  ControllerConfig c = PaperPreset(PaperController::kSpnftsm);
  for (ReferenceFilter f : {ReferenceFilter::kNone, ReferenceFilter::kFd}) {
    c.reference_filter = f;
    TrajectoryRecorder a, b;
    ASSERT_EQ(Simulate(c, s, SimOptions{}, &a).outcome, Outcome::kOk);
    ASSERT_EQ(Simulate(c, sine, SimOptions{}, &b).outcome, Outcome::kOk);
    EXPECT_LT(MaxDiff(a, b), 1e-9);
    EXPECT_GT(std::abs(a.samples[500].r), 0.09);  // the reference moved
  }
  const auto error_of = [](const std::string& text) -> std::string {
    try {
      ScenarioFromJson(ParseJsonText(text, "s"));
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_EQ(error_of(R"js({"reference": {"type": "expression"}})js"),
            "scenario.reference.expression is missing (a expression reference needs it)");
  EXPECT_THAT(error_of(R"js({"reference": {"type": "expression", "expression": "sin("}})js"),
              HasSubstr("scenario.reference.expression = \"sin(\" does not parse"));
  EXPECT_THAT(error_of(R"js({"reference": {"type": "step", "size": 1, "dot": "1"}})js"),
              HasSubstr("scenario.reference.dot does not apply to reference type step"));
}

}  // namespace
}  // namespace smctune
