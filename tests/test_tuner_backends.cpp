// Tests of RunStage() and its NLopt / Ceres adapters on small analytic problems.
// Longer than the ~400-line guide: one case per NLopt algorithm family, per constraint route
// (native, AUGLAG, penalty) and per Ceres path, sharing the analytic problems defined at the top;
// splitting it would duplicate those problems.

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlopt.hpp>

#include "core/math.hpp"
#include "tuner/problem.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;

using Vec = std::vector<double>;

/// Thread-safe counter that can be copied (so problems can be returned by value).
class Counter {
 public:
  Counter() = default;
  Counter(const Counter& o) : v_(o.load()) {}
  Counter& operator=(const Counter& o) {
    v_ = o.load();
    return *this;
  }
  Counter& operator=(long v) {
    v_ = v;
    return *this;
  }
  void operator++() const { ++v_; }
  long load() const { return v_.load(); }

 private:
  mutable std::atomic<long> v_{0};
};

/// A Problem built from lambdas. Counts Evaluate / Residuals calls (thread-safe) and, when
/// record_points is set, records every point it is asked about and whether it was in bounds.
class FnProblem : public Problem {
 public:
  using CostFn = std::function<double(const Vec&)>;
  using ConstraintFn = std::function<Vec(const Vec&)>;
  using OkFn = std::function<bool(const Vec&)>;
  using ResidualFn = std::function<bool(const Vec&, Vec*)>;

  FnProblem(Vec lo, Vec hi, CostFn cost) : lo_(std::move(lo)), hi_(std::move(hi)), cost_(cost) {}

  std::size_t dim() const override { return lo_.size(); }
  Vec lower_bounds() const override { return lo_; }
  Vec upper_bounds() const override { return hi_; }
  std::size_t num_constraints() const override { return num_constraints_; }

  ProblemEvaluation Evaluate(const Vec& x) const override {
    ++evaluate_calls;
    Note(x);
    if (throw_if_ && throw_if_(x)) throw std::runtime_error("boom");
    ProblemEvaluation e;
    if (ok_ && !ok_(x)) {
      e.ok = false;
      e.failure = "diverged";
      return e;
    }
    e.ok = true;
    e.cost = cost_(x);
    if (constraints_) e.constraints = constraints_(x);
    return e;
  }

  bool has_residuals() const override { return static_cast<bool>(residuals_); }
  std::size_t num_residuals() const override { return num_residuals_; }
  bool Residuals(const Vec& x, Vec* r) const override {
    ++residual_calls;
    Note(x);
    if (throw_if_ && throw_if_(x)) throw std::runtime_error("boom");
    return residuals_(x, r);
  }

  FnProblem& WithConstraints(std::size_t m, ConstraintFn g) {
    num_constraints_ = m;
    constraints_ = std::move(g);
    return *this;
  }
  FnProblem& WithOk(OkFn ok) {
    ok_ = std::move(ok);
    return *this;
  }
  FnProblem& ThrowIf(OkFn t) {
    throw_if_ = std::move(t);
    return *this;
  }
  FnProblem& WithResiduals(std::size_t m, ResidualFn r) {
    num_residuals_ = m;
    residuals_ = std::move(r);
    return *this;
  }

  bool record_points = false;
  Counter evaluate_calls;
  Counter residual_calls;
  Counter outside_bounds;
  mutable std::vector<Vec> points;  // only with record_points (single-threaded use)

 private:
  void Note(const Vec& x) const {
    for (std::size_t i = 0; i < x.size(); ++i)
      if (!(x[i] >= lo_[i] && x[i] <= hi_[i])) ++outside_bounds;
    if (record_points) points.push_back(x);
  }

  Vec lo_, hi_;
  CostFn cost_;
  std::size_t num_constraints_ = 0;
  ConstraintFn constraints_;
  OkFn ok_;
  OkFn throw_if_;
  std::size_t num_residuals_ = 0;
  ResidualFn residuals_;
};

class RecordingListener : public EvaluationListener {
 public:
  explicit RecordingListener(long stop_after = -1) : stop_after_(stop_after) {}
  void OnEvaluation(const EvaluationRecord& rec) override {
    EXPECT_EQ(std::this_thread::get_id(), thread_) << "listener called from another thread";
    if (!records.empty()) {
      EXPECT_GT(rec.index, records.back().index);
    }
    records.push_back(rec);
    if (!rec.eval.ok) ++failures;
  }
  bool ShouldStop() const override {
    return stop_after_ >= 0 && static_cast<long>(records.size()) >= stop_after_;
  }
  std::vector<EvaluationRecord> records;
  long failures = 0;

 private:
  long stop_after_;
  std::thread::id thread_ = std::this_thread::get_id();
};

std::vector<std::string> NloptAlgorithms() {
  std::vector<std::string> v;
  for (const auto& a : KnownAlgorithms())
    if (a != "ceres" && a.rfind("pagmo:", 0) != 0) v.push_back(a);
  return v;
}

