// Aggregation over samples (objectives/aggregate.hpp) against hand-computed values.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/math.hpp"
#include "objectives/aggregate.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;

// Sorted: 1 1 2 3 3 4 5 5 6 9 (n = 10, sum 39).
const std::vector<double> kX = {3, 1, 4, 1, 5, 9, 2, 6, 5, 3};

std::string ErrorOf(const std::string& text) {
  try {
    (void)ParseAggregation(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ObjectivesAggregate, MeanMaxAndType7Quantiles) {
  EXPECT_DOUBLE_EQ(Mean(kX), 3.9);
  EXPECT_EQ(Max(kX), 9.0);
  EXPECT_EQ(Quantile(kX, 0.0), 1.0);
  EXPECT_EQ(Quantile(kX, 1.0), 9.0);
  EXPECT_DOUBLE_EQ(Quantile(kX, 0.5), 3.5);      // h = 4.5: (3 + 4) / 2
  EXPECT_DOUBLE_EQ(Quantile(kX, 0.25), 2.25);    // h = 2.25: 2 + 0.25 (3 - 2)
  EXPECT_DOUBLE_EQ(Quantile(kX, 0.9), 6.3);      // h = 8.1: 6 + 0.1 (9 - 6)
  EXPECT_NEAR(Quantile(kX, 0.99), 8.73, 1e-12);  // h = 8.91: 6 + 0.91 (9 - 6)
  EXPECT_EQ(Quantile(std::vector<double>{7.0}, 0.3), 7.0);
}

TEST(ObjectivesAggregate, CvarCountsFractionsOfTheWorstSamples) {
  // Descending: 9 6 5 5 4 3 3 2 1 1.
  EXPECT_NEAR(Cvar(kX, 0.8), 7.5, 1e-12);                // m = 2: (9 + 6) / 2
  EXPECT_NEAR(Cvar(kX, 0.75), 7.0, 1e-12);               // m = 2.5: (9 + 6 + 5/2) / 2.5
  EXPECT_NEAR(Cvar(kX, 0.5), 5.8, 1e-12);                // m = 5: 29 / 5
  EXPECT_NEAR(Cvar(kX, 0.0), 3.9, 1e-12);                // the mean
  EXPECT_EQ(Cvar(kX, 0.9), 9.0);                         // m = 1: the max
  EXPECT_EQ(Cvar(kX, 0.95), 9.0);                        // m < 1: the max
  EXPECT_NEAR(Cvar(kX, 0.7), (9 + 6 + 5) / 3.0, 1e-12);  // m = 3
  // Continuous in ALPHA across m = 2.
  EXPECT_NEAR(Cvar(kX, 0.8 - 1e-9), Cvar(kX, 0.8 + 1e-9), 1e-7);
}

TEST(ObjectivesAggregate, ParseAndAggregate) {
  EXPECT_EQ(Aggregate(ParseAggregation("mean"), kX), Mean(kX));
  EXPECT_EQ(Aggregate(ParseAggregation("max"), kX), 9.0);
  EXPECT_DOUBLE_EQ(Aggregate(ParseAggregation("quantile:0.9"), kX), 6.3);
  EXPECT_NEAR(Aggregate(ParseAggregation("cvar:0.75"), kX), 7.0, 1e-12);
  EXPECT_EQ(ParseAggregation("cvar:0.75").ToString(), "cvar:0.75");
  EXPECT_EQ(ParseAggregation("quantile:1").ToString(), "quantile:1");
  EXPECT_THAT(ErrorOf("median"),
              HasSubstr("aggregation \"median\" is unknown (valid: mean, geomean, "
                        "max, quantile:Q, cvar:ALPHA)"));
  EXPECT_THAT(ErrorOf("cvar:1"), HasSubstr("aggregation cvar:1 violates 0 <= ALPHA < 1"));
  EXPECT_THAT(ErrorOf("quantile:1.5"), HasSubstr("quantile:1.5 violates 0 <= Q <= 1"));
  EXPECT_THAT(ErrorOf("cvar:x"), HasSubstr("\"x\" is not a number"));
  EXPECT_THAT(ErrorOf("quantile:"), HasSubstr("\"\" is not a number"));
}

TEST(ObjectivesAggregate, GeomeanIsTheMeanOfLogsAndCommutesWithRatios) {
  // ln of kX: 2 ln1 + ln2 + 2 ln3 + ln4 + 2 ln5 + ln6 + ln9 = ln(2 * 9 * 4 * 25 * 6 * 9)
  // = ln 97200, so the geomean is 97200^(1/10).
  EXPECT_NEAR(Geomean(kX), std::pow(97200.0, 0.1), 1e-12 * 3.15);
  EXPECT_NEAR(Aggregate(ParseAggregation("geomean"), kX), Geomean(kX), 0.0);
  EXPECT_EQ(ParseAggregation("geomean").ToString(), "geomean");
  EXPECT_EQ(Geomean(std::vector<double>{2.0, 0.0, 5.0}), 0.0);  // the limit, not exp(-inf)
  // geomean(x) / geomean(p) == geomean(x / p): the aggregate-then-normalise cost is the
  // typical per-sample ratio (exact up to rounding of 10 logs: 1e-14 relative).
  const std::vector<double> p = {0.5, 2, 8, 1, 1e-3, 30, 7, 0.25, 4, 2};
  std::vector<double> r;
  for (std::size_t i = 0; i < kX.size(); ++i) r.push_back(kX[i] / p[i]);
  EXPECT_NEAR(Geomean(kX) / Geomean(p), Geomean(r), 1e-14 * Geomean(r));
  try {
    (void)Geomean(std::vector<double>{1.0, -2.0});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("geomean of a negative sample value -2"));
  }
}

TEST(ObjectivesAggregate, RejectsEmptyAndNonFinite) {
  EXPECT_THROW((void)Mean(std::vector<double>{}), InputError);
  try {
    (void)Quantile(std::vector<double>{1.0, std::nan(""), 2.0}, 0.5);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("sample value [1] = nan must be finite"));
  }
}

TEST(ObjectivesAggregate, WilsonIntervalMatchesTheClosedForm) {
  // Hand-computed from the formula (and the usual tables: 8/10 -> [0.490, 0.943]).
  const Interval a = WilsonInterval(8, 10);
  EXPECT_NEAR(a.low, 0.4901624715366418, 1e-13);
  EXPECT_NEAR(a.high, 0.9433178485456248, 1e-13);
  const Interval b = WilsonInterval(0, 10);
  EXPECT_EQ(b.low, 0.0);
  EXPECT_NEAR(b.high, 0.2775327998628892, 1e-13);
  const Interval c = WilsonInterval(10, 10);
  EXPECT_NEAR(c.low, 0.7224672001371107, 1e-13);
  EXPECT_LE(c.high, 1.0);
  const Interval d = WilsonInterval(50, 100);
  EXPECT_NEAR(d.low, 0.4038315303659956, 1e-13);
  EXPECT_NEAR(d.high, 0.5961684696340044, 1e-13);
  const Interval e = WilsonInterval(0, 0);
  EXPECT_EQ(e.low, 0.0);
  EXPECT_EQ(e.high, 1.0);
  EXPECT_THROW((void)WilsonInterval(3, 2), InputError);
}

}  // namespace
}  // namespace smctune
