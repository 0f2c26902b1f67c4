// Design metrics against the closed forms of the linearised observer and differentiator.
#include <gtest/gtest.h>

#include <cmath>

#include "objectives/design_metrics.hpp"

namespace smctune {
namespace {

double Get(const std::string& name, const ControllerConfig& c, double ts) {
  const DesignMetricDef* d = FindDesignMetric(name);
  EXPECT_NE(d, nullptr) << name;
  const auto v = d->eval(c, ts);
  EXPECT_TRUE(v.has_value()) << name;
  return v.value_or(std::nan(""));
}

TEST(DesignMetrics, ObserverDampingMatchesSecondOrderFormula) {
  ControllerConfig c = PaperPreset(PaperController::kRbfdospnftsm);
  // Underdamped: zeta = a2 b2 / (2 sqrt(a1 b1)) = 0.3 * 0.5 / (2 sqrt(2 * 1.5)) = 0.0433.
  c.observer.a1 = 2.0;
  c.observer.b1 = 1.5;
  c.observer.a2 = 0.3;
  c.observer.b2 = 0.5;
  const double zeta = 0.3 * 0.5 / (2.0 * std::sqrt(2.0 * 1.5));
  // Pole roots by the quadratic formula: relative error a few ulp of the discriminant.
  EXPECT_NEAR(Get("observer_damping", c, 1e-3), zeta, 1e-12);
  EXPECT_NEAR(Get("observer_wn_ts", c, 1e-3), 50.0 * std::sqrt(3.0) * 1e-3, 1e-12);
}

TEST(DesignMetrics, PaperObserverIsCriticallyDampedAndTwoRealPolesGiveOne) {
  ControllerConfig c = PaperPreset(PaperController::kRbfdospnftsm);
  // Table 2: a1 = a2 = b1 = b2 = 1 -> zeta = 1/2, wn = R = 50 rad/s.
  EXPECT_NEAR(Get("observer_damping", c, 1e-3), 0.5, 1e-12);
  EXPECT_NEAR(Get("observer_wn_ts", c, 1e-3), 0.05, 1e-12);
  c.observer.a2 = 4.0;  // zeta = 2: two real poles, both with -Re/|p| = 1
  EXPECT_DOUBLE_EQ(Get("observer_damping", c, 1e-3), 1.0);
}

TEST(DesignMetrics, DifferentiatorFromCompanionPoles) {
  ControllerConfig c = PaperPreset(PaperController::kRbfdospnftsm);
  c.reference_filter = ReferenceFilter::kAtd;
  // Choose a0..a3, b so that the polynomial is (s^2 + 2 z w s + w^2)^2 with w = 1, z = 0.25:
  // s^4 + 4 z w s^3 + (2 w^2 + 4 z^2 w^2) s^2 + 4 z w^3 s + w^4, times b/4 = 1 (b = 4).
  const double z = 0.25;
  c.differentiator.b = 4.0;
  c.differentiator.a3 = 4.0 * z;
  c.differentiator.a2 = 2.0 + 4.0 * z * z;
  c.differentiator.a1 = 4.0 * z;
  c.differentiator.a0 = 1.0;
  c.differentiator.R = 10.0;
  // A double pole pair: the eigenvalues of the companion matrix of a repeated root are accurate
  // only to about sqrt(eps) ~ 1.5e-8, hence the tolerance.
  EXPECT_NEAR(Get("differentiator_damping", c, 1e-3), z, 1e-6);
  EXPECT_NEAR(Get("differentiator_wn_ts", c, 1e-3), 10.0 * 1e-3, 1e-8);
}

TEST(DesignMetrics, AbsentPartsHaveNoValue) {
  const ControllerConfig c = PaperPreset(PaperController::kSpnftsm);  // no observer, fd filter
  for (const DesignMetricDef& d : DesignMetrics())
    EXPECT_FALSE(d.eval(c, 1e-3).has_value()) << d.name;
  EXPECT_EQ(FindDesignMetric("no_such_metric"), nullptr);
}

}  // namespace
}  // namespace smctune