bool IsGlobal(const std::string& a) { return a.rfind("GN_", 0) == 0 || a.rfind("MLSL:", 0) == 0; }

FnProblem ShiftedQuadratic() {
  FnProblem p({0.0, 0.0}, {1.0, 1.0}, [](const Vec& x) {
    return (x[0] - 0.3) * (x[0] - 0.3) + (x[1] - 0.7) * (x[1] - 0.7);
  });
  p.WithResiduals(2, [](const Vec& x, Vec* r) {
    (*r)[0] = x[0] - 0.3;
    (*r)[1] = x[1] - 0.7;
    return true;
  });
  return p;
}

double Dist(const Vec& a, const Vec& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

/// A seed-sensitive 2-D function (Rastrigin-like) for the determinism tests.
FnProblem Bumpy() {
  return FnProblem({-3.0, -3.0}, {3.0, 3.0}, [](const Vec& x) {
    double s = 20.0;
    for (double v : x) s += v * v - 10.0 * std::cos(2.0 * std::numbers::pi * v);
    return s;
  });
}

void ExpectBitIdentical(const StageResult& a, const StageResult& b) {
  ASSERT_EQ(a.best_x.size(), b.best_x.size());
  for (std::size_t i = 0; i < a.best_x.size(); ++i)
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.best_x[i]), std::bit_cast<std::uint64_t>(b.best_x[i]))
        << "coordinate " << i;
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.best.cost), std::bit_cast<std::uint64_t>(b.best.cost));
  EXPECT_EQ(a.evaluations, b.evaluations);
}

// ---------------------------------------------------------------------------------------------

TEST(TunerBackends, ToStringNamesEveryTermination) {
  EXPECT_EQ(ToString(StageTermination::kConverged), "converged");
  EXPECT_EQ(ToString(StageTermination::kBudget), "budget");
  EXPECT_EQ(ToString(StageTermination::kStopped), "stopped");
  EXPECT_EQ(ToString(StageTermination::kNoFeasible), "no-feasible");
  EXPECT_EQ(ToString(StageTermination::kFailure), "failure");
}

TEST(TunerBackends, KnownAlgorithmsListsEveryBackend) {
  const auto& k = KnownAlgorithms();
  for (const char* name :
       {"GN_DIRECT_L", "GN_CRS2_LM", "GN_ISRES", "GN_ESCH", "LN_BOBYQA", "LN_COBYLA", "LN_SBPLX",
        "LN_NELDERMEAD", "MLSL:LN_BOBYQA", "AUGLAG:LN_BOBYQA", "AUGLAG:LN_COBYLA", "ceres"})
    EXPECT_NE(std::find(k.begin(), k.end(), name), k.end()) << name;
}

// (1) Every NLopt algorithm finds the minimum (0.3, 0.7) of a shifted quadratic on [0,1]^2.
// Tolerances by class: the local solvers (and the composites, which end in a local solver)
// converge to the tolerance they are given (xtol_rel 1e-8 -> 1e-5 is generous); DIRECT-L
// converges by subdividing the box (error ~ its smallest rectangle, 1e-3 after 3000 evals);
// the stochastic population methods (CRS2, ISRES, ESCH) only get as close as their random
// sampling allows within the budget, so they get 2e-2 (ESCH, a plain evolution strategy, is the
// slowest of them).
TEST(TunerBackends, ShiftedQuadraticEveryNloptAlgorithm) {
  const FnProblem p = ShiftedQuadratic();
  for (const std::string& a : NloptAlgorithms()) {
    SCOPED_TRACE(a);
    StageOptions o;
    o.algorithm = a;
    o.max_evaluations = IsGlobal(a) ? 3000 : 500;
    o.xtol_rel = 1e-8;
    o.ftol_rel = 1e-12;
    o.seed = 42;
    const StageResult r = RunStage(p, o, {0.9, 0.1});
    ASSERT_EQ(r.best_x.size(), 2u) << r.message;
    EXPECT_TRUE(r.termination == StageTermination::kConverged ||
                r.termination == StageTermination::kBudget)
        << ToString(r.termination) << ": " << r.message;
    EXPECT_LE(r.evaluations, o.max_evaluations);
    double tol = 1e-5;
    if (a == "GN_DIRECT_L") tol = 1e-3;
    if (a == "GN_CRS2_LM" || a == "GN_ISRES" || a == "GN_ESCH") tol = 2e-2;
    EXPECT_LT(Dist(r.best_x, {0.3, 0.7}), tol)
        << "best (" << r.best_x[0] << ", " << r.best_x[1] << ") " << r.message;
    EXPECT_TRUE(r.best.ok);
    EXPECT_DOUBLE_EQ(r.best.cost, p.Evaluate(r.best_x).cost);
  }
}

