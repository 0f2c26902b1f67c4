#pragma once
// Metrics over one run, accumulated from the control-instant samples t_k = k Ts with
// t0 <= t_k (the scenario's metric window). Each metric's formula lives in ONE place, the
// metric table (objectives/metric_table.hpp); in short (rectangle sums, docs/spec.md section
// 11):
//
//   ise          = sum e1(t_k)^2 Ts                      rad^2 s     e1 = x1 - r (clean reference)
//   iae          = sum |e1(t_k)| Ts                      rad s
//   itae         = sum t_k |e1(t_k)| Ts                  rad s^2
//   ise_given    = sum (x1 - x_d)^2 Ts, iae_given        against the signal the controller used
//   effort       = sum u_k^2 Ts                          (input unit)^2 s
//   u_max        = max |u_k|
//   tv_u         = sum_{k>k0} |u_k - u_{k-1}|            total variation (chattering)
//   arrival_time = first t_k after which |e1| <= band holds for every later sample (null if never)
//   observer_ise = sum (d_hat - d)^2 Ts                  only with an observer
//   overshoot    = max (dir (x1 - r_T))^+                 beyond the target r_T
//   rise_time    = t90 - t10 of the move x1_0 -> r_T      (null if 90% is never reached)
//   ss_error     = |e1| at the window's last instant
//   u_rms        = sqrt(sum u_k^2 / n)                    over the n window instants
//
// On paper-4.1 (x_d = 0, no noise) e1 and the given error coincide.

#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "core/simulator.hpp"
#include "objectives/metric_table.hpp"

namespace smctune {

/// The metrics of one run, by the table's index (MetricId): one value per kMetricTable entry,
/// so readers, writers and reports loop over the table instead of naming fields.
struct Metrics {
  /// nullopt for a time that never came (MayNeverHappen: never settled in the band, never
  /// reached 90% of the move) and for a metric without its part (observer_ise without an
  /// observer); every other entry starts at 0.
  std::array<std::optional<double>, kNumMetrics> values = Initial();
  long samples = 0;

  /// The stored value of a metric that exists in every run (its fold cannot miss and it needs
  /// no part), or of an optional one that has a value. Throws std::logic_error for a missing
  /// value: read those through Value().
  double operator[](MetricId id) const;
  /// The stored value (nullopt: never happened / no observer).
  std::optional<double> Value(MetricId id) const { return values[static_cast<std::size_t>(id)]; }
  /// Stores v; a metric that exists in every run stores v.value_or(0).
  void Set(MetricId id, std::optional<double> v);
  /// Value by name; a time that never came (arrival_time, rise_time: MayNeverHappen) counts as
  /// the window's end.
  /// Throws InputError naming the valid metrics for an unknown name.
  double Get(const std::string& name, double window_end) const;
  /// The same by id (observer_ise without observer throws InputError).
  double Get(MetricId id, double window_end) const;
  /// True if the metric exists for this run (observer_ise needs an observer).
  bool Has(const std::string& name) const;

  /// True for a metric every run has: its fold cannot miss and it needs no part.
  static constexpr bool AlwaysPresent(const MetricDef& d) {
    return !MayNeverHappen(d.fold) && !d.needs_observer;
  }

 private:
  static constexpr std::array<std::optional<double>, kNumMetrics> Initial() {
    std::array<std::optional<double>, kNumMetrics> v{};
    for (std::size_t i = 0; i < kNumMetrics; ++i)
      if (AlwaysPresent(kMetricTable[i])) v[i] = 0.0;
    return v;
  }
};

/// All metric names, in the order reports use (the table's order).
const std::vector<std::string>& MetricNames();

/// The first value of a fold's accumulator: infinity (not yet) for kRise's first crossings,
/// else 0.
constexpr double InitialFold(MetricFold f) {
  return f == MetricFold::kRise ? std::numeric_limits<double>::infinity() : 0.0;
}

/// The folds of one run so far by table index (acc: the kSum, kMax, kLast, kRms value, kRise's
/// t90; aux: kRise's t10), the kArrival state, the window's first instant and its sample count.
struct MetricFolds {
  MetricFolds() {
    for (std::size_t i = 0; i < kNumMetrics; ++i)
      acc[i] = aux[i] = InitialFold(kMetricTable[i].fold);
  }
  std::array<double, kNumMetrics> acc{}, aux{};
  double last_outside_t = -1.0;  ///< kArrival: latest t_k with c_k > band (-1: none)
  double first_t = 0.0;
  long samples = 0;
};

/// Metrics from the folds of a run (arrival_time resolved; observer_ise only with an observer).
Metrics ResolveMetrics(const MetricFolds& f, double sample_time, bool has_observer);

namespace metric_fold {
/// Folds table entry I's contribution at x into acc and aux (MetricFolds) or last_outside_t
/// (kArrival) if take, else leaves them: the one fold every accumulator uses, written as selects
/// so that a loop over lanes vectorises. The table is constexpr, so the contribution call and
/// the fold branch resolve at compile time.
template <std::size_t I>
inline void Fold(bool take, const MetricStep& x, double band, double& acc, double& aux,
                 double& last_outside_t) {
  constexpr MetricDef d = kMetricTable[I];
  static_assert(static_cast<std::size_t>(d.id) == I, "kMetricTable is ordered by MetricId");
  // Every operation unconditional, then a select: a conditional floating-point operation may
  // trap, and the vectoriser does not speculate it.
  const double c = d.contribution(x);
  if constexpr (d.fold == MetricFold::kSum || d.fold == MetricFold::kRms) {
    const double sum = acc + c;
    acc = take ? sum : acc;
  } else if constexpr (d.fold == MetricFold::kMax) {
    const double most = std::max(acc, c);
    acc = take ? most : acc;
  } else if constexpr (d.fold == MetricFold::kArrival) {
    const bool outside = c > band;
    last_outside_t = take & outside ? x.t : last_outside_t;
  } else if constexpr (d.fold == MetricFold::kLast) {
    acc = take ? c : acc;
  } else {
    static_assert(d.fold == MetricFold::kRise, "every fold is handled");
    // The first crossing is the least crossing instant (a min, as kMax's max, vectorises).
    constexpr double kNone = std::numeric_limits<double>::infinity();
    const bool at10 = c >= 0.1, at90 = c >= 0.9;
    const double t10 = at10 ? x.t : kNone, t90 = at90 ? x.t : kNone;
    const double first10 = std::min(aux, t10), first90 = std::min(acc, t90);
    aux = take ? first10 : aux;
    acc = take ? first90 : acc;
  }
}
}  // namespace metric_fold

/// Streams samples into Metrics: folds every table entry's contribution (kMetricTable).
class MetricAccumulator final : public SampleSink {
 public:
  /// The scenario's sample time, metric window and target (MetricTarget).
  MetricAccumulator(const Scenario& sc, bool has_observer);
  /// target: r_T, the clean reference at the window's last instant.
  MetricAccumulator(double sample_time, const MetricWindow& window, double target,
                    bool has_observer);
  void OnSample(const Sample& s) override;
  /// The metrics so far (arrival_time is resolved here).
  Metrics Result() const;

 private:
  template <std::size_t... I>
  void FoldAll(const MetricStep& x, std::index_sequence<I...>);

  MetricStepper stepper_;
  MetricWindow w_;
  bool has_observer_;
  MetricFolds f_;
};

}  // namespace smctune
