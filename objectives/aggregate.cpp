#include "objectives/aggregate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>

#include "core/math.hpp"

namespace smctune {
namespace {

/// Sorted copy of values after checking that there is one and that all are finite.
std::vector<double> SortedChecked(std::span<const double> values, bool descending) {
  if (values.empty()) throw InputError("cannot aggregate zero samples");
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw InputError("sample value [" + std::to_string(i) + "] = " + FormatValue(values[i]) +
                       " must be finite");
  std::vector<double> v(values.begin(), values.end());
  if (descending)
    std::sort(v.begin(), v.end(), std::greater<double>());
  else
    std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

std::string Aggregation::ToString() const {
  switch (kind) {
    case AggregationKind::kMean:
      return "mean";
    case AggregationKind::kGeomean:
      return "geomean";
    case AggregationKind::kMax:
      return "max";
    case AggregationKind::kQuantile:
      return "quantile:" + FormatValue(param);
    case AggregationKind::kCvar:
      return "cvar:" + FormatValue(param);
  }
  return "?";
}

bool Aggregation::IsValid(std::string* error) const {
  if (kind == AggregationKind::kQuantile && !(param >= 0.0 && param <= 1.0)) {
    if (error) *error = ToString() + " violates 0 <= Q <= 1";
    return false;
  }
  if (kind == AggregationKind::kCvar && !(param >= 0.0 && param < 1.0)) {
    if (error) *error = ToString() + " violates 0 <= ALPHA < 1";
    return false;
  }
  return true;
}

Aggregation ParseAggregation(const std::string& text) {
  const std::string usage = std::string(" (valid: ") + kAggregationForms + ")";
  Aggregation a;
  if (text == "mean") return a;
  if (text == "geomean") {
    a.kind = AggregationKind::kGeomean;
    return a;
  }
  if (text == "max") {
    a.kind = AggregationKind::kMax;
    return a;
  }
  const auto colon = text.find(':');
  const std::string head = text.substr(0, colon);
  if (colon == std::string::npos || (head != "quantile" && head != "cvar"))
    throw InputError("aggregation \"" + text + "\" is unknown" + usage);
  a.kind = head == "quantile" ? AggregationKind::kQuantile : AggregationKind::kCvar;
  const std::string num = text.substr(colon + 1);
  char* end = nullptr;
  a.param = std::strtod(num.c_str(), &end);
  if (num.empty() || *end != '\0')
    throw InputError("aggregation \"" + text + "\": \"" + num + "\" is not a number" + usage);
  std::string err;
  if (!a.IsValid(&err)) throw InputError("aggregation " + err);
  return a;
}

double Mean(std::span<const double> values) {
  const std::vector<double> v = SortedChecked(values, false);  // sorted: a fixed summation order
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

double Geomean(std::span<const double> values) {
  const std::vector<double> v = SortedChecked(values, false);  // a fixed summation order
  if (v.front() < 0.0)
    throw InputError("geomean of a negative sample value " + FormatValue(v.front()) +
                     " (the geometric mean needs values >= 0)");
  if (v.front() == 0.0) return 0.0;
  double sum = 0.0;
  for (double x : v) sum += std::log(x);
  return std::exp(sum / static_cast<double>(v.size()));
}

double Max(std::span<const double> values) { return SortedChecked(values, true).front(); }

double Quantile(std::span<const double> values, double q) {
  if (!(q >= 0.0 && q <= 1.0))
    throw InputError("quantile Q = " + FormatValue(q) + " violates 0 <= Q <= 1");
  const std::vector<double> v = SortedChecked(values, false);
  const double h = static_cast<double>(v.size() - 1) * q;
  const std::size_t j = static_cast<std::size_t>(std::floor(h));
  if (j + 1 >= v.size()) return v.back();
  return v[j] + (h - static_cast<double>(j)) * (v[j + 1] - v[j]);
}

double Cvar(std::span<const double> values, double alpha) {
  if (!(alpha >= 0.0 && alpha < 1.0))
    throw InputError("cvar ALPHA = " + FormatValue(alpha) + " violates 0 <= ALPHA < 1");
  const std::vector<double> y = SortedChecked(values, true);
  const double m = (1.0 - alpha) * static_cast<double>(y.size());
  if (m <= 1.0) return y.front();
  const std::size_t f = static_cast<std::size_t>(std::floor(m));
  double sum = 0.0;
  for (std::size_t k = 0; k < f; ++k) sum += y[k];
  if (f < y.size()) sum += (m - static_cast<double>(f)) * y[f];
  return sum / m;
}

double Aggregate(const Aggregation& a, std::span<const double> values) {
  switch (a.kind) {
    case AggregationKind::kMean:
      return Mean(values);
    case AggregationKind::kGeomean:
      return Geomean(values);
    case AggregationKind::kMax:
      return Max(values);
    case AggregationKind::kQuantile:
      return Quantile(values, a.param);
    case AggregationKind::kCvar:
      return Cvar(values, a.param);
  }
  return Mean(values);
}

Interval WilsonInterval(long k, long n, double z) {
  if (n < 0 || k < 0 || k > n)
    throw InputError("Wilson interval: k = " + std::to_string(k) + ", n = " + std::to_string(n) +
                     " violates 0 <= k <= n");
  if (n == 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn, z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denom;
  const double half = z / denom * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

}  // namespace smctune