// (2) Rosenbrock from the classic start (-1.2, 1) with the local solvers.
TEST(TunerBackends, RosenbrockLocalSolvers) {
  const FnProblem p({-2.0, -2.0}, {2.0, 2.0}, [](const Vec& x) {
    return 100.0 * (x[1] - x[0] * x[0]) * (x[1] - x[0] * x[0]) + (1.0 - x[0]) * (1.0 - x[0]);
  });
  for (const char* a : {"LN_BOBYQA", "LN_SBPLX", "LN_NELDERMEAD", "LN_COBYLA"}) {
    SCOPED_TRACE(a);
    StageOptions o;
    o.algorithm = a;
    o.max_evaluations = 20000;
    o.xtol_rel = 1e-10;
    o.ftol_rel = 1e-14;
    const StageResult r = RunStage(p, o, {-1.2, 1.0});
    ASSERT_EQ(r.best_x.size(), 2u) << r.message;
    // The valley is flat along its floor: 1e-3 in x is a cost of ~1e-7.
    EXPECT_LT(Dist(r.best_x, {1.0, 1.0}), 1e-3)
        << r.best_x[0] << ", " << r.best_x[1] << " " << r.message;
  }
}

// (3) min (x-1)^2 + (y-1)^2 s.t. x + y - 1 <= 0 on [0,1]^2: optimum (0.5, 0.5) on the boundary.
FnProblem ConstrainedProblem() {
  FnProblem p({0.0, 0.0}, {1.0, 1.0}, [](const Vec& x) {
    return (x[0] - 1.0) * (x[0] - 1.0) + (x[1] - 1.0) * (x[1] - 1.0);
  });
  p.WithConstraints(1, [](const Vec& x) { return Vec{x[0] + x[1] - 1.0}; });
  return p;
}

TEST(TunerBackends, ConstrainedNativeAlgorithms) {
  const FnProblem p = ConstrainedProblem();
  for (const char* a : {"LN_COBYLA", "GN_ISRES", "AUGLAG:LN_BOBYQA", "AUGLAG:LN_COBYLA"}) {
    SCOPED_TRACE(a);
    StageOptions o;
    o.algorithm = a;
    o.max_evaluations = std::string(a) == "GN_ISRES" ? 5000 : 2000;
    o.xtol_rel = 1e-10;
    o.ftol_rel = 1e-14;
    o.constraint_tol = 1e-8;
    const StageResult r = RunStage(p, o, {0.1, 0.2});
    ASSERT_EQ(r.best_x.size(), 2u) << r.message;
    EXPECT_LE(r.best.constraints.at(0), o.constraint_tol);
    // ISRES is stochastic: it samples close to the boundary but not onto it.
    const double tol = std::string(a) == "GN_ISRES" ? 2e-2 : 1e-4;
    EXPECT_LT(Dist(r.best_x, {0.5, 0.5}), tol)
        << r.best_x[0] << ", " << r.best_x[1] << " " << r.message;
  }
}

// The penalty wrapper (LN_BOBYQA has no constraints): its minimiser is infeasible by
// g = 1/(1 + 2 mu) here, so with mu = 1e3 (g ~ 5e-4 > constraint_tol) the best *feasible*
// point is some point seen on the way, near but not at the optimum; with mu = 1e8 the penalty
// minimiser is within constraint_tol = 1e-6 and the best is the optimum.
TEST(TunerBackends, ConstrainedPenaltyWrapper) {
  const FnProblem p = ConstrainedProblem();
  StageOptions o;
  o.algorithm = "LN_BOBYQA";
  o.max_evaluations = 2000;
  o.xtol_rel = 1e-12;
  o.ftol_rel = 1e-15;
  {
    o.penalty_mu = 1e3;
    const StageResult r = RunStage(p, o, {0.1, 0.2});
    ASSERT_EQ(r.best_x.size(), 2u) << r.message;
    EXPECT_LE(r.best.constraints.at(0), o.constraint_tol);
    EXPECT_LT(Dist(r.best_x, {0.5, 0.5}), 5e-2) << r.best_x[0] << ", " << r.best_x[1];
  }
  {
    o.penalty_mu = 1e8;
    const StageResult r = RunStage(p, o, {0.1, 0.2});
    ASSERT_EQ(r.best_x.size(), 2u) << r.message;
    EXPECT_LE(r.best.constraints.at(0), o.constraint_tol);
    EXPECT_LT(Dist(r.best_x, {0.5, 0.5}), 1e-5) << r.best_x[0] << ", " << r.best_x[1];
  }
}

