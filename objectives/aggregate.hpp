#pragma once
// Aggregation of one metric over ensemble samples, and the interval statistics of a win rate.
// Metrics are costs (smaller is better), so the "worst" samples are the largest values.
//
// For values x_1..x_n (n >= 1) and x_(1) <= ... <= x_(n) sorted ascending:
//   mean         (1/n) sum x_i
//   geomean      exp((1/n) sum ln x_i) for x_i >= 0 (0 when any x_i = 0; a negative value is
//                rejected). It is the one aggregate that commutes with the per-sample
//                normalisation: geomean(x) / geomean(p) = geomean(x_i / p_i) over the same
//                samples, so a cost that normalises the aggregate by the paper's gains'
//                aggregate is the typical (geometric-mean) per-sample ratio, and lowering it
//                weighs an easy plant's ratio as much as a hard one's. mean, quantile, cvar and
//                max are dominated by the hardest samples' absolute values instead.
//   max          x_(n)
//   quantile:Q   Q in [0, 1], Hyndman-Fan type 7 (R's default, numpy's "linear"):
//                h = (n - 1) Q, j = floor(h): x_(j+1) + (h - j) (x_(j+2) - x_(j+1))
//                (x_(j+2) is not needed when h = n - 1). quantile:0 = min, quantile:1 = max,
//                quantile:0.5 = the median.
//   cvar:ALPHA   ALPHA in [0, 1): the mean of the worst (1 - ALPHA) fraction of the samples,
//                counting fractions of a sample (the conditional value-at-risk of the empirical
//                distribution, Rockafellar-Uryasev): with m = (1 - ALPHA) n and the values
//                sorted descending y_1 >= y_2 >= ..., f = floor(m),
//                  cvar = (sum_{k<=f} y_k + (m - f) y_{f+1}) / m       (y_{f+1} unused if m = f)
//                e.g. n = 10: cvar:0.8 = mean of the 2 largest, cvar:0.75 = (y_1 + y_2 + y_3/2)
//                / 2.5, cvar:0.9 = y_1 (= max), cvar:0 = mean. When m < 1, cvar = y_1.
// Non-finite values are rejected (a failed sample is a typed outcome, never a NaN here).
//
// Wilson score interval for k successes in n trials at confidence level given by z
// (z = 1.959963984540054 for 95%):
//   p = k / n, centre = (p + z^2 / (2n)) / (1 + z^2 / n),
//   half = z / (1 + z^2 / n) sqrt(p (1 - p) / n + z^2 / (4 n^2)),  interval [centre -+ half]
// (n = 0 gives [0, 1]).

#include <span>
#include <string>
#include <vector>

namespace smctune {

enum class AggregationKind { kMean, kGeomean, kMax, kQuantile, kCvar };

struct Aggregation {
  AggregationKind kind = AggregationKind::kMean;
  double param = 0.0;  ///< Q of quantile, ALPHA of cvar

  /// "mean", "geomean", "max", "quantile:0.9", "cvar:0.9" (round-trips through ParseAggregation).
  std::string ToString() const;
  bool IsValid(std::string* error) const;
};

/// The accepted forms, for usage texts and messages.
inline constexpr const char* kAggregationForms = "mean, geomean, max, quantile:Q, cvar:ALPHA";

/// Parses "mean", "geomean", "max", "quantile:Q" or "cvar:ALPHA". Throws InputError naming the text
/// and the rule ("cvar:1 violates 0 <= ALPHA < 1").
Aggregation ParseAggregation(const std::string& text);

/// The aggregate of values (see above). Throws InputError for an empty span or a non-finite
/// value (naming its position).
double Aggregate(const Aggregation& a, std::span<const double> values);

double Mean(std::span<const double> values);
/// Geometric mean of values >= 0 (0 if any is 0); throws InputError for a negative value.
double Geomean(std::span<const double> values);
double Max(std::span<const double> values);
/// Type-7 quantile of values, Q in [0, 1].
double Quantile(std::span<const double> values, double q);
/// Empirical CVaR, ALPHA in [0, 1).
double Cvar(std::span<const double> values, double alpha);

struct Interval {
  double low = 0.0, high = 1.0;
};
inline constexpr double kZ95 = 1.959963984540054;
/// Wilson score interval of k successes in n trials (0 <= k <= n).
Interval WilsonInterval(long k, long n, double z = kZ95);

}  // namespace smctune
