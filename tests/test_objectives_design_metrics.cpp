// Design metrics against the closed forms of the linearised observer and differentiator;
// constraints on them and ">=" constraints on every metric (parser, g values, messages).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "core/math.hpp"
#include "input_error_util.hpp"
#include "objectives/cost.hpp"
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

using testing_util::MessageOf;

using ::testing::HasSubstr;

TEST(DesignConstraints, ParserAcceptsBothSensesOnDesignAndRunMetrics) {
  const MetricConstraint d = ParseConstraint(" observer_damping >= 0.3 ");
  EXPECT_EQ(d.metric, "observer_damping");
  EXPECT_EQ(d.sense, ConstraintSense::kAtLeast);
  EXPECT_DOUBLE_EQ(d.limit, 0.3);
  EXPECT_FALSE(d.relative_to_paper);
  ASSERT_NE(d.design(), nullptr);
  EXPECT_EQ(d.ToString(), "observer_damping>=0.3");
  const MetricConstraint r = ParseConstraint("iae>=1x");
  EXPECT_EQ(r.sense, ConstraintSense::kAtLeast);
  EXPECT_TRUE(r.relative_to_paper);
  EXPECT_EQ(r.design(), nullptr);
  EXPECT_EQ(r.ToString(), "iae>=1x");
  const MetricConstraint u = ParseConstraint("differentiator_wn_ts<=0.2");
  EXPECT_EQ(u.sense, ConstraintSense::kAtMost);
  EXPECT_EQ(u.ToString(), "differentiator_wn_ts<=0.2");
  EXPECT_EQ(ParseConstraint("tv_u<=1x").ToString(), "tv_u<=1x");
}

TEST(DesignConstraints, ParserRejectsBadTextByMessage) {
  EXPECT_EQ(MessageOf([] { ParseConstraint("observer_damping>=abc"); }),
            "--constraint \"observer_damping>=abc\": limit must be a finite number > 0");
  // L = 0 makes no sense for either sense (every metric is >= 0).
  EXPECT_THAT(MessageOf([] { ParseConstraint("observer_damping>=0"); }),
              HasSubstr("limit must be a finite number > 0"));
  EXPECT_THAT(MessageOf([] { ParseConstraint("iae<=0x"); }),
              HasSubstr("limit must be a finite number > 0"));
  EXPECT_THAT(MessageOf([] { ParseConstraint("observer_damping>=-0.3"); }),
              HasSubstr("limit must be a finite number > 0"));
  // The list of known metrics names the run metrics and, from the design table, the design ones.
  const std::string unknown = MessageOf([] { ParseConstraint("observer_dampin>=0.3"); });
  EXPECT_THAT(unknown, HasSubstr("metric \"observer_dampin\" is not one of: ise, iae"));
  EXPECT_THAT(unknown, HasSubstr(DesignMetricNameList()));
  for (const char* bad : {"observer_damping>0.3", "observer_damping=0.3", "iae<=1x>=2"})
    EXPECT_THAT(MessageOf([&] { ParseConstraint(bad); }),
                HasSubstr("must read METRIC<=LIMIT, METRIC>=LIMIT"))
        << bad;
  // A design metric is not an objective: there is no run to normalise it by.
  EXPECT_THAT(MessageOf([] { ParseObjective("iae=1,observer_damping=1"); }),
              HasSubstr("observer_damping is a design metric of the gains; it can be constrained"));
}