// NLopt asks for the objective and each constraint separately at the same x; the cache makes
// that one problem evaluation per point.
TEST(TunerBackends, NativeConstraintsEvaluateEachPointOnce) {
  FnProblem p = ConstrainedProblem();
  p.WithConstraints(3, [](const Vec& x) { return Vec{x[0] + x[1] - 1.0, -x[0], x[0] - 2.0}; });
  for (const char* a : {"LN_COBYLA", "GN_ISRES", "AUGLAG:LN_BOBYQA"}) {
    SCOPED_TRACE(a);
    p.evaluate_calls = 0;
    RecordingListener l;
    StageOptions o;
    o.algorithm = a;
    o.max_evaluations = 300;
    const StageResult r = RunStage(p, o, {0.1, 0.2}, &l);
    EXPECT_GT(r.evaluations, 10);
    EXPECT_EQ(p.evaluate_calls.load(), r.evaluations);
    EXPECT_EQ(static_cast<long>(l.records.size()), r.evaluations);
    for (std::size_t i = 0; i < l.records.size(); ++i) {
      EXPECT_EQ(l.records[i].index, static_cast<long>(i));
      // Objective and constraints at one x: one evaluation, not 1 + 3.
      if (i > 0) {
        EXPECT_NE(l.records[i].x, l.records[i - 1].x) << "point " << i << " re-evaluated";
      }
    }
  }
}

// (4) min (x-2)^2 on [0,1]: the bound is active, x = 1.
TEST(TunerBackends, ActiveBoundLocalAndCeres) {
  FnProblem p({0.0}, {1.0}, [](const Vec& x) { return (x[0] - 2.0) * (x[0] - 2.0); });
  p.WithResiduals(1, [](const Vec& x, Vec* r) {
    (*r)[0] = x[0] - 2.0;
    return true;
  });
  for (const char* a : {"LN_BOBYQA", "ceres"}) {
    SCOPED_TRACE(a);
    p.outside_bounds = 0;
    StageOptions o;
    o.algorithm = a;
    o.max_evaluations = 200;
    const StageResult r = RunStage(p, o, {0.2});
    ASSERT_EQ(r.best_x.size(), 1u) << r.message;
    EXPECT_NEAR(r.best_x[0], 1.0, 1e-7) << r.message;
    EXPECT_EQ(p.outside_bounds.load(), 0);
  }
}

TEST(TunerBackends, BudgetIsRespected) {
  const FnProblem p({-2.0, -2.0}, {2.0, 2.0}, [](const Vec& x) {
    return 100.0 * (x[1] - x[0] * x[0]) * (x[1] - x[0] * x[0]) + (1.0 - x[0]) * (1.0 - x[0]);
  });
  for (const std::string& a : KnownAlgorithms()) {
    if (a == "ceres") continue;
    SCOPED_TRACE(a);
    StageOptions o;
    o.algorithm = a;
    o.max_evaluations = 37;
    o.xtol_rel = 0.0;
    o.ftol_rel = 0.0;
    const StageResult r = RunStage(p, o, {-1.2, 1.0});
    EXPECT_EQ(r.termination, StageTermination::kBudget) << r.message;
    EXPECT_LE(r.evaluations, 37);
    EXPECT_GE(r.evaluations, 30);
  }
}

TEST(TunerBackends, StartIsClampedIntoBounds) {
  FnProblem p = ShiftedQuadratic();
  RecordingListener l;
  StageOptions o;
  o.max_evaluations = 10;
  RunStage(p, o, {-5.0, 7.0}, &l);
  ASSERT_FALSE(l.records.empty());
  EXPECT_EQ(l.records[0].x, (Vec{0.0, 1.0}));
  EXPECT_EQ(p.outside_bounds.load(), 0);
  EXPECT_THROW(RunStage(p, o, {0.5}), InputError);
  EXPECT_THROW(RunStage(p, o, {std::nan(""), 0.5}), InputError);
}

// Equal costs: the first point stays the best.
TEST(TunerBackends, TiesKeepTheEarlierPoint) {
  const FnProblem p({0.0, 0.0}, {1.0, 1.0}, [](const Vec&) { return 1.0; });
  RecordingListener l;
  StageOptions o;
  o.algorithm = "LN_NELDERMEAD";
  o.max_evaluations = 30;
  o.xtol_rel = o.ftol_rel = 0.0;
  const StageResult r = RunStage(p, o, {0.25, 0.75}, &l);
  ASSERT_GT(l.records.size(), 3u);
  EXPECT_EQ(r.best_x, l.records[0].x);
  EXPECT_EQ(r.best_x, (Vec{0.25, 0.75}));
}

// (5) Ceres: fit y = a exp(b t) to exact data.
FnProblem ExpFit(double a_true, double b_true, Vec lo, Vec hi) {
  std::vector<double> ts, ys;
  for (int i = 0; i < 12; ++i) {
    const double t = 0.25 * i;
    ts.push_back(t);
    ys.push_back(a_true * std::exp(b_true * t));
  }
  auto residuals = [ts, ys](const Vec& x, Vec* r) {
    for (std::size_t i = 0; i < ts.size(); ++i) (*r)[i] = x[0] * std::exp(x[1] * ts[i]) - ys[i];
    return true;
  };
  FnProblem p(std::move(lo), std::move(hi), [residuals](const Vec& x) {
    Vec r(12);
    residuals(x, &r);
    double s = 0.0;
    for (double v : r) s += v * v;
    return s;
  });
  p.WithResiduals(ts.size(), residuals);
  p.record_points = true;
  return p;
}

