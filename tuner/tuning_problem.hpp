#pragma once
// The gain-tuning problem as a Problem (tuner/problem.hpp): coordinates u in [0, 1]^n map to a
// gain set through a ParameterSpace; the cost is the composite cost of objectives/cost.hpp over
// the scenarios, normalised by the paper's gains (the space's base); the constraints are the
// metric constraints, one per scenario. Before simulating, every candidate passes the a-priori
// stiffness check; a candidate that fails it, or whose simulation fails on any scenario
// (diverged, fell over, non-finite, b_hat floor, step size, saturated), is a typed failure
// (ok = false, failure = the outcome's name, "step_size_check" for the a-priori check).
//
// Least-squares form (for Ceres), per scenario s of S and per cost term i with weight w_i and
// paper value P_i, from the metric table (objectives/metric_residuals.hpp), a_i = w_i / (S P_i):
//   sum-type metrics: one residual per control instant, sqrt(a_i c_k) with c_k the metric's
//     per-sample contribution (objectives/metric_table.hpp);
//   u_max, arrival_time: one residual sqrt(a_i m_i);
//   constraints: one residual sqrt(mu) max(0, g_j) each.
// so that sum r^2 = J + mu sum max(0, g)^2 (the penalty form of the other back-ends).

#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "core/simulator.hpp"
#include "objectives/aggregate.hpp"
#include "objectives/checks.hpp"
#include "objectives/cost.hpp"
#include "objectives/evaluate.hpp"
#include "tuner/parameter_space.hpp"
#include "tuner/problem.hpp"

namespace smctune {

/// Scenarios whose metrics are aggregated before they enter the cost: the training samples of
/// an ensemble (robust tuning). A plain scenario is a group of one (mean of one value = itself).
///   cost      J = (1/G) sum_g sum_i w_i A_g(m_i) / A_g(m_i of the paper's gains)
///   limits    A_g(m) <= L (relative limits: L = factor * A_g of the paper's gains)
/// A sample the candidate fails on (any typed outcome) counts against max_failure_rate; within
/// it, the aggregate is over the samples that succeeded, otherwise the candidate fails. The
/// paper's gains are aggregated over the samples they succeed on.
struct ScenarioGroup {
  std::string name;
  std::size_t first = 0, count = 1;  ///< a range of TuningSetup::scenarios
  Aggregation aggregate;
  double max_failure_rate = 0.0;  ///< in [0, 1)
};

struct TuningSetup {
  ParameterSpace space;
  std::vector<Scenario> scenarios;
  SimOptions sim;  ///< numerical settings of every evaluation
  CostSpec cost;
  double stiffness_margin = 0.5;  ///< in (0, 1]
  int scenario_threads = 1;       ///< threads for the scenarios of one evaluation, >= 1
  double penalty_mu = 1e3;        ///< weight of constraint residuals in the least-squares form
  /// Empty: every scenario is its own group. Otherwise the groups cover the scenarios in order.
  std::vector<ScenarioGroup> groups;
};

/// Result of one candidate in the problem's own terms.
struct CandidateResult {
  ControllerConfig config;
  StiffnessReport stiffness;
  std::vector<Evaluation> runs;  ///< one per scenario (empty if the stiffness check failed)
  ProblemEvaluation eval;
};

class SimulationTuningProblem final : public Problem {
 public:
  /// Simulates the base (paper) gains on every scenario to normalise the cost; throws
  /// InputError if that fails or a normalising metric is zero.
  explicit SimulationTuningProblem(TuningSetup setup);

  std::size_t dim() const override { return setup_.space.dim(); }
  std::vector<double> lower_bounds() const override;
  std::vector<double> upper_bounds() const override;
  std::size_t num_constraints() const override;
  std::vector<std::string> extra_names() const override;
  ProblemEvaluation Evaluate(const std::vector<double>& u) const override;
  /// Only without aggregated groups: an aggregate (max, cvar, a mean with failures) has no
  /// least-squares form.
  bool has_residuals() const override { return !grouped_; }
  std::size_t num_residuals() const override { return num_residuals_; }
  bool Residuals(const std::vector<double>& u, std::vector<double>* r) const override;

  /// Evaluates an explicit gain set (the paper's, a replayed one) with all its runs.
  CandidateResult EvaluateConfig(const ControllerConfig& c) const;

  const TuningSetup& setup() const { return setup_; }
  const std::vector<Metrics>& paper_metrics() const { return paper_; }
  /// The paper's gains' aggregated metrics, one per group.
  const std::vector<Metrics>& paper_group_metrics() const { return paper_group_; }
  const std::vector<ScenarioGroup>& groups() const { return setup_.groups; }
  /// Window end of each group (the longest duration of its scenarios), for Metrics::Get.
  const std::vector<double>& group_durations() const { return group_durations_; }
  /// Metrics of each group aggregated over the runs that succeeded; `failed` counts the others
  /// per group. Runs are one per scenario.
  std::vector<Metrics> GroupMetrics(const std::vector<Evaluation>& runs,
                                    std::vector<long>* failed) const;
  double paper_cost() const { return paper_cost_; }
  /// Metric names the cost and the constraints use (for validity and sensitivity checks).
  std::vector<std::string> objective_metrics() const;
  /// Constraint labels, in the order of ProblemEvaluation::constraints.
  std::vector<std::string> constraint_names() const;

 private:
  void SetUpGroups();
  const ScenarioGroup& GroupOf(std::size_t scenario) const;
  /// One run per scenario, on scenario_threads (results independent of the thread count).
  std::vector<Evaluation> RunAll(const ControllerConfig& c) const;
  /// A-priori stiffness check over every scenario's step.
  StiffnessReport Stiffness(const ControllerConfig& c) const;

  TuningSetup setup_;
  std::vector<Metrics> paper_;
  std::vector<Metrics> paper_group_;
  std::vector<double> group_durations_;
  bool grouped_ = false;
  std::vector<double> durations_;
  double paper_cost_ = 0.0;
  std::size_t num_residuals_ = 0;
  std::vector<long> window_samples_;  ///< control instants inside each scenario's window
};

}  // namespace smctune
