#include "objectives/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "core/math.hpp"

namespace smctune {

const MetricDef& MetricByName(const std::string& name) {
  for (const MetricDef& d : kMetricTable)
    if (name == d.name) return d;
  throw InputError("metric \"" + name + "\" is not one of: " + MetricNameList());
}

bool IsMetricName(const std::string& name) {
  for (const MetricDef& d : kMetricTable)
    if (name == d.name) return true;
  return false;
}

std::string MetricNameList() {
  std::string list;
  for (const MetricDef& d : kMetricTable) list += (list.empty() ? "" : ", ") + std::string(d.name);
  return list;
}

const std::vector<std::string>& MetricNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const MetricDef& d : kMetricTable) n.emplace_back(d.name);
    return n;
  }();
  return names;
}

double Metrics::operator[](MetricId id) const {
  const std::optional<double>& v = values[static_cast<std::size_t>(id)];
  if (!v)
    throw std::logic_error(std::string("metric ") + Metric(id).name +
                           " has no value in this run (read it with Metrics::Value)");
  return *v;
}

void Metrics::Set(MetricId id, std::optional<double> v) {
  const std::size_t i = static_cast<std::size_t>(id);
  values[i] = AlwaysPresent(kMetricTable[i]) ? v.value_or(0.0) : v;
}

bool Metrics::Has(const std::string& name) const {
  if (!IsMetricName(name)) return false;
  const MetricDef& d = MetricByName(name);
  return !d.needs_observer || Value(d.id).has_value();
}

double Metrics::Get(MetricId id, double window_end) const {
  const MetricDef& d = Metric(id);
  const std::optional<double> v = Value(id);
  if (MayNeverHappen(d.fold)) return v.value_or(window_end);
  if (!v)
    throw InputError(std::string("metric ") + d.name + " needs a controller with an observer");
  return *v;
}

double Metrics::Get(const std::string& name, double window_end) const {
  return Get(MetricByName(name).id, window_end);
}

MetricAccumulator::MetricAccumulator(const Scenario& sc, bool has_observer)
    : MetricAccumulator(sc.sample_time, sc.metrics, MetricTarget(sc), has_observer) {}

MetricAccumulator::MetricAccumulator(double sample_time, const MetricWindow& window, double target,
                                     bool has_observer)
    : stepper_(sample_time, window.t0, target), w_(window), has_observer_(has_observer) {}

template <std::size_t... I>
void MetricAccumulator::FoldAll(const MetricStep& x, std::index_sequence<I...>) {
  (metric_fold::Fold<I>(true, x, w_.arrival_band, f_.acc[I], f_.aux[I], f_.last_outside_t), ...);
}

void MetricAccumulator::OnSample(const Sample& s) {
  MetricStep x;
  if (!stepper_.Next(s, &x)) return;
  FoldAll(x, std::make_index_sequence<kNumMetrics>{});
  if (f_.samples == 0) f_.first_t = s.t;
  ++f_.samples;
}

Metrics MetricAccumulator::Result() const {
  return ResolveMetrics(f_, stepper_.sample_time(), has_observer_);
}

Metrics ResolveMetrics(const MetricFolds& f, double ts, bool has_observer) {
  Metrics out;
  out.samples = f.samples;
  for (const MetricDef& d : kMetricTable) {
    const std::size_t i = static_cast<std::size_t>(d.id);
    if (d.needs_observer && !has_observer) continue;
    switch (d.fold) {
      case MetricFold::kSum:
      case MetricFold::kMax:
      case MetricFold::kLast:
        out.Set(d.id, f.acc[i]);
        break;
      case MetricFold::kRms:
        out.Set(d.id, f.samples > 0 ? std::sqrt(f.acc[i] / static_cast<double>(f.samples)) : 0.0);
        break;
      case MetricFold::kRise:
        // t10 <= t90 (c >= 0.9 implies c >= 0.1); t90 infinite: 90% never reached.
        if (std::isfinite(f.acc[i])) out.Set(d.id, f.acc[i] - f.aux[i]);
        break;
      case MetricFold::kArrival:
        if (f.samples == 0) break;
        if (f.last_outside_t < 0.0) {
          out.Set(d.id, f.first_t);  // inside the band from the start of the window
        } else {
          const double t_next = f.last_outside_t + ts;
          // Settled only if a sample after the last excursion exists.
          if (t_next <= f.first_t + (f.samples - 1) * ts + 1e-9 * ts) out.Set(d.id, t_next);
        }
        break;
    }
  }
  return out;
}

}  // namespace smctune
