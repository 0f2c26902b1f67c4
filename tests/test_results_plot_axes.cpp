// FitAxis (results/plot_axes.hpp): the axis rule of the static figures and the HTML report.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "results/plot_axes.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;

TEST(PlotAxes, ValuesWithinADecadeGetALinearAxisPaddedByTheirSpan) {
  // The validate box plots: data between 100 and 300 (gnuplot drew 10 .. 10000).
  const std::vector<double> v = {120.0, 300.0, 100.0, 250.0};
  const AxisFit a = FitAxis(v);
  EXPECT_FALSE(a.log);
  // span 200, 5% of it on either side: exactly representable sums.
  EXPECT_DOUBLE_EQ(a.lo, 90.0);
  EXPECT_DOUBLE_EQ(a.hi, 310.0);
  // The influence plot: ratios 0.59 .. 0.65 (gnuplot drew 0.01 .. 10).
  const std::vector<double> r = {0.59, 0.65, 0.6};
  const AxisFit b = FitAxis(r);
  EXPECT_FALSE(b.log);
  EXPECT_NEAR(b.lo, 0.587, 1e-12);
  EXPECT_NEAR(b.hi, 0.653, 1e-12);
}

TEST(PlotAxes, ADecadeOrMoreOfPositiveValuesGetsALogAxisPaddedInLogUnits) {
  // The full Pareto front: ratios from 0.8 to 109.
  const std::vector<double> v = {0.8, 1.0, 109.0, 3.0};
  const AxisFit a = FitAxis(v);
  EXPECT_TRUE(a.log);
  const double f = std::pow(109.0 / 0.8, 0.05);  // 5% of the span in log units
  EXPECT_NEAR(a.lo, 0.8 / f, 1e-12);
  EXPECT_NEAR(a.hi, 109.0 * f, 1e-9);
  EXPECT_NEAR(std::log(a.hi / a.lo), 1.1 * std::log(109.0 / 0.8), 1e-12);
  // Exactly kLogAxisSpan is logarithmic, just below is not.
  EXPECT_TRUE(FitAxis(std::vector<double>{1.0, 10.0}).log);
  EXPECT_FALSE(FitAxis(std::vector<double>{1.0, 9.99}).log);
  // Linear on request, and never log with a value <= 0.
  EXPECT_FALSE(FitAxis(v, AxisScale::kLinear).log);
  EXPECT_FALSE(FitAxis(std::vector<double>{0.0, 1.0, 1000.0}).log);
  EXPECT_FALSE(FitAxis(std::vector<double>{-1.0, 1.0}, AxisScale::kLog).log);
  // kLog for a small span: log, padded by 5% of the span in log units.
  const AxisFit l = FitAxis(std::vector<double>{2.0, 4.0}, AxisScale::kLog);
  EXPECT_TRUE(l.log);
  EXPECT_NEAR(l.lo, 2.0 / std::pow(2.0, 0.05), 1e-12);
}

TEST(PlotAxes, DegenerateInputsStillGiveAnAxis) {
  // No finite value: [0, 1].
  const AxisFit none = FitAxis(std::vector<double>{NAN, INFINITY});
  EXPECT_EQ(none.lo, 0.0);
  EXPECT_EQ(none.hi, 1.0);
  EXPECT_FALSE(none.log);
  EXPECT_EQ(FitAxis(std::vector<double>{}).hi, 1.0);
  // NaN ignored among finite values.
  const AxisFit some = FitAxis(std::vector<double>{NAN, 1.0, 3.0});
  EXPECT_DOUBLE_EQ(some.lo, 0.9);
  EXPECT_DOUBLE_EQ(some.hi, 3.1);
  // One value: 5% of itself on either side (0: +-0.05).
  const AxisFit one = FitAxis(std::vector<double>{-4.0});
  EXPECT_DOUBLE_EQ(one.lo, -4.2);
  EXPECT_DOUBLE_EQ(one.hi, -3.8);
  const AxisFit zero = FitAxis(std::vector<double>{0.0, 0.0});
  EXPECT_DOUBLE_EQ(zero.lo, -0.05);
  EXPECT_DOUBLE_EQ(zero.hi, 0.05);
  // Values equal but for rounding (IAE ratios of two equal sets) are one value: 1 +- 5%.
  const AxisFit flat = FitAxis(std::vector<double>{1.0, 1.0 + 2e-16, 1.0 - 1e-16});
  EXPECT_NEAR(flat.lo, 0.95, 1e-12);
  EXPECT_NEAR(flat.hi, 1.05, 1e-12);
  // A positive constant on a log axis: a factor 1.05 either side.
  const AxisFit c = FitAxis(std::vector<double>{2.0, 2.0}, AxisScale::kLog);
  EXPECT_TRUE(c.log);
  EXPECT_DOUBLE_EQ(c.lo, 2.0 / 1.05);
  EXPECT_DOUBLE_EQ(c.hi, 2.1);
}

TEST(PlotAxes, GnuplotCommandsSetTheScaleAndTheRange) {
  EXPECT_EQ(GnuplotAxis("y", AxisFit{90.0, 310.0, false}),
            "unset logscale y\nset yrange [90:310]\n");
  EXPECT_THAT(GnuplotAxis("x", AxisFit{0.5, 200.0, true}),
              HasSubstr("set logscale x\nset xrange [0.5:200]\n"));
}

}  // namespace
}  // namespace smctune
