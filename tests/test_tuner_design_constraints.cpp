// Design-metric constraints in the tuning problem: one per problem (or per distinct sample time),
// their labels and g values, infeasible candidates, inapplicable structures, and a short tune
// that has to move to satisfy one.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/math.hpp"
#include "input_error_util.hpp"
#include "objectives/cost.hpp"
#include "tuner/parameter_space.hpp"
#include "tuner/tune.hpp"
#include "tuner/tuning_problem.hpp"

namespace smctune {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

using testing_util::MessageOf;

ControllerConfig Rbfdo() { return PaperPreset(PaperController::kRbfdospnftsm); }

Scenario Short(const std::string& name, double duration, double ts = 1e-3) {
  Scenario s = BuiltinScenario(name);
  s.duration = duration;
  s.sample_time = ts;
  return s;
}

SimulationTuningProblem MakeProblem(ControllerConfig base, const std::vector<std::string>& free,
                                    std::vector<Scenario> sc,
                                    const std::vector<std::string>& constraints) {
  SimOptions sim;
  sim.fail_on_b_floor = true;
  CostSpec cost;
  cost.terms = ParseObjective("iae=1,ise=1");
  for (const std::string& c : constraints) cost.constraints.push_back(ParseConstraint(c));
  std::vector<FreeParameter> fp;
  for (const std::string& n : free) fp.push_back(ParameterSpace::DefaultBounds(n));
  TuningSetup setup{ParameterSpace(std::move(base), fp), std::move(sc), sim, cost, 0.5, 1, 1e3, {}};
  return SimulationTuningProblem(std::move(setup));
}

// The paper's observer (Table 2: R = 50, a1 = a2 = b1 = b2 = 1) has zeta = a2 b2 / (2 sqrt(a1 b1))
// = 1/2 and wn = R sqrt(a1 b1) = 50 rad/s (docs/spec.md, "Disturbance observer").
TEST(TunerDesignConstraints, OnePerProblemOrPerDistinctSampleTime) {
  Scenario fast = Short("paper-4.1", 0.3, 5e-4);
  fast.name = "paper-4.1-fast";
  const SimulationTuningProblem p =
      MakeProblem(Rbfdo(), {"k3"}, {Short("paper-4.1", 0.3), fast},
                  {"observer_damping>=0.3", "observer_wn_ts<=0.1", "tv_u<=1x"});
  EXPECT_THAT(p.constraint_names(), ElementsAre("design: observer_damping>=0.3",
                                                "design (Ts = 0.001 s): observer_wn_ts<=0.1",
                                                "design (Ts = 0.0005 s): observer_wn_ts<=0.1",
                                                "paper-4.1: tv_u<=1x", "paper-4.1-fast: tv_u<=1x"));
  ASSERT_EQ(p.num_constraints(), 5u);
  // Design metrics are not run metrics: the validity and sensitivity checks do not see them.
  EXPECT_THAT(p.objective_metrics(), ElementsAre("iae", "ise", "tv_u"));
  const CandidateResult r = p.EvaluateConfig(Rbfdo());
  ASSERT_TRUE(r.eval.ok) << r.eval.failure;
  ASSERT_EQ(r.eval.constraints.size(), 5u);
  EXPECT_NEAR(r.eval.constraints[0], 1.0 - 0.5 / 0.3, 1e-12);   // g = 1 - m / L
  EXPECT_NEAR(r.eval.constraints[1], 0.05 / 0.1 - 1.0, 1e-12);  // g = m / L - 1
  EXPECT_NEAR(r.eval.constraints[2], 0.025 / 0.1 - 1.0, 1e-12);
  // The readings carry the value and the limit; their g is what the optimiser sees.
  std::vector<long> failed;
  const auto rd = p.ConstraintReadings(Rbfdo(), p.GroupMetrics(r.runs, &failed));
  ASSERT_EQ(rd.size(), 5u);
  EXPECT_NEAR(rd[0].value, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(rd[0].limit, 0.3);
  for (std::size_t i = 0; i < rd.size(); ++i) EXPECT_EQ(rd[i].g, r.eval.constraints[i]) << i;
}

TEST(TunerDesignConstraints, ALightlyDampedCandidateIsInfeasible) {
  const SimulationTuningProblem p = MakeProblem(Rbfdo(), {"observer.a2"}, {Short("paper-4.1", 0.3)},
                                                {"observer_damping>=0.3", "observer_damping>=1x"});
  ControllerConfig c = Rbfdo();
  c.observer.a2 = 0.2;  // zeta = 0.2 / 2 = 0.1
  const CandidateResult r = p.EvaluateConfig(c);
  ASSERT_TRUE(r.eval.ok) << r.eval.failure;
  EXPECT_NEAR(r.eval.constraints[0], 1.0 - 0.1 / 0.3, 1e-12);
  EXPECT_NEAR(r.eval.constraints[1], 1.0 - 0.1 / 0.5, 1e-12);  // L = 1 x zeta(paper) = 0.5
  EXPECT_FALSE(r.eval.Feasible(kConstraintTol));
  EXPECT_TRUE(p.EvaluateConfig(Rbfdo()).eval.Feasible(kConstraintTol));
}

TEST(TunerDesignConstraints, LeastSquaresFormCarriesTheDesignPenalty) {
  const SimulationTuningProblem p = MakeProblem(Rbfdo(), {"observer.a2"}, {Short("paper-4.1", 0.3)},
                                                {"observer_damping>=0.3", "u_max<=50"});
  ControllerConfig c = Rbfdo();
  c.observer.a2 = 0.2;  // zeta = 0.1: g = 2/3, penalty 1e3 (2/3)^2
  const std::vector<double> u = p.setup().space.Encode(c);
  std::vector<double> r;
  ASSERT_TRUE(p.Residuals(u, &r));
  ASSERT_EQ(r.size(), p.num_residuals());
  const ProblemEvaluation e = p.Evaluate(u);
  ASSERT_TRUE(e.ok) << e.failure;
  // Decoding a2 through the log scale moves it by a few ulp: g to 1e-12.
  EXPECT_NEAR(e.constraints[0], 2.0 / 3.0, 1e-12);
  double ss = 0.0;
  for (double v : r) ss += v * v;
  double pen = 0.0;
  for (double g : e.constraints) pen += 1e3 * std::max(0.0, g) * std::max(0.0, g);
  EXPECT_NEAR(ss, e.cost + pen, 1e-9 * (e.cost + pen));
}

TEST(TunerDesignConstraints, InapplicableStructureIsRefusedByName) {
  EXPECT_EQ(MessageOf([] {
              MakeProblem(PaperPreset(PaperController::kSpnftsm), {"k3"}, {Short("paper-4.1", 0.3)},
                          {"observer_damping>=0.3"});
            }),
            "constraint observer_damping>=0.3: observer_damping needs an observer "
            "(structure.observer = true), and SPNFTSM has structure.observer = false");
  EXPECT_EQ(MessageOf([] {
              MakeProblem(Rbfdo(), {"k3"}, {Short("paper-4.1", 0.3)},
                          {"differentiator_damping>=0.3"});
            }),
            "constraint differentiator_damping>=0.3: differentiator_damping needs the tracking "
            "differentiator (reference_filter = atd), and RBFDOSPNFTSM has reference_filter = fd");
  EXPECT_THAT(MessageOf([] {
                MakeProblem(PaperPreset(PaperController::kSpnftsm), {"k3"},
                            {Short("paper-4.1", 0.3)}, {"observer_ise<=1"});
              }),
              HasSubstr("constraint observer_ise<=1 needs a controller with an observer"));
}

TEST(TunerDesignConstraints, ShortTuneMovesTheObserverToMeetTheDamping) {
  // The paper's observer (zeta = 0.5) violates zeta >= 0.6 (g = 1/6): the tune has to move a2 or
  // b2 (zeta = a2 b2 / 2 with a1 = b1 = 1) to find any feasible set.
  const SimulationTuningProblem p =
      MakeProblem(Rbfdo(), {"k3", "observer.a2", "observer.b2"}, {Short("paper-4.1", 0.5)},
                  {"observer_damping>=0.6", "u_max<=50"});
  ASSERT_GT(p.EvaluateConfig(Rbfdo()).eval.constraints[0], 0.1);
  TuneOptions o;
  o.pipeline = ParsePipeline("LN_COBYLA");
  o.budget = 60;
  o.starts = 1;
  const TuneResult r = RunTune(p, o);
  ASSERT_TRUE(r.found);
  ASSERT_TRUE(r.tuned.eval.ok);
  EXPECT_TRUE(r.tuned.eval.Feasible(kConstraintTol));
  const ObserverParams& ob = r.best.observer;
  const double zeta = ob.a2 * ob.b2 / (2.0 * std::sqrt(ob.a1 * ob.b1));
  EXPECT_GE(std::min(zeta, 1.0), 0.6 - 1e-6 * 0.6);
  EXPECT_NEAR(r.tuned.eval.constraints[0], 1.0 - std::min(zeta, 1.0) / 0.6, 1e-9);
}

}  // namespace
}  // namespace smctune
