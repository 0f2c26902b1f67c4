// SimulationTuningProblem::EvaluateBatch against per-candidate Evaluate: bit for bit on a mix
// of good and failing candidates (invalid coordinates, the a-priori stiffness check, failed
// simulations, tolerated failures inside an aggregated group), for the serial evaluator and 1,
// 2 and 3 threads, one run at a time and on SIMD lanes; the run codec; the study store's batch
// path.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <random>

#include "core/batch_simulator.hpp"
#include "core/math.hpp"
#include "objectives/cost.hpp"
#include "temp_dir.hpp"
#include "tuner/batch_evaluator.hpp"
#include "tuner/study_store.hpp"
#include "tuner/tuning_problem.hpp"

namespace smctune {
namespace {

namespace fs = std::filesystem;

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!SameBits(a[i], b[i])) return false;
  return true;
}

void ExpectSameEvaluation(const ProblemEvaluation& a, const ProblemEvaluation& b,
                          const std::string& where) {
  EXPECT_EQ(a.ok, b.ok) << where;
  EXPECT_EQ(a.failure, b.failure) << where;
  EXPECT_TRUE(SameBits(a.cost, b.cost)) << where << ": " << a.cost << " vs " << b.cost;
  EXPECT_TRUE(SameBits(a.constraints, b.constraints)) << where;
  EXPECT_TRUE(SameBits(a.extras, b.extras)) << where;  // NaN where a scenario failed
}

// paper-4.1 alone (a group of one) and three perturbed 1-s paper-4.1 runs aggregated by their
// 0.5-quantile, one failure in three tolerated: every branch of the combination step.
TuningSetup MixedSetup(std::shared_ptr<const BatchEvaluator> evaluator) {
  std::vector<FreeParameter> free;
  for (const char* n : {"alpha1", "k3", "k4", "k", "observer.R"})
    free.push_back(ParameterSpace::DefaultBounds(n));
  free.back().hi = 5000.0;  // observer poles beyond RK4's margin at the top: stiffness failures
  std::vector<Scenario> sc;
  Scenario s = BuiltinScenario("paper-4.1");
  s.duration = 1.0;
  sc.push_back(s);
  for (int i = 0; i < 3; ++i) {
    Scenario v = s;
    v.name = "variant-" + std::to_string(i);
    v.x0[0] = 0.05 + 0.4 * i;  // the last one starts far out, where weak gains fall over
    v.disturbance.amplitude = 2.0 + 3.0 * i;
    sc.push_back(v);
  }
  CostSpec cost;
  cost.terms = ParseObjective("iae=1,ise=1");
  for (const char* c : {"u_max<=50", "tv_u<=1x", "effort<=1x"})
    cost.constraints.push_back(ParseConstraint(c));
  SimOptions sim;
  sim.fail_on_b_floor = true;
  TuningSetup setup{ParameterSpace(PaperPreset(PaperController::kRbfdospnftsm), free),
                    sc,
                    sim,
                    cost,
                    0.5,
                    1,
                    1e3,
                    {{"paper-4.1", 0, 1, Aggregation{}, 0.0},
                     {"variants", 1, 3, ParseAggregation("quantile:0.5"), 0.34}},
                    std::move(evaluator)};
  return setup;
}

// Points that reach every kind of outcome: the base gains, seeded random points, the corners
// of the cube, and malformed points (wrong dimension, NaN) that fail before any simulation.
std::vector<std::vector<double>> MixedPoints(const SimulationTuningProblem& p) {
  std::vector<std::vector<double>> xs;
  xs.push_back(p.setup().space.Encode(p.setup().space.base()));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    std::vector<double> x(p.dim());
    for (double& v : x) v = u01(rng);
    xs.push_back(x);
  }
  xs.push_back(std::vector<double>(p.dim(), 0.0));
  xs.push_back(std::vector<double>(p.dim(), 1.0));
  xs.push_back({0.5});                                       // wrong dimension
  xs.push_back(std::vector<double>(p.dim(), std::nan("")));  // not a point
  return xs;
}

