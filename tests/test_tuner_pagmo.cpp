// Tests of the batch path (BatchedProblem, StageTracker batches) and the pagmo back-end
// (tuner/backend_pagmo.cpp) on analytic problems; the evaluators themselves are tested in
// test_tuner_batch_evaluator.cpp.

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/math.hpp"
#include "objectives/cost.hpp"
#include "tuner/batch_evaluator.hpp"
#include "tuner/parameter_space.hpp"
#include "tuner/problem.hpp"
#include "tuner/tune.hpp"
#include "tuner/tuning_problem.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;
using Vec = std::vector<double>;

const std::vector<std::string> kPagmo = {"pagmo:cmaes", "pagmo:xnes", "pagmo:sade", "pagmo:de",
                                         "pagmo:pso_gen"};

/// sum (x - c)^2 on [0, 1]^n, optionally with g(x) = x0 + x1 - limit <= 0, and failing
/// (ok = false) where x0 < fail_below. Counts Evaluate and EvaluateBatch calls.
class Sphere : public Problem {
 public:
  explicit Sphere(Vec c) : c_(std::move(c)) {}
  std::size_t dim() const override { return c_.size(); }
  Vec lower_bounds() const override { return Vec(dim(), 0.0); }
  Vec upper_bounds() const override { return Vec(dim(), 1.0); }
  std::size_t num_constraints() const override { return constrained ? 1 : 0; }
  ProblemEvaluation Evaluate(const Vec& x) const override {
    ++evaluate_calls;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (!(x[i] >= 0.0 && x[i] <= 1.0)) ++outside_bounds;
    ProblemEvaluation e;
    if (x[0] < fail_below) {
      e.failure = "diverged";
      return e;
    }
    e.ok = true;
    for (std::size_t i = 0; i < x.size(); ++i) e.cost += (x[i] - c_[i]) * (x[i] - c_[i]);
    if (constrained) e.constraints = {x[0] + x[1] - limit};
    return e;
  }
  std::vector<ProblemEvaluation> EvaluateBatch(const std::vector<Vec>& xs) const override {
    ++batch_calls;
    {
      std::lock_guard<std::mutex> lk(mu_);
      batch_sizes.push_back(xs.size());
    }
    return Problem::EvaluateBatch(xs);
  }
  bool constrained = false;
  double limit = 0.8;
  double fail_below = -1.0;
  mutable std::atomic<long> evaluate_calls{0}, batch_calls{0}, outside_bounds{0};
  mutable std::vector<std::size_t> batch_sizes;

 private:
  Vec c_;
  mutable std::mutex mu_;
};

class Recorder : public EvaluationListener {
 public:
  explicit Recorder(long stop_after = -1) : stop_after_(stop_after) {}
  void OnEvaluation(const EvaluationRecord& rec) override {
    EXPECT_EQ(rec.index, static_cast<long>(records.size()));
    EXPECT_EQ(std::this_thread::get_id(), thread_);
    records.push_back(rec);
  }
  bool ShouldStop() const override {
    return stop_after_ >= 0 && static_cast<long>(records.size()) >= stop_after_;
  }
  std::vector<EvaluationRecord> records;

 private:
  long stop_after_;
  std::thread::id thread_ = std::this_thread::get_id();
};

StageOptions Options(const std::string& algorithm, long budget, unsigned long long seed = 3) {
  StageOptions o;
  o.algorithm = algorithm;
  o.max_evaluations = budget;
  o.seed = seed;
  o.xtol_rel = 0.0;  // run to the budget: the tests compare what the budget buys
  o.ftol_rel = 0.0;
  return o;
}

