// LaneMetricAccumulator (objectives/lane_metrics.hpp) against one MetricAccumulator per run on
// the same SimulateLanes call: every metric bit for bit, for every kernel the CPU runs (their
// widths 2 to 16 give full and partial groups), runs that stop early, per-run metric windows and
// arrival bands, with and without the observer. The per-run sinks are themselves checked against
// Simulate() sample by sample (tests/test_core_batch_simulator.cpp).
#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>

#include "objectives/lane_metrics.hpp"

namespace smctune {
namespace {

bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

SimOptions Options() {
  SimOptions opt;
  opt.max_input = 1e4;
  return opt;
}

// n runs of one structure. Run 3 has a metric window from 2 s, run 4 an arrival band it never
// reaches; every fifth run (0, 5, ...) falls over and run 7 diverges (as in
// tests/test_core_batch_simulator.cpp).
std::vector<LaneRun> Runs(PaperController pc, const std::string& scenario, ReferenceFilter filter,
                          int n) {
  std::vector<LaneRun> runs;
  for (int i = 0; i < n; ++i) {
    LaneRun r{PaperPreset(pc), BuiltinScenario(scenario)};
    r.controller.reference_filter = filter;
    r.controller.reaching.k3 *= 1.0 + 0.05 * i;
    std::get<InvertedPendulum::Params>(r.scenario.plant).mp *= 1.0 + 0.04 * i;
    r.scenario.noise_seed = 3 + i;
    if (i == 3) r.scenario.metrics.t0 = 2.0;
    if (i == 4) r.scenario.metrics.arrival_band = 1e-12;
    if (i % 5 == 0) {  // too weak: the pendulum falls over
      r.scenario.x0 = {1.2, 2.0};
      r.controller.reaching.k3 = r.controller.reaching.k4 = 1e-3;
      r.controller.surface.alpha2 = 5.0;
    }
    if (i == 7) r.controller.reaching.k3 = 1e7;  // |u| > Options().max_input at once
    runs.push_back(std::move(r));
  }
  return runs;
}

void ExpectSameMetrics(const Metrics& a, const Metrics& b, const std::string& where) {
  EXPECT_EQ(a.samples, b.samples) << where;
  for (const MetricDef& d : kMetricTable) {
    const std::optional<double> x = a.Value(d.id), y = b.Value(d.id);
    ASSERT_EQ(x.has_value(), y.has_value()) << where << " " << d.name;
    if (x) EXPECT_TRUE(Same(*x, *y)) << where << " " << d.name << ": " << *x << " vs " << *y;
  }
}

// Returns how many runs stopped early (so that a caller can require some).
int ExpectSameAsPerRun(const std::vector<LaneRun>& runs, const std::string& isa) {
  std::vector<MetricAccumulator> per;
  for (const LaneRun& r : runs) per.emplace_back(r.scenario, r.controller.use_observer);
  std::vector<SampleSink*> sinks;
  for (MetricAccumulator& a : per) sinks.push_back(&a);
  const std::vector<SimResult> ref = SimulateLanes(runs, Options(), sinks, isa);
  LaneMetricAccumulator lane(runs);
  const std::vector<SimResult> got = SimulateLanes(runs, Options(), &lane, isa);
  EXPECT_EQ(lane.size(), runs.size());
  int stopped = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string where = isa + " run " + std::to_string(i);
    EXPECT_EQ(ref[i].outcome, got[i].outcome) << where;
    stopped += ref[i].outcome != Outcome::kOk;
    ExpectSameMetrics(per[i].Result(), lane.Result(i), where);
  }
  return stopped;
}

TEST(LaneMetricAccumulator, EqualsPerRunAccumulatorsOnEveryKernel) {
  const std::vector<LaneRun> runs =
      Runs(PaperController::kSpnftsm, "paper-4.1", ReferenceFilter::kFd, 19);
  for (const std::string& isa : LaneIsas()) {
    const int stopped = ExpectSameAsPerRun(runs, isa);
    EXPECT_GE(stopped, 5) << isa << ": no run stopped early, the masking is not exercised";
    EXPECT_LT(stopped, 19) << isa;
  }
}

TEST(LaneMetricAccumulator, EqualsPerRunAccumulatorsWithObserver) {
  const std::vector<LaneRun> runs =
      Runs(PaperController::kRbfdospnftsm, "paper-4.2", ReferenceFilter::kAtd, 7);
  for (const std::string& isa : LaneIsas()) ExpectSameAsPerRun(runs, isa);
}

TEST(LaneMetricAccumulator, EqualsPerRunAccumulatorsOnAStepResponse) {
  // A step of 0.05 rad at 0 s (no jump for the filter to differentiate) from starts below, at and
  // above the target: the step-response folds (overshoot, rise_time, ss_error, u_rms) take every
  // direction of the move per lane.
  std::vector<LaneRun> runs =
      Runs(PaperController::kSpnftsm, "paper-4.1", ReferenceFilter::kFd, 11);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    ReferenceSpec& ref = runs[i].scenario.reference;
    ref.kind = ReferenceKind::kStep;
    ref.value = 0.0, ref.time = 0.0, ref.size = 0.05;
    if (i % 5 != 0) runs[i].scenario.x0[0] = 0.01 * (static_cast<double>(i) - 3.0);
  }
  runs[8].scenario.x0[0] = 0.05;  // at the target: nothing to move
  for (const std::string& isa : LaneIsas()) ExpectSameAsPerRun(runs, isa);
  LaneMetricAccumulator lane(runs);
  SimulateLanes(runs, Options(), &lane, LaneIsas().front());
  EXPECT_GT(lane.Result(1)[MetricId::kOvershoot],
            0.0);  // from -0.02 rad: past the target on the way up
  EXPECT_TRUE(lane.Result(1).Value(MetricId::kRiseTime).has_value());
  EXPECT_GT(lane.Result(9)[MetricId::kOvershoot],
            0.0);  // from 0.06 rad: past the target on the way down
  EXPECT_TRUE(lane.Result(9).Value(MetricId::kRiseTime).has_value());
  EXPECT_EQ(lane.Result(8).Value(MetricId::kRiseTime), 0.0);
}