TEST(TunerCeres, ExponentialFitExactData) {
  FnProblem p = ExpFit(2.0, -0.5, {0.1, -2.0}, {5.0, 2.0});
  RecordingListener l;
  StageOptions o;
  o.algorithm = "ceres";
  o.max_evaluations = 2000;
  o.xtol_rel = 1e-12;
  o.ftol_rel = 1e-14;
  const StageResult r = RunStage(p, o, {1.0, 0.0}, &l);
  ASSERT_EQ(r.best_x.size(), 2u) << r.message;
  EXPECT_EQ(r.termination, StageTermination::kConverged) << r.message;
  EXPECT_NEAR(r.best_x[0], 2.0, 1e-6) << r.message;
  EXPECT_NEAR(r.best_x[1], -0.5, 1e-6) << r.message;
  EXPECT_LT(r.best.cost, 1e-12);
  EXPECT_EQ(p.outside_bounds.load(), 0);
  EXPECT_EQ(r.evaluations, p.evaluate_calls.load() + p.residual_calls.load());
  EXPECT_LE(r.evaluations, o.max_evaluations);
  EXPECT_FALSE(l.records.empty());
}

// b is bounded to [-0.3, 2] while the data has b = -0.5: b sits on its lower bound and a is the
// least-squares amplitude for that b.
TEST(TunerCeres, ExponentialFitBoundActive) {
  FnProblem p = ExpFit(2.0, -0.5, {0.1, -0.3}, {5.0, 2.0});
  StageOptions o;
  o.algorithm = "ceres";
  o.max_evaluations = 2000;
  o.xtol_rel = 1e-12;
  o.ftol_rel = 1e-14;
  const StageResult r = RunStage(p, o, {1.0, 0.5});
  ASSERT_EQ(r.best_x.size(), 2u) << r.message;
  EXPECT_NEAR(r.best_x[1], -0.3, 1e-9) << r.message;
  double num = 0.0, den = 0.0;
  for (int i = 0; i < 12; ++i) {
    const double t = 0.25 * i, e = std::exp(-0.3 * t);
    num += 2.0 * std::exp(-0.5 * t) * e;
    den += e * e;
  }
  EXPECT_NEAR(r.best_x[0], num / den, 1e-5) << r.message;
  EXPECT_EQ(p.outside_bounds.load(), 0);
}

// Every point Ceres asks for (residuals, finite-difference perturbations, Evaluate) is inside
// the box, also when the start is on the upper bound (forward step impossible) and in a
// coordinate whose box is narrower than the finite-difference step (both steps impossible).
TEST(TunerCeres, NeverEvaluatesOutsideBounds) {
  auto res = [](const Vec& x, Vec* r) {
    (*r)[0] = 3.0 * (x[0] - 1.7);   // pushes x0 onto its upper bound
    (*r)[1] = x[1] + 0.4;           // pushes x1 onto its lower bound
    (*r)[2] = 10.0 * (x[2] - 0.6);  // pushes x2 onto its (tiny box's) upper bound
    (*r)[3] = x[0] * x[1] - 0.3;
    return true;
  };
  FnProblem p({0.0, 0.0, 0.5}, {1.0, 1.0, 0.5 + 2e-5}, [res](const Vec& x) {
    Vec r(4);
    res(x, &r);
    return r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3];
  });
  p.WithResiduals(4, res);
  p.record_points = true;
  StageOptions o;
  o.algorithm = "ceres";
  o.max_evaluations = 500;
  const StageResult r = RunStage(p, o, {1.0, 1.0, 0.5 + 2e-5});
  ASSERT_EQ(r.best_x.size(), 3u) << r.message;
  ASSERT_GT(p.points.size(), 10u);
  for (const Vec& x : p.points) {
    EXPECT_GE(x[0], 0.0);
    EXPECT_LE(x[0], 1.0);
    EXPECT_GE(x[1], 0.0);
    EXPECT_LE(x[1], 1.0);
    EXPECT_GE(x[2], 0.5);
    EXPECT_LE(x[2], 0.5 + 2e-5);
  }
  EXPECT_EQ(p.outside_bounds.load(), 0);
  EXPECT_NEAR(r.best_x[0], 1.0, 1e-9);
  EXPECT_NEAR(r.best_x[1], 0.0, 1e-9);
  EXPECT_NEAR(r.best_x[2], 0.5 + 2e-5, 1e-12);
}