double MaxAbsDiff(const Vec& a, const Vec& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

void ExpectSameHistory(const Recorder& a, const Recorder& b) {
  ASSERT_EQ(a.records.size(), b.records.size());
  for (std::size_t i = 0; i < a.records.size(); ++i) {
    ASSERT_EQ(a.records[i].x.size(), b.records[i].x.size());
    for (std::size_t j = 0; j < a.records[i].x.size(); ++j)
      ASSERT_EQ(Bits(a.records[i].x[j]), Bits(b.records[i].x[j])) << "record " << i;
    ASSERT_EQ(a.records[i].eval.ok, b.records[i].eval.ok) << "record " << i;
    ASSERT_EQ(Bits(a.records[i].eval.cost), Bits(b.records[i].eval.cost)) << "record " << i;
  }
}

// ---------------------------------------------------------------- batch path

TEST(BatchEvaluator, BatchedProblemMatchesEvaluateBitForBit) {
  Sphere p({0.3, 0.7, 0.45, 0.6});
  p.constrained = true;
  p.fail_below = 0.1;
  std::vector<Vec> xs;
  for (int i = 0; i < 23; ++i)
    xs.push_back({0.04 * i, std::fmod(0.37 * i, 1.0), 0.5, std::fmod(0.11 * i, 1.0)});
  const ThreadBatchEvaluator ev(ThreadBatchOptions{3, ThreadBatchOptions::Schedule::kDynamic, 2});
  const BatchedProblem bp(p, ev);
  const auto batch = bp.EvaluateBatch(xs);
  const auto plain = p.Problem::EvaluateBatch(xs);
  ASSERT_EQ(batch.size(), xs.size());
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const ProblemEvaluation e = p.Evaluate(xs[i]);
    EXPECT_EQ(batch[i].ok, e.ok) << i;
    EXPECT_EQ(batch[i].failure, e.failure) << i;
    EXPECT_EQ(Bits(batch[i].cost), Bits(e.cost)) << i;
    EXPECT_EQ(batch[i].constraints, e.constraints) << i;
    EXPECT_EQ(Bits(plain[i].cost), Bits(e.cost)) << i;
  }
}

// ---------------------------------------------------------------- pagmo back-end

TEST(TunerPagmo, KnownAlgorithmsListThePagmoNames) {
  const auto& k = KnownAlgorithms();
  for (const auto& a : kPagmo) EXPECT_NE(std::find(k.begin(), k.end(), a), k.end()) << a;
  try {
    RunStage(Sphere({0.5}), Options("pagmo:nope", 10), {0.5});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("pagmo:nope"));
    EXPECT_THAT(e.what(), HasSubstr("pagmo:cmaes"));
  }
}

// Shifted sphere in [0,1]^4, minimum 0 at c, start in the far corner region. Budget 3000 with
// xtol = ftol = 0 (run to the budget or to a population flat to the last bit). Every algorithm
// converges geometrically on a sphere (the ES step size and the DE/PSO spread shrink by a
// constant factor per generation), and 280-375 generations are plenty: the errors measured
// with seed 3 were 1e-16 (cmaes, sade: 0), 8e-15 (de), 1e-12 (xnes), 1.3e-10 (pso_gen).
// 1e-6 is four orders above the worst and still far below any useful gain resolution.
TEST(TunerPagmo, ShiftedSphereEveryAlgorithm) {
  const Vec c = {0.3, 0.7, 0.45, 0.6};
  for (const auto& a : kPagmo) {
    SCOPED_TRACE(a);
    Sphere p(c);
    const StageResult r = RunStage(p, Options(a, 3000), {0.9, 0.1, 0.9, 0.1});
    ASSERT_EQ(r.best_x.size(), 4u) << r.message;
    EXPECT_LE(MaxAbsDiff(r.best_x, c), 1e-6) << r.message;
    EXPECT_LE(r.evaluations, 3000);
    EXPECT_EQ(p.outside_bounds.load(), 0);
    // Every evaluation went through Problem::EvaluateBatch and the batches were populations.
    long in_batches = 0;
    for (std::size_t s : p.batch_sizes) in_batches += static_cast<long>(s);
    EXPECT_EQ(in_batches, r.evaluations);
    EXPECT_THAT(r.message, ::testing::Not(HasSubstr("not in their generation's batch")));
  }
}

// min sum (x - c)^2, c = (0.6, 0.6, 0.3, 0.3), s.t. x0 + x1 <= 0.8: the optimum is
// x = (0.4, 0.4, 0.3, 0.3), cost 0.08. The penalty minimiser with weight mu lies at
// x0 = x1 = (0.6 + 0.8 mu) / (1 + 2 mu), violating g by 0.4 / (1 + 2 mu); with mu = 1e7 that
// is 2e-8 < constraint_tol 1e-6, so the best feasible point converges to the true optimum.
// Along g the cost changes by dcost/dg = -0.4, so a point feasible within constraint_tol may
// lie 4e-7 below 0.08; measured (seed 3): -3.8e-7 .. -2.3e-7 for cmaes, xnes, sade, de and
// +2.9e-6 for pso_gen. 1e-5 is three times the worst.
TEST(TunerPagmo, ConstrainedByPenalty) {
  for (const auto& a : kPagmo) {
    SCOPED_TRACE(a);
    Sphere p({0.6, 0.6, 0.3, 0.3});
    p.constrained = true;
    StageOptions o = Options(a, 4000);
    o.penalty_mu = 1e7;
    const StageResult r = RunStage(p, o, {0.1, 0.1, 0.9, 0.9});
    ASSERT_FALSE(r.best_x.empty()) << r.message;
    EXPECT_LE(r.best.constraints[0], o.constraint_tol);
    EXPECT_NEAR(r.best.cost, 0.08, 1e-5) << r.message;
  }
}