TEST(TunerEvaluateBatch, BatchEqualsEvaluateBitForBitForAnyEvaluator) {
  const SimulationTuningProblem serial(MixedSetup(std::make_shared<SerialBatchEvaluator>()));
  const std::vector<std::vector<double>> xs = MixedPoints(serial);
  std::vector<ProblemEvaluation> one;
  for (const auto& x : xs) one.push_back(serial.Evaluate(x));
  // The mix really holds good points and every way of failing.
  std::map<std::string, int> kinds;
  int tolerated = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const ProblemEvaluation& e = one[i];
    ++kinds[e.ok ? "ok" : e.failure.substr(0, e.failure.find(':'))];
    if (e.ok)
      for (double v : e.extras) tolerated += std::isnan(v) ? 1 : 0;
    // Evaluate is the explicit-config path's evaluation (where a config exists).
    if (xs[i].size() == serial.dim() && !std::isnan(xs[i][0]))
      ExpectSameEvaluation(serial.EvaluateConfig(serial.setup().space.Decode(xs[i])).eval, e,
                           "config " + std::to_string(i));
  }
  EXPECT_GE(kinds["ok"], 3);
  EXPECT_GE(kinds["step_size_check"], 1);
  EXPECT_GE(kinds["exception"] + kinds["invalid"], 2);
  EXPECT_GE(static_cast<int>(kinds.size()), 5) << "need simulation failures too";
  EXPECT_GE(tolerated, 1) << "a tolerated failure inside the aggregated group";
  // The lane kernel takes these runs (so the lane evaluators below do simulate on lanes).
  const LaneRun first{serial.setup().space.base(), serial.setup().scenarios[0]};
  ASSERT_EQ(LaneStructureError(first, first, serial.setup().sim), "");
  // {threads (0: serial), lanes}: one by one, and lane groups of 3, 4 and the kernel's width.
  for (auto [threads, lanes] : std::vector<std::pair<int, int>>{
           {0, 1}, {1, 1}, {2, 1}, {3, 1}, {0, LaneWidth()}, {0, 3}, {2, 4}, {3, LaneWidth()}}) {
    std::shared_ptr<const BatchEvaluator> ev;
    if (threads == 0) {
      ev = std::make_shared<SerialBatchEvaluator>(lanes);
    } else {
      ThreadBatchOptions o;
      o.threads = threads;
      o.lanes = lanes;
      o.schedule = threads == 2 ? ThreadBatchOptions::Schedule::kStatic
                                : ThreadBatchOptions::Schedule::kDynamic;
      ev = std::make_shared<ThreadBatchEvaluator>(o);
    }
    const SimulationTuningProblem p(MixedSetup(ev));
    const std::vector<ProblemEvaluation> batch = p.EvaluateBatch(xs);
    ASSERT_EQ(batch.size(), xs.size());
    for (std::size_t i = 0; i < xs.size(); ++i)
      ExpectSameEvaluation(batch[i], one[i], "point " + std::to_string(i) + ", " + ev->name());
    // And through the problem's own Evaluate with that evaluator.
    ExpectSameEvaluation(p.Evaluate(xs[1]), one[1], "Evaluate on " + ev->name());
  }
  EXPECT_TRUE(serial.EvaluateBatch({}).empty());
}

// An evaluator that computes the items of a serialised batch in reverse order, each through a
// copy of the payload (as another process would): the results still land by index.
class ReversingEvaluator final : public BatchEvaluator {
 public:
  void Run(std::size_t n, const RangeFn& range) const override {
    for (std::size_t i = n; i-- > 0;) range(i, i + 1);
  }
  using BatchEvaluator::RunSerialised;
  std::vector<std::string> RunSerialised(std::size_t n, const std::string& payload,
                                         const SerialRangeFn& range) const override {
    std::vector<std::string> out(n);
    for (std::size_t i = n; i-- > 0;) out[i] = range(std::string(payload), i, i + 1).at(0);
    ++batches;
    return out;
  }
  int concurrency() const override { return 1; }
  std::string name() const override { return "reversing"; }
  mutable int batches = 0;
};