TEST(LaneMetricAccumulator, WithoutSamplesEqualsAnEmptyAccumulator) {
  const std::vector<LaneRun> runs =
      Runs(PaperController::kRbfdospnftsm, "paper-4.2", ReferenceFilter::kAtd, 2);
  const LaneMetricAccumulator lane(runs);
  const MetricAccumulator empty(runs[1].scenario, true);
  ExpectSameMetrics(empty.Result(), lane.Result(1), "no samples");
  EXPECT_FALSE(lane.Result(1).Value(MetricId::kArrivalTime).has_value());
  EXPECT_TRUE(lane.Result(1).Value(MetricId::kObserverIse).has_value());
}

TEST(LaneMetricAccumulator, SamplesThatDoNotFitTheRunsAreALogicError) {
  const std::vector<LaneRun> runs =
      Runs(PaperController::kSpnftsm, "paper-4.1", ReferenceFilter::kFd, 3);
  LaneMetricAccumulator lane(runs);
  const double zero[kMaxLaneWidth] = {};
  const bool live[kMaxLaneWidth] = {true, true, true, true};
  LaneSamples s;
  s.width = 2, s.count = 2, s.live = live;
  s.x1 = s.r = s.xd = s.u = s.d_hat = s.d = zero;
  lane.OnSamples(s);  // runs 0 and 1
  s.first = 2, s.count = 2;
  try {
    lane.OnSamples(s);  // runs 2 and 3 of 3
    FAIL() << "no error";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(),
                 "LaneMetricAccumulator: samples of runs [2, +2) in groups of 2 do not fit its 3 "
                 "runs in groups of 2");
  }
  s.count = 1, s.width = 4;
  EXPECT_THROW(lane.OnSamples(s), std::logic_error);  // the width changed
  s.width = 2;
  lane.OnSamples(s);  // run 2
  EXPECT_EQ(lane.Result(0).samples, 1);
  EXPECT_EQ(lane.Result(2).samples, 1);
}

}  // namespace
}  // namespace smctune