TEST(TunerPagmo, SameSeedSameHistoryOtherSeedOtherHistory) {
  for (const auto& a : kPagmo) {
    SCOPED_TRACE(a);
    Sphere p({0.3, 0.7, 0.45, 0.6});
    Recorder r1, r2, r3;
    RunStage(p, Options(a, 300, 11), {0.5, 0.5, 0.5, 0.5}, &r1);
    RunStage(p, Options(a, 300, 11), {0.5, 0.5, 0.5, 0.5}, &r2);
    RunStage(p, Options(a, 300, 12), {0.5, 0.5, 0.5, 0.5}, &r3);
    ExpectSameHistory(r1, r2);
    ASSERT_GT(r1.records.size(), 1u);
    EXPECT_NE(r1.records[1].x, r3.records[1].x);
  }
}

TEST(TunerPagmo, HistoryIdenticalWithSerialAndThreadedBatches) {
  for (const auto& a : kPagmo) {
    SCOPED_TRACE(a);
    Sphere p({0.3, 0.7, 0.45, 0.6});
    p.constrained = true;
    p.fail_below = 0.15;  // failures too, so ranking of failed points is exercised
    Recorder serial, threaded, stat;
    RunStage(p, Options(a, 400), {0.5, 0.5, 0.5, 0.5}, &serial);
    const ThreadBatchEvaluator dyn(
        ThreadBatchOptions{3, ThreadBatchOptions::Schedule::kDynamic, 1});
    const ThreadBatchEvaluator st(ThreadBatchOptions{2, ThreadBatchOptions::Schedule::kStatic, 1});
    const StageResult rt =
        RunStage(BatchedProblem(p, dyn), Options(a, 400), {0.5, 0.5, 0.5, 0.5}, &threaded);
    RunStage(BatchedProblem(p, st), Options(a, 400), {0.5, 0.5, 0.5, 0.5}, &stat);
    ExpectSameHistory(serial, threaded);
    ExpectSameHistory(serial, stat);
    EXPECT_EQ(static_cast<long>(threaded.records.size()), rt.evaluations);
  }
}

// The budget rule: P initial points plus G = (B - P) / P generations of P, never above B.
TEST(TunerPagmo, BudgetIsNeverExceeded) {
  for (const auto& a : kPagmo) {
    for (long b : {1L, 3L, 6L, 9L, 23L, 100L, 257L}) {
      SCOPED_TRACE(a + " budget " + std::to_string(b));
      Sphere p({0.3, 0.7, 0.45, 0.6});
      Recorder rec;
      const StageResult r = RunStage(p, Options(a, b), {0.5, 0.5, 0.5, 0.5}, &rec);
      EXPECT_LE(r.evaluations, b);
      EXPECT_EQ(p.evaluate_calls.load(), r.evaluations);
      EXPECT_EQ(static_cast<long>(rec.records.size()), r.evaluations);
      EXPECT_GE(r.evaluations, std::min(b, 2 * b / 3)) << r.message;  // uses most of it
      EXPECT_EQ(r.termination, StageTermination::kBudget) << r.message;
    }
  }
}

TEST(TunerPagmo, StartPointIsTheFirstIndividual) {
  for (const auto& a : kPagmo) {
    SCOPED_TRACE(a);
    const Vec c = {0.3, 0.7, 0.45, 0.6};
    Sphere p(c);
    Recorder rec;
    const StageResult r = RunStage(p, Options(a, 60), {0.3, 0.7, 0.45, 7.0}, &rec);
    ASSERT_FALSE(rec.records.empty());
    EXPECT_EQ(rec.records[0].x, (Vec{0.3, 0.7, 0.45, 1.0}));  // clamped into the bounds
    EXPECT_LE(r.best.cost, 0.16 + 1e-15);                     // never worse than the start
  }
}

