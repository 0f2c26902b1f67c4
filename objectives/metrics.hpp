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
//
// On paper-4.1 (x_d = 0, no noise) e1 and the given error coincide.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "core/simulator.hpp"
#include "objectives/metric_table.hpp"

namespace smctune {

struct Metrics {
  double ise = 0.0, iae = 0.0, itae = 0.0;
  double ise_given = 0.0, iae_given = 0.0;
  double effort = 0.0, u_max = 0.0, tv_u = 0.0;
  std::optional<double> arrival_time;  ///< nullopt: never settled in the band
  std::optional<double> observer_ise;  ///< nullopt: no observer
  long samples = 0;

  /// Value by name; arrival_time of a run that never settled counts as the window's end.
  /// Throws InputError naming the valid metrics for an unknown name.
  double Get(const std::string& name, double window_end) const;
  /// The same by id (observer_ise without observer throws InputError).
  double Get(MetricId id, double window_end) const;
  /// The stored value (nullopt: never settled / no observer).
  std::optional<double> Value(MetricId id) const;
  void Set(MetricId id, std::optional<double> v);
  /// True if the metric exists for this run (observer_ise needs an observer).
  bool Has(const std::string& name) const;
};

/// All metric names, in the order reports use (the table's order).
const std::vector<std::string>& MetricNames();

/// Streams samples into Metrics: folds every table entry's contribution (kMetricTable).
class MetricAccumulator final : public SampleSink {
 public:
  MetricAccumulator(double sample_time, const MetricWindow& window, bool has_observer);
  void OnSample(const Sample& s) override;
  /// The metrics so far (arrival_time is resolved here).
  Metrics Result() const;

 private:
  template <std::size_t I>
  void Fold(const MetricStep& x);
  template <std::size_t... I>
  void FoldAll(const MetricStep& x, std::index_sequence<I...>);

  MetricStepper stepper_;
  MetricWindow w_;
  bool has_observer_;
  std::array<double, kNumMetrics> acc_{};  // kSum / kMax folds, by table index
  double last_outside_t_ = -1.0;           // kArrival: latest t_k with c_k > band
  double first_t_ = 0.0;
  long samples_ = 0;
};

}  // namespace smctune
