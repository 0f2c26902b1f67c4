#pragma once
// Composite tuning cost over one or several scenarios (dimensionless):
//
//   J(theta) = (1/S) sum_s sum_i w_i m_i(theta, s) / m_i(paper, s)
//
// Each metric is normalised by its value for the paper's gains on the same scenario, so the
// weights are dimensionless and J(paper) = sum_i w_i. Constraints on metrics, one per scenario:
//
//   m(theta, s) <= L_s,   L_s = limit            (absolute, e.g. "u_max<=50")
//                         L_s = limit * m(paper, s)  (relative, e.g. "tv_u<=1.0x")
//
// enter the optimiser as g = m / L_s - 1 <= 0 (dimensionless).

#include <string>
#include <vector>

#include "objectives/metrics.hpp"

namespace smctune {

struct CostTerm {
  std::string metric;
  double weight = 1.0;  ///< > 0
};

struct MetricConstraint {
  std::string metric;
  double limit = 0.0;              ///< > 0
  bool relative_to_paper = false;  ///< limit is a multiple of the paper's value
  std::string ToString() const;    ///< "u_max<=50" or "tv_u<=1x"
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
/// "u_max<=50" or "tv_u<=1.0x". Throws InputError naming the bad constraint.
MetricConstraint ParseConstraint(const std::string& text);

/// J above; m and paper hold one Metrics per scenario, durations the windows' ends (for
/// arrival_time of runs that never settle).
double CompositeCost(const CostSpec& spec, const std::vector<Metrics>& m,
                     const std::vector<Metrics>& paper, const std::vector<double>& durations);
/// g values, ordered constraint-major: g[c * S + s].
std::vector<double> ConstraintValues(const CostSpec& spec, const std::vector<Metrics>& m,
                                     const std::vector<Metrics>& paper,
                                     const std::vector<double>& durations);
/// The limit L_s of a constraint on scenario s.
double ConstraintLimit(const MetricConstraint& c, const Metrics& paper, double duration);

}  // namespace smctune
