#pragma once
// The gain-tuning problem as a Problem (tuner/problem.hpp): coordinates u in [0, 1]^n map to a
// gain set through a ParameterSpace; the cost is the composite cost of objectives/cost.hpp over
// the scenarios, normalised by the paper's gains (the space's base); the constraints are the
// metric constraints of objectives/cost.hpp (g <= 0), in the order of cost.constraints, each
//   on a run metric:     one per scenario group, labelled "<group>: <constraint>";
//   on a design metric:  (objectives/design_metrics.hpp; no run, a function of the gains and
//                        Ts) one per problem, labelled "design: <constraint>", or, for a metric
//                        that uses the sample time (*_wn_ts), one per distinct scenario sample
//                        time in order of first appearance, "design (Ts = <Ts> s): <constraint>".
// A design metric the structure does not use is refused at construction (InputError naming the
// metric and the structure). Before simulating, every candidate passes the a-priori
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

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "core/simulator.hpp"
#include "objectives/aggregate.hpp"
#include "objectives/checks.hpp"
#include "objectives/cost.hpp"
#include "objectives/evaluate.hpp"
#include "tuner/batch_evaluator.hpp"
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
  /// Threads of the default evaluator (below), >= 1.
  int scenario_threads = 1;
  double penalty_mu = 1e3;  ///< weight of constraint residuals in the least-squares form
  /// Empty: every scenario is its own group. Otherwise the groups cover the scenarios in order.
  std::vector<ScenarioGroup> groups;
  /// Where the simulations run: the work items of Evaluate / EvaluateBatch are (candidate c,
  /// scenario s) pairs, index c * S + s, run as one RunSerialised batch (so an MPI evaluator
  /// can spread them over ranks); EvaluateConfig's S runs use Run(). Both simulate on SIMD
  /// lanes when the evaluator's lanes() > 1. Null: a thread pool of scenario_threads. Results
  /// are bit-identical for every evaluator.
  std::shared_ptr<const BatchEvaluator> evaluator = nullptr;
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
  /// EvaluateBatch({u})[0].
  ProblemEvaluation Evaluate(const std::vector<double>& u) const override;
  /// Bit-identical to Evaluate on each point (and to EvaluateConfig(Decode(u)).eval):
  /// (1) decodes each candidate and runs the validity and stiffness checks serially (a failing
  /// candidate gets no work items); (2) runs the simulations of the survivors as items
  /// c * S + s of one evaluator batch (SerialRange); (3) combines each candidate's S runs into
  /// cost, constraints, extras and the failure label (the first failing scenario, in scenario
  /// order, of the first group that fails names it), as EvaluateConfig does.
  std::vector<ProblemEvaluation> EvaluateBatch(
      const std::vector<std::vector<double>>& us) const override;
  /// Steps (1) and (2) of EvaluateBatch: the candidates (decoded), each one's pre-check result
  /// (evals[k].ok false with its failure label when it gets no simulation) and its S runs
  /// (runs[k] empty then), through the setup's evaluator. Combine(configs[k], runs[k], &evals[k])
  /// is step (3).
  struct BatchRuns {
    std::vector<ControllerConfig> configs;
    std::vector<ProblemEvaluation> evals;
    std::vector<std::vector<Evaluation>> runs;
  };
  BatchRuns RunBatch(const std::vector<std::vector<double>>& us) const;
  /// Step (3): one candidate's runs (one per scenario) -> cost, constraints, extras, failure.
  void Combine(const ControllerConfig& c, const std::vector<Evaluation>& runs,
               ProblemEvaluation* pe) const;
  /// The work items of a batch: payload = the survivors' coordinates (dim() doubles each, IEEE
  /// bytes), item i = the run of candidate i / S on scenario i % S, as "R" + EncodeRun(...) or,
  /// if it threw, "E" + the message. A range of items is simulated by EvaluateRuns with the
  /// evaluator's lanes() (bit-identical for any lane count). Every process that builds the same
  /// problem holds the same function (an MPI server rank answers batches with it).
  BatchEvaluator::SerialRangeFn SerialRange() const;
  /// Only without aggregated groups: an aggregate (max, cvar, a mean with failures) has no
  /// least-squares form.
  bool has_residuals() const override { return !grouped_; }
  std::size_t num_residuals() const override { return num_residuals_; }
  bool Residuals(const std::vector<double>& u, std::vector<double>* r) const override;

  /// Evaluates an explicit gain set (the paper's, a replayed one) with all its runs.
  CandidateResult EvaluateConfig(const ControllerConfig& c) const;
  /// EvaluateConfig of each config, bit for bit, with the runs of all of them simulated together
  /// in the calling thread on `lanes` lanes (EvaluateRuns); throws what EvaluateConfig would.
  std::vector<CandidateResult> EvaluateConfigs(std::span<const ControllerConfig> cs,
                                               int lanes) const;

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
  /// Every constraint (value, limit, g) of gain set c whose group metrics (GroupMetrics of its
  /// runs) are mg, in the order of constraint_names(). A constraint with its own aggregate
  /// (METRIC@AGG) is aggregated from `runs` (the candidate's, one per scenario) over the
  /// samples that succeeded, against the paper's gains' runs under the same aggregate; without
  /// runs it reads mg (right for groups of one, the least-squares form).
  std::vector<ConstraintReading> ConstraintReadings(
      const ControllerConfig& c, const std::vector<Metrics>& mg,
      const std::vector<Evaluation>* runs = nullptr) const;
  /// Their g values: ProblemEvaluation::constraints.
  std::vector<double> ConstraintValuesFor(const ControllerConfig& c, const std::vector<Metrics>& mg,
                                          const std::vector<Evaluation>* runs = nullptr) const;

 private:
  void SetUpGroups();
  /// mg's group g with metric mc.metric re-aggregated over runs by mc's own aggregate.
  Metrics OwnAggregate(const MetricConstraint& mc, std::size_t g,
                       const std::vector<Evaluation>& runs, Metrics mg) const;
  /// Checks the constraints against the structure and the paper's values; fills slots_.
  void SetUpConstraints(const std::vector<Evaluation>& paper_runs);
  /// Throws InputError where the relative limit c on group g has no meaningful paper value.
  void CheckRelativeLimit(const MetricConstraint& c, std::size_t g, const std::string& where) const;
  const ScenarioGroup& GroupOf(std::size_t scenario) const;
  /// One run per scenario, through the evaluator's Run() (results independent of it).
  std::vector<Evaluation> RunAll(const ControllerConfig& c) const;
  /// Step (1): the failure label of a candidate that gets no simulation ("invalid",
  /// "step_size_check"), empty if it passes.
  std::string PreCheck(const ControllerConfig& c, StiffnessReport* stiffness) const;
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
  /// One entry per constraint value: cost.constraints[constraint] on group `group` (run metric)
  /// or at sample time `ts` (design metric).
  struct ConstraintSlot {
    std::size_t constraint = 0, group = 0;
    double ts = 0.0;
    std::string label;
    Metrics paper;  ///< run metrics: the paper's group metrics, under the constraint's aggregate
  };
  std::vector<ConstraintSlot> slots_;
};

}  // namespace smctune
