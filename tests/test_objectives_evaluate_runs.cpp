// EvaluateRuns (objectives/evaluate.hpp): the batch form of Evaluate that the tuner and
// `validate` use. For every lane count the results are Evaluate()'s bit for bit (outcome,
// message, step counts, every metric and its presence), on a sequence that mixes controller
// structures (so the lane groups break where the structure changes), runs that fail early,
// an expression-plant run between them (a group of its own, so scalar), a stretch of
// expression-plant runs (on the lanes) and options the kernel does not support (dopri5: every
// run one by one). The laned count shows which path ran. LaneIsaFor
// picks the kernel of each group size.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>

#include "core/batch_simulator.hpp"
#include "objectives/evaluate.hpp"
#include "objectives/metric_table.hpp"
#include "results/json_io.hpp"

namespace smctune {
namespace {

bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

LaneRun Run(PaperController pc, const char* scenario, double f, ReferenceFilter filter) {
  LaneRun r{PaperPreset(pc), BuiltinScenario(scenario)};
  r.controller.reference_filter = filter;
  r.scenario.duration = 1.0;
  r.controller.reaching.k3 *= f;
  r.controller.surface.alpha1 *= f;
  std::get<InvertedPendulum::Params>(r.scenario.plant).mp *= f;
  r.scenario.noise_seed = static_cast<unsigned long long>(100 * f);
  return r;
}

// 4 SPNFTSM runs (one falls over), 3 RBFDOSPNFTSM + ATD runs, one expression-plant run, 2
// SPNFTSM runs: lane-capable stretches of 4, 3 and 2 runs around a group of one.
std::vector<LaneRun> MixedRuns() {
  std::vector<LaneRun> runs;
  for (double f : {1.0, 1.1, 1.2, 1.3})
    runs.push_back(Run(PaperController::kSpnftsm, "paper-4.1", f, ReferenceFilter::kFd));
  runs[2].controller.reaching.k3 = 1e-3;  // too weak: the pendulum falls over
  runs[2].controller.reaching.k4 = 1e-3;
  runs[2].controller.surface.alpha2 = 5.0;
  runs[2].scenario.x0 = {1.2, 2.0};
  for (double f : {0.9, 1.0, 1.05})
    runs.push_back(Run(PaperController::kRbfdospnftsm, "paper-4.2", f, ReferenceFilter::kAtd));
  LaneRun expr = Run(PaperController::kSpnftsm, "paper-4.1", 1.0, ReferenceFilter::kFd);
  expr.scenario.plant = PlantSpecFromJson(
      ReadJsonFile(std::string(SMCTUNE_SOURCE_DIR) + "/examples/plants/pendulum.json"), "plant",
      InvertedPendulum::Params{});
  runs.push_back(expr);
  for (double f : {0.95, 1.15})
    runs.push_back(Run(PaperController::kSpnftsm, "paper-4.1", f, ReferenceFilter::kFd));
  return runs;
}

void ExpectSame(const Evaluation& a, const Evaluation& b, const std::string& where) {
  EXPECT_EQ(a.sim.outcome, b.sim.outcome) << where;
  EXPECT_EQ(a.sim.message, b.sim.message) << where;
  EXPECT_EQ(a.sim.control_steps, b.sim.control_steps) << where;
  EXPECT_TRUE(Same(a.sim.t_end, b.sim.t_end)) << where;
  EXPECT_EQ(a.metrics.samples, b.metrics.samples) << where;
  for (const MetricDef& def : kMetricTable) {
    const std::optional<double> x = a.metrics.Value(def.id), y = b.metrics.Value(def.id);
    ASSERT_EQ(x.has_value(), y.has_value()) << where << " " << def.name;
    if (x) {
      EXPECT_TRUE(Same(*x, *y)) << where << " " << def.name << ": " << *x << " vs " << *y;
    }
  }
}

TEST(EvaluateRuns, BitIdenticalToEvaluateForEveryLaneCount) {
  const std::vector<LaneRun> runs = MixedRuns();
  SimOptions opt;
  std::vector<Evaluation> ref;
  for (const LaneRun& r : runs) ref.push_back(Evaluate(r.controller, r.scenario, opt));
  ASSERT_FALSE(ref[2].sim.ok()) << "the weak run must fail for the test to cover masking";
  ASSERT_TRUE(ref[0].sim.ok() && ref[4].sim.ok() && ref[7].sim.ok());
  ASSERT_FALSE(LaneStructureError(runs[6], runs[7], opt).empty())
      << "run 7 (the expression plant) joins no neighbour's group";
  ASSERT_FALSE(LaneStructureError(runs[7], runs[8], opt).empty());
  // lanes -> runs on the lane kernel. Stretches of 4, 3 and 2 runs around the expression
  // plant, which is a group of its own; groups of one run scalar: lanes 2 gives 2+2, 2(+1), 2;
  // lanes 3 gives 3(+1), 3, 2.
  for (const auto& [lanes, want] :
       std::vector<std::pair<int, long>>{{1, 0}, {2, 8}, {3, 8}, {4, 9}, {8, 9}, {64, 9}}) {
    long laned = -1;
    const std::vector<Evaluation> got = EvaluateRuns(runs, opt, lanes, &laned);
    ASSERT_EQ(got.size(), runs.size());
    EXPECT_EQ(laned, want) << lanes << " lanes";
    for (std::size_t i = 0; i < runs.size(); ++i)
      ExpectSame(got[i], ref[i],
                 "run " + std::to_string(i) + ", " + std::to_string(lanes) + " lanes");
  }
}

// Consecutive expression-plant runs whose parameters differ share a lane group.
TEST(EvaluateRuns, ExpressionPlantRunsGoOnTheLanes) {
  std::vector<LaneRun> runs;
  for (double f : {1.0, 0.9, 1.1, 1.2, 0.8}) {
    LaneRun r = smctune::Run(PaperController::kSpnftsm, "paper-4.1", 1.0, ReferenceFilter::kFd);
    auto spec = std::get<ExpressionPlantSpec>(PlantSpecFromJson(
        ReadJsonFile(std::string(SMCTUNE_SOURCE_DIR) + "/examples/plants/pendulum.json"), "plant",
        InvertedPendulum::Params{}));
    for (auto& [name, v] : spec.parameters)
      if (name == "mp" || name == "l") v *= f;
    r.scenario.plant = spec;
    r.scenario.x0[0] *= f;
    runs.push_back(r);
  }
  const SimOptions opt;
  long laned = -1;
  const std::vector<Evaluation> got = EvaluateRuns(runs, opt, 4, &laned);
  EXPECT_EQ(laned, 4);  // a group of 4; the fifth run alone is scalar
  for (std::size_t i = 0; i < runs.size(); ++i)
    ExpectSame(got[i], Evaluate(runs[i].controller, runs[i].scenario, opt),
               "run " + std::to_string(i));
}

TEST(EvaluateRuns, RecordedTrajectoriesAreEvaluatesSampleForSample) {
  const std::vector<LaneRun> runs = MixedRuns();
  const SimOptions opt;
  long laned = -1;
  const std::vector<Evaluation> got = EvaluateRuns(runs, opt, 4, &laned, /*record=*/true);
  EXPECT_GT(laned, 0);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Evaluation ref = Evaluate(runs[i].controller, runs[i].scenario, opt, true);
    const std::string where = "run " + std::to_string(i);
    ExpectSame(got[i], ref, where);
    ASSERT_EQ(got[i].trajectory.size(), ref.trajectory.size()) << where;
    ASSERT_FALSE(ref.trajectory.empty()) << where;
    for (std::size_t k = 0; k < ref.trajectory.size(); ++k) {
      const Sample &a = got[i].trajectory[k], &b = ref.trajectory[k];
      ASSERT_TRUE(a.k == b.k && Same(a.t, b.t) && Same(a.x1, b.x1) && Same(a.x2, b.x2) &&
                  Same(a.u, b.u) && Same(a.s, b.s) && Same(a.d, b.d) && Same(a.d_hat, b.d_hat))
          << where << " sample " << k;
    }
  }
  // Without record, no trajectory is kept.
  for (const Evaluation& e : EvaluateRuns(runs, opt, 4)) EXPECT_TRUE(e.trajectory.empty());
}

TEST(EvaluateRuns, KernelChoicePerGroupSize) {
  const std::vector<std::string> isas = LaneIsas();
  EXPECT_EQ(LaneIsaFor(1000), isas.front());  // none holds them: the widest
  for (std::size_t runs = 1; runs <= 20; ++runs) {
    // The narrowest kernel that holds the runs.
    const std::string got = LaneIsaFor(runs);
    std::string want = isas.front();
    for (const std::string& isa : isas)
      if (static_cast<std::size_t>(LaneWidth(isa)) >= runs) want = isa;
    EXPECT_EQ(got, want) << runs;
    if (static_cast<std::size_t>(LaneWidth(isas.front())) >= runs)
      EXPECT_GE(static_cast<std::size_t>(LaneWidth(got)), runs);
  }
}

TEST(EvaluateRuns, UnsupportedOptionsRunOneByOne) {
  std::vector<LaneRun> runs = MixedRuns();
  runs.resize(4);
  SimOptions opt;
  opt.integrator.kind = IntegratorKind::kDopri5;
  long laned = -1;
  const std::vector<Evaluation> got = EvaluateRuns(runs, opt, 8, &laned);
  EXPECT_EQ(laned, 0);
  for (std::size_t i = 0; i < runs.size(); ++i)
    ExpectSame(got[i], Evaluate(runs[i].controller, runs[i].scenario, opt),
               "dopri5 run " + std::to_string(i));
}

TEST(EvaluateRuns, AnInvalidRunThrowsEvaluatesMessage) {
  std::vector<LaneRun> runs = MixedRuns();
  runs.resize(3);
  runs[1].controller.reaching.k3 = -1.0;
  std::string scalar, batched;
  try {
    Evaluate(runs[1].controller, runs[1].scenario, SimOptions{});
  } catch (const InputError& e) {
    scalar = e.what();
  }
  try {
    EvaluateRuns(runs, SimOptions{}, 8);
  } catch (const InputError& e) {
    batched = e.what();
  }
  ASSERT_FALSE(scalar.empty());
  EXPECT_EQ(batched, scalar);
  EXPECT_TRUE(EvaluateRuns({}, SimOptions{}, 8).empty());
}

}  // namespace
}  // namespace smctune