TEST(TunerCeres, NeedsALeastSquaresForm) {
  const FnProblem p({0.0}, {1.0}, [](const Vec& x) { return x[0]; });
  StageOptions o;
  o.algorithm = "ceres";
  try {
    RunStage(p, o, {0.5});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("algorithm ceres needs a problem with a least-squares form"));
  }
}

TEST(TunerCeres, BudgetCountsFiniteDifferenceEvaluations) {
  FnProblem p = ExpFit(2.0, -0.5, {0.1, -2.0}, {5.0, 2.0});
  StageOptions o;
  o.algorithm = "ceres";
  o.max_evaluations = 16;
  o.xtol_rel = 0.0;
  o.ftol_rel = 0.0;
  const StageResult r = RunStage(p, o, {1.0, 0.0});
  EXPECT_EQ(r.termination, StageTermination::kBudget) << r.message;
  EXPECT_LE(r.evaluations, 16);
  EXPECT_EQ(r.evaluations, p.evaluate_calls.load() + p.residual_calls.load());
  EXPECT_FALSE(r.best_x.empty());
}

// (6) Points with x0 > 0.6 cannot be evaluated; the unconstrained minimum (0.8, 0.5) is there.
FnProblem HalfBroken() {
  FnProblem p({0.0, 0.0}, {1.0, 1.0}, [](const Vec& x) {
    return (x[0] - 0.8) * (x[0] - 0.8) + (x[1] - 0.5) * (x[1] - 0.5);
  });
  p.WithResiduals(2, [](const Vec& x, Vec* r) {
    if (x[0] > 0.6) return false;
    (*r)[0] = x[0] - 0.8;
    (*r)[1] = x[1] - 0.5;
    return true;
  });
  return p;
}

TEST(TunerBackends, FailedPointsAreNeverTheBest) {
  for (bool throwing : {false, true}) {
    FnProblem p = HalfBroken();
    if (throwing)
      p.ThrowIf([](const Vec& x) { return x[0] > 0.6; });
    else
      p.WithOk([](const Vec& x) { return x[0] <= 0.6; });
    for (const char* a :
         {"LN_BOBYQA", "LN_COBYLA", "LN_NELDERMEAD", "GN_CRS2_LM", "GN_DIRECT_L", "ceres"}) {
      SCOPED_TRACE(std::string(a) + (throwing ? " throwing" : " ok=false"));
      RecordingListener l;
      StageOptions o;
      o.algorithm = a;
      o.max_evaluations = 400;
      StageResult r;
      ASSERT_NO_THROW(r = RunStage(p, o, {0.3, 0.9}, &l));
      ASSERT_EQ(r.best_x.size(), 2u) << r.message;
      EXPECT_LE(r.best_x[0], 0.6);
      EXPECT_TRUE(r.best.ok);
      EXPECT_GT(l.failures, 0) << "the minimum (0.8, 0.5) lies in the failing region";
      for (const auto& rec : l.records) {
        if (rec.eval.ok) continue;
        EXPECT_GT(rec.x[0], 0.6);
        // Ceres sees the failures through Residuals(), which has no failure label.
        const std::string label =
            std::string(a) == "ceres" ? "Residuals() returned false" : "diverged";
        EXPECT_EQ(rec.eval.failure, throwing ? "exception: boom" : label);
      }
      // Every failure costs failure_value, so the solvers head for the edge x0 = 0.6.
      if (std::string(a) != "ceres") {
        EXPECT_GT(r.best_x[0], 0.5) << r.message;
      }
    }
  }
}

TEST(TunerBackends, NothingFeasibleIsNoFeasible) {
  FnProblem p = ShiftedQuadratic();
  p.WithOk([](const Vec&) { return false; });
  RecordingListener l;
  StageOptions o;
  o.max_evaluations = 50;
  const StageResult r = RunStage(p, o, {0.5, 0.5}, &l);
  EXPECT_EQ(r.termination, StageTermination::kNoFeasible) << r.message;
  EXPECT_TRUE(r.best_x.empty());
  EXPECT_FALSE(r.best.ok);
  EXPECT_EQ(l.failures, r.evaluations);
  EXPECT_GT(r.evaluations, 0);
}

// NLopt refusing to run (a global algorithm needs finite bounds) is a kFailure with NLopt's
// reason, not an exception.
TEST(TunerBackends, BackendErrorIsAFailureResult) {
  const double inf = std::numeric_limits<double>::infinity();
  const FnProblem p({-inf, -inf}, {inf, inf}, [](const Vec& x) { return x[0] * x[0] + x[1]; });
  StageOptions o;
  o.algorithm = "GN_DIRECT_L";
  StageResult r;
  ASSERT_NO_THROW(r = RunStage(p, o, {0.5, 0.5}));
  EXPECT_EQ(r.termination, StageTermination::kFailure) << r.message;
  EXPECT_THAT(r.message, HasSubstr("GN_DIRECT_L"));
  EXPECT_THAT(r.message, HasSubstr("INVALID_ARGS"));
}

