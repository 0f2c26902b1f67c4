#pragma once
// Internal to the tuner library: the back-end adapters behind RunStage() and the
// bookkeeping they share (evaluation counting, listener notification, best-point tracking).
// Not part of the public interface; code against tuner/problem.hpp.

#include <chrono>
#include <string>
#include <vector>

#include "tuner/problem.hpp"

namespace smctune::backends {

/// Counts, reports and judges the evaluations of one stage run. Single-threaded: it lives on
/// the thread that runs the back-end, which is also the thread the listener is called from
/// (the points of a batch may be computed on other threads inside Problem::EvaluateBatch; the
/// tracker sees only the results, on its own thread). NLopt and Ceres ask for one point at a
/// time and use Evaluate; population back-ends (pagmo) use the batch forms.
class StageTracker {
 public:
  StageTracker(const Problem& problem, const StageOptions& options, EvaluationListener* listener);

  /// Evaluates the problem at x (which must be inside the bounds), counts it, reports it to the
  /// listener and updates the best point. Never throws: an exception from Problem::Evaluate
  /// becomes a failure "exception: <what>"; a non-finite cost or a wrong number of constraints
  /// becomes a failure too (back-ends must never see NaN). The returned reference stays valid
  /// until the next call.
  const ProblemEvaluation& Evaluate(const std::vector<double>& x);

  /// Batch form: Problem::EvaluateBatch on xs (sanitised as Evaluate does; an exception or a
  /// wrong result count makes every point a failure), then each point is counted, reported to
  /// the listener and judged for the best IN INDEX ORDER, so the history (indices, listener
  /// calls, best point, ties) is identical to calling Evaluate on xs[0], xs[1], ... The caller
  /// checks BudgetAllows(xs.size()) first. A stop the listener requests inside the batch takes
  /// effect after it (every point of the batch is already computed).
  std::vector<ProblemEvaluation> EvaluateBatch(const std::vector<std::vector<double>>& xs);

  /// Problem::EvaluateBatch, sanitised, WITHOUT counting or reporting (for back-ends that
  /// compute a generation ahead and Record() each point when the algorithm asks for it).
  std::vector<ProblemEvaluation> ComputeBatch(const std::vector<std::vector<double>>& xs) const;

  /// Counts, reports and judges an evaluation computed elsewhere (ComputeBatch); e is
  /// sanitised again (idempotent). Same reference rule as Evaluate.
  const ProblemEvaluation& Record(const std::vector<double>& x, ProblemEvaluation e);

  /// Counts one evaluation of the least-squares form (Ceres residuals, finite-difference
  /// perturbations included). It uses up the budget and a record index; a successful one is not
  /// shown to the listener (it has no cost/constraint evaluation), a failed one is, as a record
  /// with ok == false and the given failure label.
  void CountResidualEvaluation(const std::vector<double>& x, bool ok, const std::string& failure);

  long evaluations() const { return evaluations_; }
  /// True if n more evaluations fit into options.max_evaluations.
  bool BudgetAllows(long n = 1) const { return evaluations_ + n <= max_evaluations_; }
  /// Polls listener->ShouldStop() (and latches a listener exception as a stop).
  bool PollStop();
  bool stop_requested() const { return stop_requested_; }
  /// Non-empty if the listener threw; the stage then ends as kFailure with this message.
  const std::string& listener_error() const { return listener_error_; }

  bool has_best() const { return has_best_; }
  /// The stage's result: best_x, best and evaluations (best_x empty without a best), the
  /// termination (kNoFeasible when nothing feasible was seen, unless the stage failed or was
  /// stopped; the message then says so), and the wall time since t0.
  StageResult Finish(StageTermination term, std::string message,
                     std::chrono::steady_clock::time_point t0) const;

 private:
  /// Shows record_ to the listener; a listener exception is latched, never propagated.
  void Notify();
  /// Turns a non-finite cost, a wrong constraint count or a NaN constraint into a failure.
  void Sanitize(ProblemEvaluation* e) const;

  const Problem& problem_;
  EvaluationListener* listener_;
  double constraint_tol_;
  long max_evaluations_;
  std::size_t num_constraints_;
  long evaluations_ = 0;
  bool stop_requested_ = false;
  std::string listener_error_;
  EvaluationRecord record_;  // reused to avoid an allocation per evaluation
  bool has_best_ = false;
  std::vector<double> best_x_;
  ProblemEvaluation best_;
};

/// Checked, clamped starting point: x0 must have dim() finite entries; it is clamped into the
/// bounds. Throws InputError otherwise, or if the bounds are inconsistent.
std::vector<double> PrepareStart(const Problem& problem, const std::vector<double>& x0);

/// The penalty form used by every back-end that cannot take constraints natively:
///     value = cost + penalty_mu * sum_i max(0, g_i)^2,   failure_value if !e.ok.
double PenaltyValue(const ProblemEvaluation& e, const StageOptions& options);

/// NLopt names accepted by RunNloptStage (plain and composite "MLSL:<local>", "AUGLAG:<local>").
const std::vector<std::string>& NloptAlgorithmNames();

/// NLopt adapter; options.algorithm must be one of NloptAlgorithmNames() and options valid.
StageResult RunNloptStage(const Problem& problem, const StageOptions& options,
                          const std::vector<double>& x0, EvaluationListener* listener);

/// pagmo names accepted by RunPagmoStage ("pagmo:cmaes", ...).
const std::vector<std::string>& PagmoAlgorithmNames();

/// pagmo2 adapter (population algorithms, batch fitness through Problem::EvaluateBatch);
/// options.algorithm must be one of PagmoAlgorithmNames() and options valid.
StageResult RunPagmoStage(const Problem& problem, const StageOptions& options,
                          const std::vector<double>& x0, EvaluationListener* listener);

/// Ceres adapter (Levenberg-Marquardt on the problem's residuals, bounded, own finite
/// differences). Throws InputError if the problem has no least-squares form.
StageResult RunCeresStage(const Problem& problem, const StageOptions& options,
                          const std::vector<double>& x0, EvaluationListener* listener);

}  // namespace smctune::backends
