// Defaults that come from the user's problem, not from the pendulum (issue 20): the default
// input constraint of tune and pareto, and an expression plant's scenario defaults.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cli/cli.hpp"
#include "core/scenario.hpp"
#include "results/json_io.hpp"

namespace smctune {
namespace {

Scenario ExpressionScenario(const std::string& extra = "") {
  return ScenarioFromJson(Json::parse(R"({"plant": {"type": "expression", "parameters":
      {"k": 4, "c": 0.5}, "f": "-k*x1 - c*x2", "b": "1"})" +
                                      extra + "}"));
}

TEST(CliDefaults, TheInputBoundIsThePendulumsOnlyOnThePendulum) {
  const Scenario pendulum = BuiltinScenario("paper-4.1");
  const Scenario spring = ExpressionScenario();
  EXPECT_EQ(DefaultInputConstraint({pendulum, BuiltinScenario("paper-4.2")}), "u_max<=50");
  EXPECT_EQ(DefaultInputConstraint({spring}), std::nullopt);
  EXPECT_EQ(DefaultInputConstraint({pendulum, spring}), std::nullopt);  // not every plant
  const Scenario limited = ExpressionScenario(R"(, "actuator": {"u_limit": 12.5})");
  const Scenario wider = ExpressionScenario(R"(, "actuator": {"u_limit": 20})");
  EXPECT_EQ(DefaultInputConstraint({limited}), "u_max<=12.5");
  EXPECT_EQ(DefaultInputConstraint({limited, wider}), "u_max<=20");
  EXPECT_EQ(DefaultInputConstraint({limited, spring}), std::nullopt);  // one plant has no limit
  EXPECT_EQ(DefaultInputConstraint({}), std::nullopt);

  TuneArgs t;
  EXPECT_EQ(t.DefaultConstraints({pendulum}),
            (std::vector<std::string>{"u_max<=50", "tv_u<=1x", "effort<=1x"}));
  EXPECT_EQ(t.DefaultConstraints({spring}), (std::vector<std::string>{"tv_u<=1x", "effort<=1x"}));
  t.input_constraint_only = true;  // pareto's defaults
  EXPECT_EQ(t.DefaultConstraints({pendulum}), (std::vector<std::string>{"u_max<=50"}));
  EXPECT_TRUE(t.DefaultConstraints({spring}).empty());
}

TEST(CliDefaults, AnExpressionPlantTakesNoPendulumDisturbanceOrInitialAngle) {
  const Scenario s = ExpressionScenario();
  EXPECT_EQ(s.disturbance.state_gain, 0.0);
  EXPECT_EQ(s.disturbance.amplitude, 0.0);
  EXPECT_EQ(s.disturbance.offset, 0.0);
  EXPECT_EQ(s.x0[0], 0.0);
  EXPECT_EQ(s.x0[1], 0.0);
  // A given disturbance is read over zero: only what it names.
  const Scenario d = ExpressionScenario(R"(, "disturbance": {"amplitude": 2, "omega": 3})");
  EXPECT_EQ(d.disturbance.state_gain, 0.0);
  EXPECT_EQ(d.disturbance.amplitude, 2.0);
  EXPECT_EQ(d.disturbance.omega, 3.0);
  EXPECT_EQ(ExpressionScenario(R"(, "x0": [0.25, -1])").x0[0], 0.25);
  // The pendulum keeps the paper's: sin x1 + 5 sin(pi t) and x0 = pi/60.
  const Scenario p = ScenarioFromJson(Json::parse(R"({"plant": {"mp": 0.2}})"));
  EXPECT_EQ(p.disturbance.state_gain, 1.0);
  EXPECT_EQ(p.disturbance.amplitude, 5.0);
  EXPECT_EQ(p.x0[0], BuiltinScenario("paper-4.1").x0[0]);
  // And a written expression scenario reads back as itself.
  const Json j = ScenarioToJson(d);
  EXPECT_EQ(ScenarioToJson(ScenarioFromJson(j)).dump(), j.dump());
}

}  // namespace
}  // namespace smctune