TEST(TunerPagmo, ListenerStopsBetweenEvaluations) {
  for (const auto& a : kPagmo) {
    SCOPED_TRACE(a);
    Sphere p({0.3, 0.7, 0.45, 0.6});
    Recorder rec(40);
    const StageResult r = RunStage(p, Options(a, 1000), {0.5, 0.5, 0.5, 0.5}, &rec);
    EXPECT_EQ(r.termination, StageTermination::kStopped) << r.message;
    // Points are recorded one by one except whole bfe batches (pso_gen: one swarm of 10).
    EXPECT_GE(r.evaluations, 40);
    EXPECT_LE(r.evaluations, a == "pagmo:pso_gen" ? 50 : 40);
    EXPECT_FALSE(r.best_x.empty());
  }
}

TEST(TunerPagmo, FailuresAreNeverTheBest) {
  for (const auto& a : kPagmo) {
    SCOPED_TRACE(a);
    // The unconstrained optimum x0 = 0.3 lies in the failing region x0 < 0.4.
    Sphere p({0.3, 0.7, 0.45, 0.6});
    p.fail_below = 0.4;
    Recorder rec;
    const StageResult r = RunStage(p, Options(a, 1500), {0.8, 0.5, 0.5, 0.5}, &rec);
    ASSERT_FALSE(r.best_x.empty());
    EXPECT_GE(r.best_x[0], 0.4);
    EXPECT_TRUE(std::any_of(rec.records.begin(), rec.records.end(),
                            [](const EvaluationRecord& e) { return !e.eval.ok; }));
    // The boundary optimum (0.4, 0.7, 0.45, 0.6) has cost 0.01.
    EXPECT_NEAR(r.best.cost, 0.01, 1e-3) << r.message;
  }
}

TEST(TunerPagmo, ConvergesOnAFlatPopulation) {
  Sphere p({0.3, 0.7, 0.45, 0.6});
  StageOptions o = Options("pagmo:cmaes", 100000);
  o.xtol_rel = 1e-6;
  o.ftol_rel = 1e-10;
  const StageResult r = RunStage(p, o, {0.5, 0.5, 0.5, 0.5});
  EXPECT_EQ(r.termination, StageTermination::kConverged) << r.message;
  EXPECT_LT(r.evaluations, 100000);
  EXPECT_LE(MaxAbsDiff(r.best_x, {0.3, 0.7, 0.45, 0.6}), 1e-4);
}

// The tune driver with a pagmo pipeline: the history is the same whether the candidates of a
// generation run on the start's thread or on three batch threads, and the pagmo stage improves
// on the paper's cost within the constraints.
TEST(TunerPagmo, TuneHistoryIndependentOfBatchThreads) {
  std::vector<FreeParameter> free;
  for (const char* n : {"alpha1", "k3", "k4", "k"})
    free.push_back(ParameterSpace::DefaultBounds(n));
  Scenario sc = BuiltinScenario("paper-4.1");
  sc.duration = 1.0;
  CostSpec cost;
  cost.terms = ParseObjective("iae=1,ise=1");
  for (const char* c : {"u_max<=50", "tv_u<=1x", "effort<=1x"})
    cost.constraints.push_back(ParseConstraint(c));
  SimOptions sim;
  sim.fail_on_b_floor = true;
  const SimulationTuningProblem p(
      TuningSetup{ParameterSpace(PaperPreset(PaperController::kRbfdospnftsm), free),
                  {sc},
                  sim,
                  cost,
                  0.5,
                  1,
                  1e3,
                  {}});
  TuneOptions o;
  o.pipeline = ParsePipeline("pagmo:cmaes,LN_BOBYQA");
  o.budget = 150;
  o.starts = 1;
  o.seed = 5;
  const TuneResult a = RunTune(p, o);
  o.batch_threads = 3;
  const TuneResult b = RunTune(p, o);
  ASSERT_TRUE(a.found);
  ASSERT_EQ(a.history.size(), b.history.size());
  EXPECT_LE(a.evaluations, 150);
  for (std::size_t i = 0; i < a.history.size(); ++i) {
    EXPECT_EQ(a.history[i].values, b.history[i].values) << i;
    EXPECT_EQ(a.history[i].eval.cost, b.history[i].eval.cost) << i;
    EXPECT_EQ(a.history[i].stage, b.history[i].stage) << i;
  }
  EXPECT_LT(a.tuned.eval.cost, p.paper_cost());
  EXPECT_TRUE(a.tuned.eval.Feasible(1e-9));
  o.batch_threads = 0;
  EXPECT_THROW(RunTune(p, o), InputError);
}

}  // namespace
}  // namespace smctune
