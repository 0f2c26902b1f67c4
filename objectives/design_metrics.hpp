#pragma once
// Design metrics: properties of a gain set that need no simulation, computed from the
// linearisations of the observer and the tracking differentiator (docs/spec.md sections 7 and 8, on
// the observer and the differentiator). They name the two ways a fast, lightly damped filter fails
// in practice: it rings as soon as the model is wrong (low damping), and it outruns the digital
// controller that samples it (natural frequency close to the sample rate).
//
// For the linear poles lambda_i of a part (ObserverParams::LinearPoles,
// DifferentiatorParams::LinearPoles):
//
//   <part>_damping = min_i  -Re(lambda_i) / |lambda_i|      dimensionless, in (0, 1] when stable
//   <part>_wn_ts   = max_i |lambda_i| * Ts                  dimensionless (rad per sample period)
//
// For the observer's second-order polynomial s^2 + R a2 b2 s + R^2 a1 b1 the first is the usual
// damping ratio a2 b2 / (2 sqrt(a1 b1)) while that is below 1 (two real poles give 1), and
// max |lambda| is the natural frequency R sqrt(a1 b1). For the fourth-order differentiator it is
// the damping of its least damped pole pair. A metric of a part the controller does not use has
// no value (nullopt).
//
// They are named metrics of constraints (objectives/cost.hpp: `--constraint observer_damping>=0.3`)
// beside the run metrics of objectives/metric_table.hpp. This table is the one list of their
// names: the constraint parser, its error message, the tuning problem (one constraint per
// problem, or per distinct sample time for the *_wn_ts metrics; tuner/tuning_problem.hpp) and
// docs/README.md derive from it. They cannot be objectives (there is no run to normalise by).

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "core/controller.hpp"

namespace smctune {

/// The part of the controller a design metric describes.
enum class DesignPart { kObserver, kDifferentiator };

struct DesignMetricDef {
  const char* name;
  const char* unit;
  const char* meaning;
  DesignPart part;
  bool uses_sample_time;  ///< false: the value is the same at every Ts
  /// Value for controller c sampled at Ts, or nullopt if c does not use the part.
  std::optional<double> (*eval)(const ControllerConfig& c, double sample_time);
};

/// The design metrics, in report order: observer_damping, observer_wn_ts,
/// differentiator_damping, differentiator_wn_ts.
const std::vector<DesignMetricDef>& DesignMetrics();
/// The definition named `name`, or nullptr.
const DesignMetricDef* FindDesignMetric(const std::string& name);
/// "observer_damping, observer_wn_ts, ..." (for messages).
std::string DesignMetricNameList();
/// The table of docs/constraints.md (name, unit, part, per sample time, meaning), generated
/// from DesignMetrics() (a test keeps the file current).
std::string DesignMetricsMarkdown();
/// Throws InputError if controller c does not use the part metric d describes; the one-line
/// message starts with `where` and names the metric and the structure, e.g.
/// "<where>: observer_damping needs an observer (structure.observer = true), and SPNFTSM has
/// structure.observer = false".
void RequireDesignMetric(const DesignMetricDef& d, const ControllerConfig& c,
                         const std::string& where);

/// min_i -Re(p_i)/|p_i| over the poles (1 for an empty list).
double MinDampingRatio(const std::vector<std::complex<double>>& poles);
/// max_i |p_i| (0 for an empty list).
double MaxPoleMagnitude(const std::vector<std::complex<double>>& poles);

}  // namespace smctune
