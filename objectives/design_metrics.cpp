#include "objectives/design_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include "core/math.hpp"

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
       DesignPart::kObserver, false, &ObserverDamping},
      {"observer_wn_ts", "rad/sample", "observer natural frequency times the sample period",
       DesignPart::kObserver, true, &ObserverWnTs},
      {"differentiator_damping", "1",
       "smallest damping ratio of the tracking differentiator's linear poles",
       DesignPart::kDifferentiator, false, &DifferentiatorDamping},
      {"differentiator_wn_ts", "rad/sample",
       "largest differentiator pole magnitude times the sample period", DesignPart::kDifferentiator,
       true, &DifferentiatorWnTs},
  };
  return defs;
}

const DesignMetricDef* FindDesignMetric(const std::string& name) {
  for (const DesignMetricDef& d : DesignMetrics())
    if (name == d.name) return &d;
  return nullptr;
}

std::string DesignMetricNameList() {
  std::string s;
  for (const DesignMetricDef& d : DesignMetrics())
    s += (s.empty() ? "" : ", ") + std::string(d.name);
  return s;
}

std::string DesignMetricsMarkdown() {
  std::string s =
      "| metric | unit | part (needs) | one constraint per | meaning |\n|---|---|---|---|---|\n";
  for (const DesignMetricDef& d : DesignMetrics())
    s += std::string("| `") + d.name + "` | " + d.unit + " | " +
         (d.part == DesignPart::kObserver ? "observer (`structure.observer = true`)"
                                          : "differentiator (`reference_filter = atd`)") +
         " | " + (d.uses_sample_time ? "distinct sample time" : "problem") + " | " + d.meaning +
         " |\n";
  return s;
}

void RequireDesignMetric(const DesignMetricDef& d, const ControllerConfig& c,
                         const std::string& where) {
  // The part is in use exactly when eval has a value (the Ts does not matter for that).
  if (d.eval(c, 1.0)) return;
  const bool obs = d.part == DesignPart::kObserver;
  throw InputError(where + ": " + d.name + " needs " +
                   (obs ? "an observer (structure.observer = true)"
                        : "the tracking differentiator (reference_filter = atd)") +
                   ", and " + c.name + " has " +
                   (obs ? std::string("structure.observer = false")
                        : "reference_filter = " + ToString(c.reference_filter)));
}

}  // namespace smctune
