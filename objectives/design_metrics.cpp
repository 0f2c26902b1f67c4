#include "objectives/design_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

namespace smctune {

double MinDampingRatio(const std::vector<std::complex<double>>& poles) {
  double z = 1.0;
  for (const auto& p : poles) {
    const double mag = std::abs(p);
    if (mag > 0.0) z = std::min(z, -p.real() / mag);
  }
  return z;
}

double MaxPoleMagnitude(const std::vector<std::complex<double>>& poles) {
  double m = 0.0;
  for (const auto& p : poles) m = std::max(m, std::abs(p));
  return m;
}

namespace {

std::optional<double> ObserverDamping(const ControllerConfig& c, double) {
  if (!c.use_observer) return std::nullopt;
  return MinDampingRatio(c.observer.LinearPoles());
}
std::optional<double> ObserverWnTs(const ControllerConfig& c, double ts) {
  if (!c.use_observer) return std::nullopt;
  return MaxPoleMagnitude(c.observer.LinearPoles()) * ts;
}
std::optional<double> DifferentiatorDamping(const ControllerConfig& c, double) {
  if (c.reference_filter != ReferenceFilter::kAtd) return std::nullopt;
  return MinDampingRatio(c.differentiator.LinearPoles());
}
std::optional<double> DifferentiatorWnTs(const ControllerConfig& c, double ts) {
  if (c.reference_filter != ReferenceFilter::kAtd) return std::nullopt;
  return MaxPoleMagnitude(c.differentiator.LinearPoles()) * ts;
}

}  // namespace

const std::vector<DesignMetricDef>& DesignMetrics() {
  static const std::vector<DesignMetricDef> defs = {
      {"observer_damping", "1", "smallest damping ratio of the observer's linear poles",
       &ObserverDamping},
      {"observer_wn_ts", "rad/sample", "observer natural frequency times the sample period",
       &ObserverWnTs},
      {"differentiator_damping", "1",
       "smallest damping ratio of the tracking differentiator's linear poles",
       &DifferentiatorDamping},
      {"differentiator_wn_ts", "rad/sample",
       "largest differentiator pole magnitude times the sample period", &DifferentiatorWnTs},
  };
  return defs;
}

const DesignMetricDef* FindDesignMetric(const std::string& name) {
  for (const DesignMetricDef& d : DesignMetrics())
    if (name == d.name) return &d;
  return nullptr;
}

}  // namespace smctune
