// Unit tests of objectives/metrics.hpp: MetricAccumulator on synthetic samples whose rectangle
// sums have closed forms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/math.hpp"
#include "core/scenario.hpp"
#include "core/simulator.hpp"
#include "objectives/metrics.hpp"

namespace smctune {
namespace {

constexpr double kTs = 1e-3;
constexpr long kN = 8000;  // t_k = k Ts, k = 0 .. N-1 (T = 8 s)
// N terms summed in sequence: rounding grows like N eps |sum| in the worst case (~2e-12).
constexpr double kSumRel = 4.0 * kN * std::numeric_limits<double>::epsilon();

Sample At(long k) {
  Sample s;
  s.k = k;
  s.t = static_cast<double>(k) * kTs;
  return s;
}

template <class F>
Metrics Feed(F fill, MetricWindow w = {}, bool has_observer = false, long n = kN,
             double target = 0.0) {
  MetricAccumulator acc(kTs, w, target, has_observer);
  for (long k = 0; k < n; ++k) {
    Sample s = At(k);
    fill(s);
    acc.OnSample(s);
  }
  return acc.Result();
}

TEST(ObjectivesMetrics, IseIaeItaeOfExponentialMatchClosedFormRectangleSums) {
  const Metrics m = Feed([](Sample& s) { s.x1 = std::exp(-s.t); });
  // Geometric sums: sum_{k<N} q^k = (1 - q^N)/(1 - q), sum k q^k = q (1 - N q^{N-1} + (N-1) q^N)
  // / (1 - q)^2. ISE: q = e^{-2 Ts}; IAE: q = e^{-Ts}; ITAE = Ts^2 sum k q^k with q = e^{-Ts}.
  const double q1 = std::exp(-kTs);
  const double ise = kTs * -std::expm1(-2 * kTs * kN) / -std::expm1(-2 * kTs);
  const double iae = kTs * -std::expm1(-kTs * kN) / -std::expm1(-kTs);
  const double itae = kTs * kTs * q1 *
                      (1 - kN * std::pow(q1, kN - 1) + (kN - 1) * std::pow(q1, kN)) /
                      std::pow(-std::expm1(-kTs), 2);
  EXPECT_NEAR(m[MetricId::kIse], ise, kSumRel * ise);
  EXPECT_NEAR(m[MetricId::kIae], iae, kSumRel * iae);
  // In the closed form q^N carries N times q's rounding (N eps ~ 2e-12) and the bracket
  // 1 - N q^{N-1} + (N-1) q^N ~ 0.997 has no cancellation: 1e-10 relative is ample.
  EXPECT_NEAR(m[MetricId::kItae], itae, 1e-10 * itae);
  // Against the integrals: the rectangle (left) rule exceeds the integral by Ts/2 (f(0) - f(T))
  // - Ts^2/12 (f'(T) - f'(0)) + ... (Euler-Maclaurin). |f'| <= 2 for these integrands, so the
  // Ts^2 term is <= Ts^2/3: tolerance Ts^2. ISE integral (1 - e^{-16})/2.
  const double ise_int = 0.5 * (1 - std::exp(-16.0)), iae_int = 1 - std::exp(-8.0);
  EXPECT_NEAR(m[MetricId::kIse], ise_int + kTs / 2 * (1 - std::exp(-16.0)), kTs * kTs);
  EXPECT_NEAR(m[MetricId::kIae], iae_int + kTs / 2 * (1 - std::exp(-8.0)), kTs * kTs);
  // ITAE integral of t e^{-t} over [0, 8] = 1 - 9 e^{-8}; f(0) = 0, f(T) = 8 e^{-8}.
  EXPECT_NEAR(m[MetricId::kItae], 1 - 9 * std::exp(-8.0) - kTs / 2 * 8 * std::exp(-8.0), kTs * kTs);
  // Errors against the clean reference r and against the controller's x_d coincide here.
  EXPECT_EQ(m[MetricId::kIseGiven], m[MetricId::kIse]);
  EXPECT_EQ(m[MetricId::kIaeGiven], m[MetricId::kIae]);
  EXPECT_EQ(m.samples, kN);
}

TEST(ObjectivesMetrics, GivenErrorUsesControllerReference) {
  // x1 = 0.3, r = 0.1, x_d = 0.2: e1 = 0.2, given error 0.1, constant: sums are N Ts e^2.
  const Metrics m = Feed([](Sample& s) {
    s.x1 = 0.3;
    s.r = 0.1;
    s.xd = 0.2;
  });
  const double e = 0.3 - 0.1, eg = 0.3 - 0.2;
  EXPECT_NEAR(m[MetricId::kIse], kN * kTs * e * e, kSumRel * kN * kTs * e * e);
  EXPECT_NEAR(m[MetricId::kIae], kN * kTs * e, kSumRel * kN * kTs * e);
  EXPECT_NEAR(m[MetricId::kIseGiven], kN * kTs * eg * eg, kSumRel * kN * kTs * eg * eg);
  EXPECT_NEAR(m[MetricId::kIaeGiven], kN * kTs * eg, kSumRel * kN * kTs * eg);
}

TEST(ObjectivesMetrics, EffortAndUMaxOfSine) {
  const Metrics m = Feed([](Sample& s) { s.u = std::sin(s.t); });
  // sum_{k<N} sin^2(k Ts) = N/2 - (1/2) sum cos(2 k Ts), and
  // sum_{k<N} cos(k th) = sin(N th / 2) cos((N - 1) th / 2) / sin(th / 2), th = 2 Ts.
  const double th = 2 * kTs;
  const double sum_cos = std::sin(kN * th / 2) * std::cos((kN - 1) * th / 2) / std::sin(th / 2);
  const double effort = kTs * (kN / 2.0 - 0.5 * sum_cos);
  EXPECT_NEAR(m[MetricId::kEffort], effort, kSumRel * effort);
  // Integral T/2 - sin(2T)/4 plus the Euler-Maclaurin end correction Ts/2 (f(0) - f(T)).
  const double T = kN * kTs;
  EXPECT_NEAR(m[MetricId::kEffort],
              T / 2 - std::sin(2 * T) / 4 - kTs / 2 * std::pow(std::sin(T), 2), kTs * kTs);
  // The sample closest to pi/2 is within Ts/2, so max |sin| >= cos(Ts/2) >= 1 - Ts^2/8.
  EXPECT_LE(m[MetricId::kUMax], 1.0);
  EXPECT_GE(m[MetricId::kUMax], 1.0 - kTs * kTs / 8);
  // Negative inputs count by magnitude.
  EXPECT_EQ(Feed([](Sample& s) { s.u = s.k == 17 ? -3.5 : 0.0; })[MetricId::kUMax], 3.5);
}

TEST(ObjectivesMetrics, TotalVariation) {
  // Monotone u = t^2: the variation telescopes to u_end - u_start (N-1 rounded differences).
  const Metrics mono = Feed([](Sample& s) { s.u = s.t * s.t; });
  const double span = std::pow((kN - 1) * kTs, 2);
  EXPECT_NEAR(mono[MetricId::kTvU], span, kSumRel * span);
  // Alternating +-1: every one of the N-1 differences is 2 (exact in binary).
  const Metrics alt = Feed([](Sample& s) { s.u = s.k % 2 == 0 ? 1.0 : -1.0; });
  EXPECT_EQ(alt[MetricId::kTvU], 2.0 * (kN - 1));
  // The first sample in the window contributes no difference: a constant has zero variation.
  EXPECT_EQ(Feed([](Sample& s) { s.u = 5.0; })[MetricId::kTvU], 0.0);
}

TEST(ObjectivesMetrics, ArrivalTime) {
  MetricWindow w;
  w.arrival_band = 1e-3;
  // |e1| = 1 before t = 2.5 s and 1e-4 after: the last excursion is at 2.499, arrival 2.5
  // (2499 Ts + Ts in floating point: 1 ulp of 2.5 ~ 4e-16).
  const Metrics m = Feed([](Sample& s) { s.x1 = s.k < 2500 ? 1.0 : 1e-4; }, w);
  ASSERT_TRUE(m.Value(MetricId::kArrivalTime).has_value());
  EXPECT_NEAR(*m.Value(MetricId::kArrivalTime), 2.5, 1e-12);
  EXPECT_NEAR(m.Get("arrival_time", 8.0), 2.5, 1e-12);
  // Negative errors count by magnitude; an excursion late in the run moves the arrival.
  const Metrics late = Feed([](Sample& s) { s.x1 = (s.k < 100 || s.k == 6000) ? -0.5 : 0.0; }, w);
  ASSERT_TRUE(late.Value(MetricId::kArrivalTime).has_value());
  EXPECT_NEAR(*late.Value(MetricId::kArrivalTime), 6.001, 1e-12);
  // Outside the band at the last sample: it never settled.
  const Metrics never = Feed([](Sample& s) { s.x1 = s.k == kN - 1 ? 1.0 : 0.0; }, w);
  EXPECT_FALSE(never.Value(MetricId::kArrivalTime).has_value());
  EXPECT_EQ(never.Get("arrival_time", 8.0), 8.0);  // counts as the window's end
  // Inside the band from the start: the window's first instant.
  const Metrics always = Feed([](Sample& s) { s.x1 = 0.0; }, w);
  ASSERT_TRUE(always.Value(MetricId::kArrivalTime).has_value());
  EXPECT_EQ(*always.Value(MetricId::kArrivalTime), 0.0);
  // Exactly on the band counts as inside (|e1| <= band).
  const Metrics edge = Feed([](Sample& s) { s.x1 = 1e-3; }, w);
  ASSERT_TRUE(edge.Value(MetricId::kArrivalTime).has_value());
  EXPECT_EQ(*edge.Value(MetricId::kArrivalTime), 0.0);
}

TEST(ObjectivesMetrics, ObserverIseOnlyWithObserver) {
  auto fill = [](Sample& s) {
    s.d = 5.0 * std::sin(M_PI * s.t);
    s.d_hat = s.d + 0.1;  // constant estimation error 0.1
  };
  const Metrics without = Feed(fill, {}, false);
  EXPECT_FALSE(without.Value(MetricId::kObserverIse).has_value());
  EXPECT_FALSE(without.Has("observer_ise"));
  EXPECT_THROW(without.Get("observer_ise", 8.0), InputError);
  const Metrics with = Feed(fill, {}, true);
  ASSERT_TRUE(with.Value(MetricId::kObserverIse).has_value());
  EXPECT_TRUE(with.Has("observer_ise"));
  // sum 0.1^2 Ts over N samples; (d + 0.1) - d rounds to 0.1 within ulp(5) ~ 9e-16, i.e. 1e-14
  // relative on the square.
  EXPECT_NEAR(*with.Value(MetricId::kObserverIse), kN * kTs * 0.01,
              (kSumRel + 1e-13) * kN * kTs * 0.01);
  EXPECT_EQ(with.Get("observer_ise", 8.0), *with.Value(MetricId::kObserverIse));
}

TEST(ObjectivesMetrics, WindowStartExcludesEarlierSamples) {
  MetricWindow w;
  w.t0 = 1.0;  // = 1000 Ts: the instant k = 1000 is included despite rounding of k * Ts
  const Metrics m = Feed(
      [](Sample& s) {
        s.x1 = std::exp(-s.t);
        s.u = s.k < 1000 ? 1e6 : 1.0;
      },
      w);
  EXPECT_EQ(m.samples, kN - 1000);
  // ISE over k = 1000 .. N-1: e^{-2} times the geometric sum with N - 1000 terms.
  const double ise =
      kTs * std::exp(-2.0) * -std::expm1(-2 * kTs * (kN - 1000)) / -std::expm1(-2 * kTs);
  EXPECT_NEAR(m[MetricId::kIse], ise, kSumRel * ise);
  EXPECT_EQ(m[MetricId::kUMax], 1.0);  // the huge early inputs are outside the window
  EXPECT_EQ(m[MetricId::kTvU], 0.0);   // and the jump into the window is not counted
  // The window start is on a control instant that is not representable exactly.
  MetricWindow w2;
  w2.t0 = 0.3;
  EXPECT_EQ(Feed([](Sample&) {}, w2).samples, kN - 300);
}

TEST(ObjectivesMetrics, NamesAndUnknownMetric) {
  const std::vector<std::string> expected = {
      "ise",  "iae",          "itae",         "ise_given", "iae_given", "effort",   "u_max",
      "tv_u", "arrival_time", "observer_ise", "overshoot", "rise_time", "ss_error", "u_rms"};
  EXPECT_EQ(MetricNames(), expected);
  const Metrics m = Feed([](Sample& s) {
    s.x1 = 0.5;
    s.u = 2.0;
  });
  EXPECT_EQ(m.Get("u_max", 8.0), 2.0);
  EXPECT_EQ(m.Get("ise", 8.0), m[MetricId::kIse]);
  EXPECT_FALSE(m.Has("overshot"));
  try {
    m.Get("overshot", 8.0);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("overshot"), std::string::npos) << msg;
    for (const std::string& n : MetricNames())
      EXPECT_NE(msg.find(n), std::string::npos) << "missing " << n << " in: " << msg;
  }
  // No samples at all: zero sums and no arrival time.
  MetricAccumulator empty(kTs, MetricWindow{}, 1.0, false);
  const Metrics z = empty.Result();
  EXPECT_EQ(z.samples, 0);
  EXPECT_EQ(z[MetricId::kIse], 0.0);
  EXPECT_FALSE(z.Value(MetricId::kArrivalTime).has_value());
  EXPECT_FALSE(z.Value(MetricId::kRiseTime).has_value());
  EXPECT_EQ(z[MetricId::kURms], 0.0);
  EXPECT_EQ(z[MetricId::kSteadyStateError], 0.0);
}

// A piecewise-linear step response from x1_0 = 0.5 to the target 2 (move 1.5) whose crossings
// fall on control instants: x1 = 0.5 + 0.15 k / 100 reaches 10% of the move (0.65) at k = 100,
// 90% (1.85) at k = 900 and peaks at 2.3 (k = 1200) before it returns to 2 at k = 1500, where it
// stays but for a final error of 0.01. Every quantity is a few additions of exact decimals, so
// the tolerance is a few ulp of the value.
double StepResponse(long k) {
  if (k <= 1200) return 0.5 + 0.0015 * static_cast<double>(k);
  if (k < 1500) return 2.3 - 0.001 * static_cast<double>(k - 1200);
  return k == kN - 1 ? 2.01 : 2.0;
}

TEST(ObjectivesMetrics, StepResponseOvershootRiseTimeAndSteadyStateError) {
  const Metrics m = Feed(
      [](Sample& s) {
        s.x1 = StepResponse(s.k);
        s.r = 2.0;
      },
      {}, false, kN, 2.0);
  EXPECT_NEAR(m[MetricId::kOvershoot], 0.3, 1e-12);
  ASSERT_TRUE(m.Value(MetricId::kRiseTime).has_value());
  // c_k = 0.0015 k / 1.5 = k / 1000 crosses 0.1 at k = 100 and 0.9 at k = 900 (up to rounding
  // of 0.0015 k: the neighbours are checked so an off-by-one shows).
  EXPECT_NEAR(*m.Value(MetricId::kRiseTime), 0.8, 1.5 * kTs);
  EXPECT_NEAR(m[MetricId::kSteadyStateError], 0.01, 1e-12);
  // A move downwards is measured the same way: the mirror image about 0.
  const Metrics down = Feed(
      [](Sample& s) {
        s.x1 = -StepResponse(s.k);
        s.r = -2.0;
      },
      {}, false, kN, -2.0);
  EXPECT_EQ(down[MetricId::kOvershoot], m[MetricId::kOvershoot]);
  EXPECT_EQ(down.Value(MetricId::kRiseTime), m.Value(MetricId::kRiseTime));
  EXPECT_EQ(down[MetricId::kSteadyStateError], m[MetricId::kSteadyStateError]);
  // A run that never reaches 90% of the move has no rise time; Get() counts it as the window end.
  const Metrics slow = Feed([](Sample& s) { s.x1 = 0.5 + 1e-4 * static_cast<double>(s.k) / kN; },
                            {}, false, kN, 2.0);
  EXPECT_FALSE(slow.Value(MetricId::kRiseTime).has_value());
  EXPECT_EQ(slow.Get(MetricId::kRiseTime, 8.0), 8.0);
  EXPECT_EQ(slow[MetricId::kOvershoot], 0.0);
  // Nothing to move (x1_0 = target): no overshoot, rise time 0.
  const Metrics still =
      Feed([](Sample& s) { s.x1 = 2.0 + 0.1 * std::sin(s.t); }, {}, false, kN, 2.0);
  EXPECT_EQ(still[MetricId::kOvershoot], 0.0);
  EXPECT_EQ(still.Value(MetricId::kRiseTime), 0.0);
}

TEST(ObjectivesMetrics, RiseTimeMeasuredFromTheWindowStart) {
  // x1_0 is x1 at the window's first instant, t0 = 1 s: x1 = t there, target 3 (move 2): 10% at
  // 1.2 s, 90% at 2.8 s.
  MetricWindow w;
  w.t0 = 1.0;
  const Metrics m = Feed([](Sample& s) { s.x1 = std::min(s.t, 3.0); }, w, false, kN, 3.0);
  ASSERT_TRUE(m.Value(MetricId::kRiseTime).has_value());
  EXPECT_NEAR(*m.Value(MetricId::kRiseTime), 1.6, 1.5 * kTs);
}

TEST(ObjectivesMetrics, URmsOfSine) {
  // u = 3 sin(2 pi t) over 8 whole periods: the mean of u^2 over the instants is 4.5 exactly up to
  // rounding (the instants sample whole periods evenly), so u_rms = 3 / sqrt(2).
  const Metrics m = Feed([](Sample& s) { s.u = 3.0 * std::sin(2.0 * std::numbers::pi * s.t); });
  EXPECT_NEAR(m[MetricId::kURms], 3.0 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(m[MetricId::kURms] * m[MetricId::kURms] * 8.0, m[MetricId::kEffort], 1e-9);
}

}  // namespace
}  // namespace smctune