TEST(TunerEvaluateBatch, OneSerialisedBatchPerCallInAnyItemOrder) {
  auto rev = std::make_shared<ReversingEvaluator>();
  const SimulationTuningProblem p(MixedSetup(rev));
  const SimulationTuningProblem serial(MixedSetup(std::make_shared<SerialBatchEvaluator>()));
  const std::vector<std::vector<double>> xs = MixedPoints(p);
  const int before = rev->batches;
  const std::vector<ProblemEvaluation> batch = p.EvaluateBatch(xs);
  EXPECT_EQ(rev->batches, before + 1);  // every survivor's scenarios in one batch
  for (std::size_t i = 0; i < xs.size(); ++i)
    ExpectSameEvaluation(batch[i], serial.Evaluate(xs[i]), "point " + std::to_string(i));
}

TEST(TunerEvaluateBatch, RunCodecRoundTripsExactlyAndRejectsTruncatedBytes) {
  Metrics m;
  m.Set(MetricId::kIse, 1.0 / 3.0);
  m.Set(MetricId::kIae, 5e-324);  // a denormal survives
  m.Set(MetricId::kItae, -0.0);
  m.Set(MetricId::kUMax, 48.357);
  m.Set(MetricId::kTvU, 1e300);
  m.samples = 8001;
  m.Set(MetricId::kObserverIse, 2.5e-7);  // arrival_time stays absent
  Outcome o = Outcome::kOk;
  Metrics back;
  const std::string bytes = EncodeRun(Outcome::kDiverged, m);
  DecodeRun(bytes, &o, &back);
  EXPECT_EQ(o, Outcome::kDiverged);
  EXPECT_EQ(back.samples, 8001);
  EXPECT_FALSE(back.Value(MetricId::kArrivalTime).has_value());
  for (const MetricDef& def : kMetricTable) {
    ASSERT_EQ(back.Value(def.id).has_value(), m.Value(def.id).has_value()) << def.name;
    if (m.Value(def.id)) {
      EXPECT_TRUE(SameBits(*back.Value(def.id), *m.Value(def.id))) << def.name;
    }
  }
  EXPECT_THROW(DecodeRun(bytes.substr(0, bytes.size() - 1), &o, &back), std::runtime_error);
  EXPECT_THROW(DecodeRun(bytes + "x", &o, &back), std::runtime_error);
}

TEST(TunerEvaluateBatch, StudyStoreAnswersStoredPointsAndBatchesTheRest) {
  const test_util::TempDir tmp("smctune_batch_store_");
  const fs::path db = tmp / "study.db";
  {
    const SimulationTuningProblem p(MixedSetup(std::make_shared<SerialBatchEvaluator>()));
    const std::vector<std::vector<double>> xs = MixedPoints(p);
    StudyStore store(db.string());
    const CachedProblem cached(p, &store);
    const std::vector<std::vector<double>> first(xs.begin(), xs.begin() + 5);
    for (const auto& x : first) cached.Evaluate(x);
    EXPECT_EQ(cached.misses(), 5);
    const std::vector<ProblemEvaluation> all = cached.EvaluateBatch(xs);
    EXPECT_EQ(cached.hits(), 5);
    EXPECT_EQ(cached.misses(), static_cast<long>(xs.size()));
    for (std::size_t i = 0; i < xs.size(); ++i)
      ExpectSameEvaluation(all[i], p.Evaluate(xs[i]), "point " + std::to_string(i));
    cached.EvaluateBatch(xs);  // now every point is stored
    EXPECT_EQ(cached.hits(), 5 + static_cast<long>(xs.size()));
  }
}

}  // namespace
}  // namespace smctune
