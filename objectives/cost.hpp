#pragma once
// Composite tuning cost over one or several scenarios (dimensionless):
//
//   J(theta) = (1/S) sum_s sum_i w_i m_i(theta, s) / m_i(paper, s)
//
// Each metric is normalised by its value for the paper's gains on the same scenario, so the
// weights are dimensionless and J(paper) = sum_i w_i. A constraint bounds a metric m from above
// or below by a limit L:
//
//   "m<=L", "m>=L"      absolute:  L = limit                      (e.g. "u_max<=50")
//   "m<=Fx", "m>=Fx"    relative:  L = F * m(paper)               (e.g. "tv_u<=1x")
//
// and enters the optimiser as a dimensionless g <= 0 (the relative violation, the same scale
// for both senses):
//
//   m <= L:   g = m / L - 1          m >= L:   g = 1 - m / L
//
// L must be > 0: the limit is parsed as a finite number > 0, and a relative limit needs a paper
// value > 0. L = 0 is refused for both senses because it makes no sense: every metric is >= 0,
// so "m<=0" would ask for an exactly zero metric (and g = m / L has no scale), and "m>=0" always
// holds. m is either a run metric (objectives/metric_table.hpp; one constraint per scenario or
// ensemble group, m is that group's aggregate) or a design metric of the gains and the sample
// time (objectives/design_metrics.hpp; no run, so one constraint per problem or per distinct
// sample time, tuner/tuning_problem.hpp). Design metrics can be constrained, not minimised.

#include <string>
#include <vector>

#include <optional>

#include "core/controller.hpp"
#include "objectives/aggregate.hpp"
#include "objectives/design_metrics.hpp"
#include "objectives/metrics.hpp"

namespace smctune {

struct CostTerm {
  std::string metric;   ///< a run metric
  double weight = 1.0;  ///< > 0
};

enum class ConstraintSense { kAtMost, kAtLeast };  ///< "<=" and ">="

struct MetricConstraint {
  std::string metric;  ///< a run metric or a design metric
  ConstraintSense sense = ConstraintSense::kAtMost;
  double limit = 0.0;              ///< > 0
  bool relative_to_paper = false;  ///< limit is a multiple of the paper's value
  /// "METRIC@AGG<=...": the constraint's own aggregate over an ensemble group's samples (e.g.
  /// effort@quantile:0.9<=1x holds the p90 effort at the paper's p90 while the objective uses
  /// the tune's --aggregate). Empty: the group's aggregate. A plain scenario is a group of one,
  /// where every aggregate is the value itself. Run metrics only.
  std::optional<Aggregation> aggregate;
  std::string ToString()
      const;  ///< "u_max<=50", "effort@quantile:0.9<=1x", "observer_damping>=0.3"
  /// The design metric constrained, or nullptr for a run metric.
  const DesignMetricDef* design() const { return FindDesignMetric(metric); }
  /// g above for the value m against the limit L (> 0).
  double Violation(double m, double L) const;
};

/// One constraint evaluated: the metric's value, the limit L it is held to, g (<= 0: met).
struct ConstraintReading {
  double value = 0.0, limit = 0.0, g = 0.0;
};

struct CostSpec {
  std::vector<CostTerm> terms;
  std::vector<MetricConstraint> constraints;
  /// Names every metric, weight and limit in error.
  bool IsValid(std::string* error) const;
  double WeightSum() const;
  std::string ObjectiveString() const;  ///< "iae=1,ise=1"
};

/// "iae=1,ise=0.5" (a bare name means weight 1). Throws InputError naming the bad term.
std::vector<CostTerm> ParseObjective(const std::string& text);
/// "u_max<=50", "tv_u<=1.0x", "observer_damping>=0.3", "iae>=0.5x". Throws InputError naming
/// the bad constraint and the rule (operator, limit > 0, metric names: run and design metrics).
MetricConstraint ParseConstraint(const std::string& text);

/// J above; m and paper hold one Metrics per scenario, durations the windows' ends (for
/// arrival_time of runs that never settle).
double CompositeCost(const CostSpec& spec, const std::vector<Metrics>& m,
                     const std::vector<Metrics>& paper, const std::vector<double>& durations);
/// The limit L_s of a run-metric constraint on scenario s.
double ConstraintLimit(const MetricConstraint& c, const Metrics& paper, double duration);
/// A run-metric constraint on a scenario (or group): m, L and g.
ConstraintReading ReadConstraint(const MetricConstraint& c, const Metrics& m, const Metrics& paper,
                                 double duration);
/// A design-metric constraint for the candidate's gains at sample time ts, relative limits
/// against the paper's gains at the same ts. Throws InputError (RequireDesignMetric) if a gain
/// set does not use the metric's part.
ConstraintReading ReadDesignConstraint(const MetricConstraint& c, const ControllerConfig& candidate,
                                       const ControllerConfig& paper, double ts);

}  // namespace smctune
