// A constraint with its own aggregate (METRIC@AGG<=L): parsed, printed, refused where it makes no
// sense, and in the tuning problem aggregated over an ensemble group's runs by its own aggregate
// (not the group's), against the paper's gains' runs under the same aggregate.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

#include "core/math.hpp"
#include "input_error_util.hpp"
#include "objectives/aggregate.hpp"
#include "objectives/cost.hpp"
#include "tuner/parameter_space.hpp"
#include "tuner/tuning_problem.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;

using testing_util::MessageOf;

TEST(ConstraintAggregate, ParsesPrintsAndRefuses) {
  const MetricConstraint c = ParseConstraint("effort@quantile:0.9<=1x");
  EXPECT_EQ(c.metric, "effort");
  ASSERT_TRUE(c.aggregate.has_value());
  EXPECT_EQ(c.aggregate->kind, AggregationKind::kQuantile);
  EXPECT_EQ(c.aggregate->param, 0.9);
  EXPECT_TRUE(c.relative_to_paper);
  EXPECT_EQ(c.ToString(), "effort@quantile:0.9<=1x");
  EXPECT_FALSE(ParseConstraint("effort<=1x").aggregate.has_value());
  EXPECT_EQ(ParseConstraint(" tv_u @ max >= 0.5x").ToString(), "tv_u@max>=0.5x");
  EXPECT_THAT(MessageOf([] { (void)ParseConstraint("effort@median<=1x"); }),
              HasSubstr("--constraint \"effort@median<=1x\": aggregation \"median\" is unknown"));
  EXPECT_THAT(MessageOf([] { (void)ParseConstraint("effort@cvar:1<=1x"); }),
              HasSubstr("cvar:1 violates 0 <= ALPHA < 1"));
  EXPECT_THAT(MessageOf([] { (void)ParseConstraint("observer_damping@max>=0.3"); }),
              HasSubstr("a design metric is a property of the gains"));
  EXPECT_THAT(MessageOf([] { (void)ParseConstraint("nosuch@max<=1"); }), HasSubstr("nosuch"));
}

// Three short paper-4.1 plants with different initial angles, one group aggregated by the mean;
// effort@max<=1x must read the max over the candidate's runs against the max over the paper's.
TEST(ConstraintAggregate, ReadsItsOwnAggregateOfTheGroupRuns) {
  std::vector<Scenario> sc;
  for (double x0 : {0.02, 0.08, 0.15}) {
    Scenario s = BuiltinScenario("paper-4.1");
    s.duration = 1.0;
    s.x0[0] = x0;
    s.name = "x0=" + FormatValue(x0);
    sc.push_back(s);
  }
  SimOptions sim;
  sim.fail_on_b_floor = true;
  CostSpec cost;
  cost.terms = ParseObjective("iae=1");
  cost.constraints = {ParseConstraint("effort@max<=1x"), ParseConstraint("effort<=1x")};
  const ControllerConfig base = PaperPreset(PaperController::kRbfdospnftsm);
  std::vector<FreeParameter> fp = {ParameterSpace::DefaultBounds("k3")};
  TuningSetup setup{ParameterSpace(base, fp), sc, sim, cost, 0.5, 1, 1e3, {}};
  setup.groups = {{"plants", 0, 3, ParseAggregation("mean"), 0.0}};
  const SimulationTuningProblem p(std::move(setup));
  ASSERT_EQ(p.num_constraints(), 2u);

  ControllerConfig cand = base;
  cand.reaching.k3 *= 1.5;  // a different effort on every plant
  const CandidateResult r = p.EvaluateConfig(cand);
  ASSERT_TRUE(r.eval.ok) << r.eval.failure;
  const CandidateResult paper = p.EvaluateConfig(base);
  std::vector<double> e, ep;
  for (std::size_t s = 0; s < 3; ++s) {
    e.push_back(r.runs[s].metrics[MetricId::kEffort]);
    ep.push_back(paper.runs[s].metrics[MetricId::kEffort]);
  }
  const double max_e = *std::max_element(e.begin(), e.end());
  const double max_p = *std::max_element(ep.begin(), ep.end());
  const double mean_e = (e[0] + e[1] + e[2]) / 3, mean_p = (ep[0] + ep[1] + ep[2]) / 3;
  // The constraint vector of the evaluation: own aggregate first, group aggregate second. The
  // relative tolerance covers the mean's summation order (sorted in objectives/aggregate.cpp).
  EXPECT_NEAR(r.eval.constraints[0], max_e / max_p - 1.0, 1e-12);
  EXPECT_NEAR(r.eval.constraints[1], mean_e / mean_p - 1.0, 1e-12);
  EXPECT_NE(r.eval.constraints[0], r.eval.constraints[1]);
  // The paper's gains meet both exactly (g = 0).
  EXPECT_EQ(paper.eval.constraints[0], 0.0);
  EXPECT_NEAR(paper.eval.constraints[1], 0.0, 1e-15);
  std::vector<long> failed;
  const auto readings = p.ConstraintReadings(cand, p.GroupMetrics(r.runs, &failed), &r.runs);
  EXPECT_EQ(readings[0].value, max_e);
  EXPECT_EQ(readings[0].limit, max_p);
}

}  // namespace
}  // namespace smctune
