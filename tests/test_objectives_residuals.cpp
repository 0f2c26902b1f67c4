// Tests of the metric table (objectives/metric_table.hpp) and the least-squares residuals derived
// from it (objectives/metric_residuals.hpp): for every metric and several weights, the residuals
// square-sum to the composite cost of objectives/cost.hpp.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "core/math.hpp"
#include "objectives/cost.hpp"
#include "objectives/metric_residuals.hpp"
#include "objectives/metrics.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;

constexpr double kTs = 1e-3;
constexpr long kN = 3000;  // t_k = k Ts, k = 0 .. N-1
constexpr double kEps = std::numeric_limits<double>::epsilon();

// A synthetic run: smooth, sign-changing signals so every contribution is non-trivial; phase
// makes different runs. |e1| decays below the band after about 1.5 s, so arrival_time settles.
Sample At(long k, double phase) {
  Sample s;
  s.k = k;
  s.t = static_cast<double>(k) * kTs;
  s.r = 0.1 * std::sin(2.0 * s.t + phase);
  s.xd = s.r + 0.01 * std::cos(7.0 * s.t);
  s.x1 = s.r + 0.3 * std::exp(-4.0 * s.t) * std::cos(5.0 * s.t + phase);
  s.u = (3.0 + 0.4 * phase) * std::sin(11.0 * s.t + phase) +
        (k % 3 == 0 ? 0.2 : -0.1) * (1.0 + 0.3 * phase);  // chattering
  s.d = std::sin(M_PI * s.t);
  s.d_hat = s.d + 0.05 * std::cos(3.0 * s.t + phase);
  return s;
}

const MetricWindow kWindow{0.25, 1e-3};  // t0 = 250 Ts

struct SyntheticRun {
  std::vector<Sample> samples;
  Metrics metrics;
};

SyntheticRun MakeRun(double phase) {
  SyntheticRun r;
  MetricAccumulator acc(kTs, kWindow, At(kN - 1, phase).r, true);  // target r_T (MetricTarget)
  for (long k = 0; k < kN; ++k) {
    r.samples.push_back(At(k, phase));
    acc.OnSample(r.samples.back());
  }
  r.metrics = acc.Result();
  return r;
}

constexpr double kWindowEnd = kN * kTs;

std::string MessageOfUnknown() {
  try {
    MetricByName("overshot");
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}
constexpr long kWindowSamples = kN - 250;

// sum r^2 over the residuals of `terms` on the runs, scaled by a = w / (S P_s) as the tuner does.
double ResidualSquareSum(const std::vector<CostTerm>& terms, const std::vector<SyntheticRun>& runs,
                         const std::vector<Metrics>& paper, long* count) {
  const double S = static_cast<double>(runs.size());
  double ss = 0.0;
  *count = 0;
  for (std::size_t s = 0; s < runs.size(); ++s) {
    std::vector<std::pair<MetricId, double>> sum_terms;
    std::vector<double> r;
    for (const CostTerm& t : terms) {
      const MetricDef& d = MetricByName(t.metric);
      const double a = t.weight / (S * paper[s].Get(d.id, kWindowEnd));
      if (d.fold == MetricFold::kSum)
        sum_terms.push_back({d.id, a});
      else
        r.push_back(FoldResidual(a, runs[s].metrics.Get(d.id, kWindowEnd)));
    }
    std::vector<double> per(kWindowSamples * sum_terms.size(), -1.0);
    MetricResidualSink sink(sum_terms, kTs, kWindow.t0, per.data());
    for (const Sample& x : runs[s].samples) sink.OnSample(x);
    EXPECT_EQ(sink.written(), kWindowSamples);
    r.insert(r.end(), per.begin(), per.end());
    for (const CostTerm& t : terms)
      EXPECT_EQ(ResidualCount(MetricByName(t.metric).id, kWindowSamples),
                MetricByName(t.metric).fold == MetricFold::kSum ? kWindowSamples : 1);
    for (double v : r) {
      EXPECT_GE(v, 0.0);  // also catches an unwritten slot (-1)
      ss += v * v;
    }
    *count += static_cast<long>(r.size());
  }
  return ss;
}

TEST(ObjectivesMetricTable, NamesUniqueOrderedAndDocumented) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < kNumMetrics; ++i) {
    const MetricDef& d = kMetricTable[i];
    EXPECT_EQ(static_cast<std::size_t>(d.id), i);
    EXPECT_TRUE(names.insert(d.name).second) << d.name;
    EXPECT_GT(std::string(d.unit).size(), 0u) << d.name;
    EXPECT_GT(std::string(d.meaning).size(), 10u) << d.name;
    EXPECT_GT(std::string(d.contribution_text).size(), 0u) << d.name;
    EXPECT_EQ(&MetricByName(d.name), &d);
    EXPECT_EQ(MetricNames()[i], d.name);
  }
  EXPECT_THAT(MessageOfUnknown(), HasSubstr("\"overshot\" is not one of: ise, iae, itae"));
}

