#include "objectives/metric_residuals.hpp"

#include <cmath>
#include <string>

#include "core/math.hpp"

namespace smctune {

long WindowSampleCount(const Scenario& sc) {
  long n = 0;
  for (long k = 0; k < sc.Steps(); ++k)
    if (InMetricWindow(static_cast<double>(k) * sc.sample_time, sc.metrics.t0, sc.sample_time)) ++n;
  return n;
}

long ResidualCount(MetricId id, long window_samples) {
  return Metric(id).fold == MetricFold::kSum ? window_samples : 1;
}

double FoldResidual(double scale, double value) { return std::sqrt(scale * value); }

MetricResidualSink::MetricResidualSink(std::vector<std::pair<MetricId, double>> terms,
                                       double sample_time, double t0, double* out)
    : terms_(std::move(terms)), stepper_(sample_time, t0, 0.0), out_(out) {
  // kSum terms only, and no kSum contribution reads the step-response quantities, so the
  // stepper's target does not matter here.
  for (const auto& [id, scale] : terms_)
    if (Metric(id).fold != MetricFold::kSum)
      throw InputError(std::string("metric ") + Metric(id).name +
                       " has no per-instant residual form");
}

void MetricResidualSink::OnSample(const Sample& s) {
  MetricStep x;
  if (!stepper_.Next(s, &x)) return;
  for (const auto& [id, scale] : terms_) *out_++ = std::sqrt(scale * Metric(id).contribution(x));
  ++written_;
}

}  // namespace smctune
