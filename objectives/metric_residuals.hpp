#pragma once
// Least-squares residuals of cost terms, derived from the metric table
// (objectives/metric_table.hpp), so that a residual cannot drift from the metric it stands for.
//
// A cost term a m (a = w / (S P) >= 0: weight w, paper value P, S scenarios; objectives/cost.hpp)
// of metric m becomes
//   kSum:            n residuals, one per window instant, r_k = sqrt(a c_k);  sum r_k^2 = a m
//   kMax, kArrival:  1 residual r = sqrt(a m)                                  r^2 = a m
// where c_k is the metric's per-sample contribution and m the accumulated value (for
// arrival_time of a run that never settles, the window's end, as in the cost).

#include <utility>
#include <vector>

#include "core/scenario.hpp"
#include "core/simulator.hpp"
#include "objectives/metric_table.hpp"

namespace smctune {

/// Control instants k = 0 .. Steps()-1 of the scenario inside its metric window.
long WindowSampleCount(const Scenario& sc);

/// Residuals a term contributes over n window instants (n for kSum, 1 otherwise).
long ResidualCount(MetricId id, long window_samples);

/// The single residual of a kMax / kArrival term: sqrt(a m).
double FoldResidual(double scale, double value);

/// Streams the per-instant residuals of the kSum terms of one scenario into out (room for
/// window_samples * terms.size() values), interleaved term-major within an instant:
/// out[k * T + j] = sqrt(a_j c_j(k)). Throws InputError for a term that is not kSum.
class MetricResidualSink final : public SampleSink {
 public:
  MetricResidualSink(std::vector<std::pair<MetricId, double>> terms, double sample_time, double t0,
                     double* out);
  void OnSample(const Sample& s) override;
  long written() const { return written_; }  ///< instants written

 private:
  std::vector<std::pair<MetricId, double>> terms_;
  MetricStepper stepper_;
  double* out_;
  long written_ = 0;
};

}  // namespace smctune