TEST(ObjectivesMetricTable, ContributionsAreNonNegativeSoResidualsAreReal) {
  // sqrt(a c_k) needs c_k >= 0 for every kSum and kMax metric, whatever the signs of the signals
  // (the other folds' residual is sqrt(a m) of the resolved value).
  for (long k = 0; k < kN; k += 7) {
    MetricStep x{k * kTs,
                 kTs,
                 std::sin(0.01 * k),
                 -std::cos(0.02 * k),
                 std::sin(0.3 * k) - 0.5,
                 std::cos(0.7 * k),
                 -0.3 + std::sin(0.05 * k),
                 std::sin(0.002 * k),  // rise: a fraction of the move, of either sign
                 0.0};
    x.past = std::max(0.0, std::cos(0.004 * k));
    for (const MetricDef& d : kMetricTable)
      if (d.fold == MetricFold::kSum || d.fold == MetricFold::kMax)
        EXPECT_GE(d.contribution(x), 0.0) << d.name;
  }
}

TEST(ObjectivesMetricResiduals, SquareSumEqualsTheCostForEveryMetricAndWeight) {
  const std::vector<SyntheticRun> runs = {MakeRun(0.3), MakeRun(1.1)};
  const std::vector<Metrics> paper = {MakeRun(2.0).metrics, MakeRun(-0.7).metrics};
  const std::vector<double> durations = {kWindowEnd, kWindowEnd};
  ASSERT_TRUE(runs[0].metrics.Value(MetricId::kArrivalTime).has_value());
  for (const MetricDef& d : kMetricTable) {
    for (double w : {0.25, 1.0, 3.0}) {
      CostSpec spec;
      spec.terms = {{d.name, w}};
      const double cost = CompositeCost(spec, {runs[0].metrics, runs[1].metrics}, paper, durations);
      long n = 0;
      const double ss = ResidualSquareSum(spec.terms, runs, paper, &n);
      // Each r^2 = a c_k (1 + delta), |delta| <= 3 eps (product, sqrt, square); the cost and the
      // square sum each add n non-negative terms in a different grouping, (n - 1) eps relative
      // at most. Together (2 n + 8) eps relative (n ~ 5500: 2.4e-12).
      EXPECT_NEAR(ss, cost, (2.0 * n + 8.0) * kEps * cost) << d.name << " w = " << w;
      // The metric is not trivially normalised away: the runs differ from the paper's.
      EXPECT_GT(std::abs(cost / w - 1.0), 1e-3) << d.name;
    }
  }
}

TEST(ObjectivesMetricResiduals, SquareSumEqualsTheCostWithEveryMetricAtOnce) {
  const std::vector<SyntheticRun> runs = {MakeRun(0.5), MakeRun(-1.3)};
  const std::vector<Metrics> paper = {MakeRun(0.9).metrics, MakeRun(2.4).metrics};
  CostSpec spec;
  double w = 0.5;
  for (const MetricDef& d : kMetricTable) spec.terms.push_back({d.name, w *= 1.5});
  const double cost =
      CompositeCost(spec, {runs[0].metrics, runs[1].metrics}, paper, {kWindowEnd, kWindowEnd});
  long n = 0;
  const double ss = ResidualSquareSum(spec.terms, runs, paper, &n);
  // 8 sums; u_max, arrival_time, overshoot, rise_time, ss_error and u_rms one residual each.
  EXPECT_EQ(n, 2 * (8 * kWindowSamples + 6));
  EXPECT_NEAR(ss, cost, (2.0 * n + 8.0) * kEps * cost);
}

TEST(ObjectivesMetricResiduals, WindowCountAndNonSumTermsRejected) {
  Scenario sc = BuiltinScenario("paper-4.1");
  sc.duration = 1.0;
  sc.metrics.t0 = 0.3;  // not representable: k = 300 is still inside
  EXPECT_EQ(WindowSampleCount(sc), sc.Steps() - 300);
  std::vector<double> out(10);
  try {
    MetricResidualSink sink({{MetricId::kUMax, 1.0}}, kTs, 0.0, out.data());
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("u_max has no per-instant residual form"));
  }
}

}  // namespace
}  // namespace smctune