TEST(TunerBackends, ThrowingListenerEndsTheStageAsFailure) {
  class Thrower : public EvaluationListener {
   public:
    void OnEvaluation(const EvaluationRecord&) override { throw std::runtime_error("disk full"); }
  };
  const FnProblem p = ShiftedQuadratic();
  for (const char* a : {"LN_BOBYQA", "LN_COBYLA", "ceres"}) {
    SCOPED_TRACE(a);
    Thrower t;
    StageOptions o;
    o.algorithm = a;
    StageResult r;
    ASSERT_NO_THROW(r = RunStage(p, o, {0.9, 0.1}, &t));
    EXPECT_EQ(r.termination, StageTermination::kFailure) << r.message;
    EXPECT_THAT(r.message, HasSubstr("listener threw: disk full"));
    // The first reported evaluation throws; Ceres reports its first point after the initial
    // residuals and Jacobian (1 + 2 evaluations).
    EXPECT_LE(r.evaluations, 4);
  }
}

TEST(TunerBackends, WallTimeLimitIsABudget) {
  const FnProblem p({0.0, 0.0}, {1.0, 1.0}, [](const Vec& x) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return (x[0] - 0.3) * (x[0] - 0.3) + (x[1] - 0.7) * (x[1] - 0.7);
  });
  StageOptions o;
  o.algorithm = "GN_CRS2_LM";
  o.max_evaluations = 100000;
  o.max_seconds = 0.05;
  o.xtol_rel = o.ftol_rel = 0.0;
  const StageResult r = RunStage(p, o, {0.9, 0.1});
  EXPECT_EQ(r.termination, StageTermination::kBudget) << r.message;
  EXPECT_THAT(r.message, HasSubstr("MAXTIME_REACHED"));
  EXPECT_LT(r.seconds, 1.0);
  EXPECT_FALSE(r.best_x.empty());
}

// (7) Input errors.
TEST(TunerBackends, UnknownAlgorithmListsTheValidNames) {
  const FnProblem p = ShiftedQuadratic();
  StageOptions o;
  o.algorithm = "LN_BOBYQUA";
  try {
    RunStage(p, o, {0.5, 0.5});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("algorithm \"LN_BOBYQUA\" is not one of:"));
    for (const auto& name : KnownAlgorithms()) EXPECT_THAT(e.what(), HasSubstr(name));
  }
  for (const char* bad : {"MLSL:GN_ESCH", "AUGLAG:", "MLSL", "ln_bobyqa", ""}) {
    o.algorithm = bad;
    EXPECT_THROW(RunStage(p, o, {0.5, 0.5}), InputError) << bad;
  }
}

TEST(TunerBackends, InvalidOptionsNameTheField) {
  const FnProblem p = ShiftedQuadratic();
  struct Case {
    std::function<void(StageOptions&)> mutate;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](StageOptions& o) { o.max_evaluations = 0; },
       "max_evaluations = 0 violates max_evaluations > 0"},
      {[](StageOptions& o) { o.max_seconds = -1.0; }, "max_seconds = -1 violates max_seconds >= 0"},
      {[](StageOptions& o) { o.xtol_rel = -1e-3; }, "xtol_rel = -0.001 violates xtol_rel >= 0"},
      {[](StageOptions& o) { o.ftol_rel = std::nan(""); },
       "ftol_rel = nan violates must be finite"},
      {[](StageOptions& o) { o.constraint_tol = -1.0; }, "constraint_tol = -1 violates"},
      {[](StageOptions& o) { o.penalty_mu = 0.0; }, "penalty_mu = 0 violates penalty_mu > 0"},
      {[](StageOptions& o) { o.failure_value = std::numeric_limits<double>::infinity(); },
       "failure_value = inf violates must be finite"},
  };
  StageOptions good;
  std::string err;
  EXPECT_TRUE(good.IsValid(&err)) << err;
  for (const auto& c : cases) {
    SCOPED_TRACE(c.expected);
    StageOptions o;
    c.mutate(o);
    err.clear();
    EXPECT_FALSE(o.IsValid(&err));
    EXPECT_THAT(err, HasSubstr(c.expected));
    try {
      RunStage(p, o, {0.5, 0.5});
      ADD_FAILURE() << "expected InputError";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(c.expected));
    }
  }
}

// (8) Determinism of the stochastic algorithms.
TEST(TunerBackends, SameSeedGivesBitIdenticalResults) {
  const FnProblem p = Bumpy();
  for (const char* a : {"GN_CRS2_LM", "GN_ISRES", "GN_ESCH", "MLSL:LN_BOBYQA"}) {
    SCOPED_TRACE(a);
    StageOptions o;
    o.algorithm = a;
    o.max_evaluations = 400;
    o.seed = 1234;
    const StageResult r1 = RunStage(p, o, {2.0, -2.0});
    const StageResult r2 = RunStage(p, o, {2.0, -2.0});
    ExpectBitIdentical(r1, r2);
    if (std::string(a) != "MLSL:LN_BOBYQA") {  // MLSL_LDS samples a Sobol sequence: no RNG
      o.seed = 99;
      const StageResult r3 = RunStage(p, o, {2.0, -2.0});
      EXPECT_NE(r1.best_x, r3.best_x) << "the seed has no effect";
    }
  }
}

