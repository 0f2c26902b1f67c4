#pragma once
// Axis ranges fitted to the data: the one rule the gnuplot figures (validate, pareto) and the
// HTML report (results/html_report.hpp) share, so a static figure and its interactive view
// show the same range.
//
// FitAxis over the finite values v (NaN and +-inf ignored):
//   - logarithmic when the scale allows it, every value is > 0 and max / min >= kLogAxisSpan
//     (AxisScale::kAuto), or whenever every value is > 0 (AxisScale::kLog); the range is
//     [min / f, max * f] with f = (max / min)^kAxisPad (f = 1 + kAxisPad when max = min);
//   - otherwise linear, [min - kAxisPad span, max + kAxisPad span] with span = max - min
//     (span = |max|, or 1 when max = 0, if every value is equal).
// Values within kAxisFlat of each other (relative) count as one value. No value: [0, 1], linear.
// The range is the data's, not rounded out to decades or tics, so values between 100 and 300 fill
// the axis instead of a corner of 10 .. 10000.

#include <span>
#include <string>

namespace smctune {

/// max / min from which a positive axis is logarithmic under AxisScale::kAuto.
inline constexpr double kLogAxisSpan = 10.0;
/// Fraction of the span added below and above the data (in log units on a log axis).
inline constexpr double kAxisPad = 0.05;
/// Relative spread below which values count as equal.
inline constexpr double kAxisFlat = 1e-9;

enum class AxisScale { kAuto, kLinear, kLog };

struct AxisFit {
  double lo = 0.0, hi = 1.0;
  bool log = false;
};

AxisFit FitAxis(std::span<const double> v, AxisScale scale = AxisScale::kAuto);

/// gnuplot commands for axis ("x", "y"): "set logscale AXIS" or "unset logscale AXIS", then
/// "set AXISrange [lo:hi]" (10 significant digits), each ending in a newline.
std::string GnuplotAxis(const std::string& axis, const AxisFit& a);

}  // namespace smctune
