#include "objectives/metrics.hpp"

#include <cmath>

#include "core/math.hpp"

namespace smctune {

const std::vector<std::string>& MetricNames() {
  static const std::vector<std::string> names = {
      "ise",    "iae",   "itae", "ise_given",    "iae_given",
      "effort", "u_max", "tv_u", "arrival_time", "observer_ise"};
  return names;
}

bool Metrics::Has(const std::string& name) const {
  if (name == "observer_ise") return observer_ise.has_value();
  for (const auto& n : MetricNames())
    if (n == name) return true;
  return false;
}

double Metrics::Get(const std::string& name, double window_end) const {
  if (name == "ise") return ise;
  if (name == "iae") return iae;
  if (name == "itae") return itae;
  if (name == "ise_given") return ise_given;
  if (name == "iae_given") return iae_given;
  if (name == "effort") return effort;
  if (name == "u_max") return u_max;
  if (name == "tv_u") return tv_u;
  if (name == "arrival_time") return arrival_time.value_or(window_end);
  if (name == "observer_ise") {
    if (!observer_ise) throw InputError("metric observer_ise needs a controller with an observer");
    return *observer_ise;
  }
  std::string list;
  for (const auto& n : MetricNames()) list += (list.empty() ? "" : ", ") + n;
  throw InputError("metric \"" + name + "\" is not one of: " + list);
}

MetricAccumulator::MetricAccumulator(double sample_time, const MetricWindow& window,
                                     bool has_observer)
    : ts_(sample_time), w_(window) {
  if (has_observer) m_.observer_ise = 0.0;
}

void MetricAccumulator::OnSample(const Sample& s) {
  // Small tolerance so that t0 = k Ts includes the instant k despite rounding of k * Ts.
  if (s.t < w_.t0 - 1e-9 * ts_) return;
  const double e = s.x1 - s.r;
  const double eg = s.x1 - s.xd;
  const double ae = std::abs(e);
  m_.ise += e * e * ts_;
  m_.iae += ae * ts_;
  m_.itae += s.t * ae * ts_;
  m_.ise_given += eg * eg * ts_;
  m_.iae_given += std::abs(eg) * ts_;
  m_.effort += s.u * s.u * ts_;
  m_.u_max = std::max(m_.u_max, std::abs(s.u));
  if (!first_) m_.tv_u += std::abs(s.u - u_prev_);
  if (m_.observer_ise) {
    const double de = s.d_hat - s.d;
    *m_.observer_ise += de * de * ts_;
  }
  if (ae > w_.arrival_band) last_outside_t_ = s.t;
  if (first_) first_t_ = s.t;
  first_ = false;
  any_ = true;
  u_prev_ = s.u;
  ++m_.samples;
}

Metrics MetricAccumulator::Result() const {
  Metrics out = m_;
  if (!any_) return out;
  if (last_outside_t_ < 0.0) {
    out.arrival_time = first_t_;  // inside the band from the start of the window
  } else {
    const double t_next = last_outside_t_ + ts_;
    // Settled only if a sample after the last excursion exists.
    if (t_next <= first_t_ + (m_.samples - 1) * ts_ + 1e-9 * ts_) out.arrival_time = t_next;
  }
  return out;
}

}  // namespace smctune