// Two stochastic stages in two threads give the same results as run one after the other, even
// while a third thread keeps reseeding NLopt's generator: NLopt's RNG state is thread-local.
TEST(TunerBackends, ConcurrentStochasticStagesMatchSequential) {
  const FnProblem p = Bumpy();
  StageOptions a, b;
  a.algorithm = "GN_CRS2_LM";
  a.seed = 7;
  a.max_evaluations = 3000;
  a.xtol_rel = a.ftol_rel = 0.0;
  b.algorithm = "GN_ESCH";
  b.seed = 11;
  b.max_evaluations = 3000;
  const StageResult ra = RunStage(p, a, {2.0, -2.0});
  const StageResult rb = RunStage(p, b, {2.0, -2.0});
  for (int rep = 0; rep < 3; ++rep) {
    std::atomic<bool> done{false};
    std::atomic<long> reseeds{0};
    std::thread hammer([&] {
      unsigned long s = 1;
      while (!done.load()) {
        nlopt::srand(s++);
        ++reseeds;
      }
    });
    while (reseeds.load() == 0) std::this_thread::yield();
    StageResult ca, cb;
    std::thread ta([&] { ca = RunStage(p, a, {2.0, -2.0}); });
    std::thread tb([&] { cb = RunStage(p, b, {2.0, -2.0}); });
    ta.join();
    tb.join();
    done = true;
    hammer.join();
    ExpectBitIdentical(ra, ca);
    ExpectBitIdentical(rb, cb);
  }
}

// The probe of the test above has teeth: reseeding NLopt's generator while a stage runs (here
// from the stage's own thread, through the listener) does change the result, so a generator
// shared between threads would make the concurrent runs differ from the sequential ones.
TEST(TunerBackends, ReseedingDuringAStageChangesItsResult) {
  class Reseeder : public EvaluationListener {
   public:
    void OnEvaluation(const EvaluationRecord& rec) override {
      nlopt::srand(static_cast<unsigned long>(rec.index) + 1000);
    }
  };
  const FnProblem p = Bumpy();
  for (const char* alg : {"GN_CRS2_LM", "GN_ESCH"}) {
    SCOPED_TRACE(alg);
    StageOptions o;
    o.algorithm = alg;
    o.seed = 7;
    o.max_evaluations = 3000;
    const StageResult plain = RunStage(p, o, {2.0, -2.0});
    Reseeder reseeder;
    const StageResult perturbed = RunStage(p, o, {2.0, -2.0}, &reseeder);
    EXPECT_NE(plain.best_x, perturbed.best_x);
  }
}

// (9) A listener that asks to stop after 20 evaluations.
TEST(TunerBackends, ListenerStopsTheStage) {
  const FnProblem p = ConstrainedProblem();
  for (const char* a : {"LN_BOBYQA", "LN_COBYLA", "GN_CRS2_LM", "GN_ISRES", "GN_DIRECT_L",
                        "MLSL:LN_BOBYQA", "AUGLAG:LN_BOBYQA", "LN_SBPLX"}) {
    SCOPED_TRACE(a);
    RecordingListener l(20);
    StageOptions o;
    o.algorithm = a;
    o.max_evaluations = 5000;
    o.xtol_rel = o.ftol_rel = 0.0;
    const StageResult r = RunStage(p, o, {0.1, 0.2}, &l);
    EXPECT_EQ(r.termination, StageTermination::kStopped) << r.message;
    EXPECT_FALSE(r.best_x.empty());
    EXPECT_GE(r.evaluations, 20);
    EXPECT_LE(r.evaluations, 25);
    EXPECT_EQ(static_cast<long>(l.records.size()), r.evaluations);
  }
}

TEST(TunerCeres, ListenerStopsTheStage) {
  FnProblem p = ExpFit(2.0, -0.5, {0.1, -2.0}, {5.0, 2.0});
  RecordingListener l(2);
  StageOptions o;
  o.algorithm = "ceres";
  o.max_evaluations = 5000;
  o.xtol_rel = o.ftol_rel = 0.0;
  const StageResult r = RunStage(p, o, {1.0, 0.0}, &l);
  EXPECT_EQ(r.termination, StageTermination::kStopped) << r.message;
  EXPECT_FALSE(r.best_x.empty());
  EXPECT_EQ(l.records.size(), 2u);
  EXPECT_LE(r.evaluations, 12);
}

}  // namespace
}  // namespace smctune