TEST(DesignConstraints, GValuesOfThePaperObserverByHand) {
  // docs/spec.md, "Disturbance observer": the linear observer is
  // R^2 a1 b1 / (s^2 + R a2 b2 s + R^2 a1 b1), damping ratio zeta = a2 b2 / (2 sqrt(a1 b1)) and
  // natural frequency wn = R sqrt(a1 b1). Table 2: R = 50, a1 = a2 = b1 = b2 = 1, so zeta = 1/2 and
  // wn Ts = 50 * 1e-3 = 0.05 at Ts = 1 ms.
  const ControllerConfig paper = PaperPreset(PaperController::kRbfdospnftsm);
  auto g = [&](const std::string& text, const ControllerConfig& c, double ts = 1e-3) {
    return ReadDesignConstraint(ParseConstraint(text), c, paper, ts);
  };
  // >=: g = 1 - m / L.  1 - 0.5 / 0.3 = -2/3 (met), 1 - 0.5 / 0.6 = 1/6 (violated).
  EXPECT_NEAR(g("observer_damping>=0.3", paper).g, -2.0 / 3.0, 1e-12);
  EXPECT_NEAR(g("observer_damping>=0.3", paper).value, 0.5, 1e-12);
  EXPECT_NEAR(g("observer_damping>=0.6", paper).g, 1.0 / 6.0, 1e-12);
  // <=: g = m / L - 1. 0.05 / 0.1 - 1 = -1/2; at Ts = 4 ms, 0.2 / 0.1 - 1 = 1.
  EXPECT_NEAR(g("observer_wn_ts<=0.1", paper).g, -0.5, 1e-12);
  EXPECT_NEAR(g("observer_wn_ts<=0.1", paper, 4e-3).g, 1.0, 1e-12);
  // Relative: L = F * zeta(paper) = 1.2 * 0.5 = 0.6; a candidate with a2 = 0.5 has zeta = 0.25:
  // g = 1 - 0.25 / 0.6 = 7/12.
  ControllerConfig c = paper;
  c.observer.a2 = 0.5;
  const ConstraintReading rel = g("observer_damping>=1.2x", c);
  EXPECT_NEAR(rel.limit, 0.6, 1e-12);
  EXPECT_NEAR(rel.value, 0.25, 1e-12);
  EXPECT_NEAR(rel.g, 7.0 / 12.0, 1e-12);
  EXPECT_NEAR(g("observer_damping>=1x", paper).g, 0.0, 1e-12);
}

TEST(DesignConstraints, RunMetricConstraintsInBothSenses) {
  Metrics m, paper;
  m.Set(MetricId::kIae, 2.0);
  paper.Set(MetricId::kIae, 4.0);
  // iae >= 1x: L = 4, g = 1 - 2/4 = 1/2; iae <= 1x: g = 2/4 - 1 = -1/2; iae >= 1: 1 - 2 = -1.
  EXPECT_DOUBLE_EQ(ReadConstraint(ParseConstraint("iae>=1x"), m, paper, 8.0).g, 0.5);
  EXPECT_DOUBLE_EQ(ReadConstraint(ParseConstraint("iae<=1x"), m, paper, 8.0).g, -0.5);
  EXPECT_DOUBLE_EQ(ReadConstraint(ParseConstraint("iae>=1"), m, paper, 8.0).g, -1.0);
  const ConstraintReading r = ReadConstraint(ParseConstraint("iae>=0.25x"), m, paper, 8.0);
  EXPECT_DOUBLE_EQ(r.limit, 1.0);
  EXPECT_DOUBLE_EQ(r.value, 2.0);
}

TEST(DesignConstraints, InapplicableStructureIsNamed) {
  const ControllerConfig sp = PaperPreset(PaperController::kSpnftsm);
  EXPECT_EQ(MessageOf([&] { RequireDesignMetric(*FindDesignMetric("observer_damping"), sp, "w"); }),
            "w: observer_damping needs an observer (structure.observer = true), and SPNFTSM has "
            "structure.observer = false");
  ControllerConfig rb = PaperPreset(PaperController::kRbfdospnftsm);
  for (ReferenceFilter f : {ReferenceFilter::kNone, ReferenceFilter::kFd}) {
    rb.reference_filter = f;
    EXPECT_EQ(
        MessageOf([&] { RequireDesignMetric(*FindDesignMetric("differentiator_wn_ts"), rb, "w"); }),
        "w: differentiator_wn_ts needs the tracking differentiator (reference_filter = atd), "
        "and RBFDOSPNFTSM has reference_filter = " +
            ToString(f));
  }
  rb.reference_filter = ReferenceFilter::kAtd;
  EXPECT_EQ(
      MessageOf([&] { RequireDesignMetric(*FindDesignMetric("differentiator_wn_ts"), rb, "w"); }),
      "<no InputError>");
}

TEST(DesignConstraints, DocsTableIsGeneratedFromTheOneTable) {
  std::ifstream in(std::string(SMCTUNE_SOURCE_DIR) + "/docs/constraints.md");
  ASSERT_TRUE(in) << "docs/constraints.md";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const std::string begin = "<!-- design-metrics:begin -->\n", end = "<!-- design-metrics:end -->";
  const auto a = doc.find(begin), b = doc.find(end);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(doc.substr(a + begin.size(), b - a - begin.size()), DesignMetricsMarkdown())
      << "docs/constraints.md is stale: paste DesignMetricsMarkdown() between the markers";
}

}  // namespace
}  // namespace smctune
