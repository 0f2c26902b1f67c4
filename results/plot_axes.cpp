// Axis ranges fitted to the data (results/plot_axes.hpp).
#include "results/plot_axes.hpp"

#include <algorithm>
#include <cmath>

#include "core/math.hpp"

namespace smctune {

AxisFit FitAxis(std::span<const double> v, AxisScale scale) {
  double lo = INFINITY, hi = -INFINITY;
  for (double x : v)
    if (std::isfinite(x)) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  AxisFit a;
  if (!(lo <= hi)) return a;  // no finite value
  // A spread within rounding (ratios of equal runs, 1 +- 1e-16) is one value: a range that
  // narrow would print as [1:1].
  if (hi - lo <= kAxisFlat * std::max(std::abs(lo), std::abs(hi))) lo = hi = 0.5 * (lo + hi);
  const bool positive = lo > 0.0;
  a.log = positive &&
          (scale == AxisScale::kLog || (scale == AxisScale::kAuto && hi / lo >= kLogAxisSpan));
  if (a.log) {
    const double f = hi > lo ? std::pow(hi / lo, kAxisPad) : 1.0 + kAxisPad;
    a.lo = lo / f;
    a.hi = hi * f;
    return a;
  }
  double span = hi - lo;
  if (span == 0.0) span = hi != 0.0 ? std::abs(hi) : 1.0;
  a.lo = lo - kAxisPad * span;
  a.hi = hi + kAxisPad * span;
  return a;
}

std::string GnuplotAxis(const std::string& axis, const AxisFit& a) {
  return std::string(a.log ? "set" : "unset") + " logscale " + axis + "\nset " + axis + "range [" +
         FormatNumber("%.10g", a.lo) + ":" + FormatNumber("%.10g", a.hi) + "]\n";
}

}  // namespace smctune
