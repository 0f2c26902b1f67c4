#pragma once
// One optimisation-problem interface for every back-end (NLopt, Ceres), in the spirit of
// pagmo's problem: a problem states its dimension and bounds, evaluates a cost and inequality
// constraints g(x) <= 0 at a point, and optionally the residuals of a least-squares form
// (cost = sum r_i^2). Evaluate() never throws: a point that cannot be evaluated (a simulation
// that diverged, fell over, ...) comes back with ok = false and a failure label, and back-ends
// treat it as infeasible rather than seeing an arbitrary huge number.
//
// Back-ends work on the problem's own coordinates; the simulation tuning problem uses the unit
// cube [0, 1]^n (tuner/parameter_space.hpp maps it to gains, with linear or log scales).

#include <atomic>
#include <cstddef>
#include <string>
#include <vector>

#include "core/enum_names.hpp"

namespace smctune {

/// The one tolerance of g(x) <= 0 everywhere (stages, best-so-far, reports): a constraint
/// counts as met when g <= 1e-6 (g is dimensionless, m / L - 1).
inline constexpr double kConstraintTol = 1e-6;

struct ProblemEvaluation {
  bool ok = false;                  ///< false: cost/constraints are meaningless, see failure
  std::string failure;              ///< typed failure label when !ok ("diverged", "stiff", ...)
  double cost = 0.0;                ///< to be minimised
  std::vector<double> constraints;  ///< g_i(x) <= 0 is feasible; size num_constraints()
  std::vector<double> extras;  ///< problem-defined values for the history (Problem::extra_names)
  bool Feasible(double tol = 0.0) const {
    if (!ok) return false;
    for (double g : constraints)
      if (!(g <= tol)) return false;
    return true;
  }
};

class Problem {
 public:
  virtual ~Problem() = default;
  virtual std::size_t dim() const = 0;
  virtual std::vector<double> lower_bounds() const = 0;
  virtual std::vector<double> upper_bounds() const = 0;
  virtual std::size_t num_constraints() const { return 0; }
  /// Names of ProblemEvaluation::extras (e.g. metrics per scenario), for history files.
  virtual std::vector<std::string> extra_names() const { return {}; }
  /// Cost and constraints at x (size dim()). Must be thread-safe and must not throw.
  virtual ProblemEvaluation Evaluate(const std::vector<double>& x) const = 0;
  /// Least-squares form: residuals r with sum r_i^2 == cost at feasible points, and constraint
  /// violations folded in as penalty residuals. Returns false if x cannot be evaluated.
  virtual bool has_residuals() const { return false; }
  virtual std::size_t num_residuals() const { return 0; }
  virtual bool Residuals(const std::vector<double>& x, std::vector<double>* r) const {
    (void)x;
    (void)r;
    return false;
  }
};

/// One evaluation as seen by a back-end (for history and best-so-far tracking).
struct EvaluationRecord {
  long index = 0;  ///< 0-based evaluation count within the stage run
  std::vector<double> x;
  ProblemEvaluation eval;
};

/// Observer of every evaluation a back-end makes; also the place to stop a run early.
class EvaluationListener {
 public:
  virtual ~EvaluationListener() = default;
  /// Called after each evaluation, on the thread that runs the back-end.
  virtual void OnEvaluation(const EvaluationRecord& rec) = 0;
  /// Back-ends poll this and stop cleanly (keeping the best point so far) when it is true.
  virtual bool ShouldStop() const { return false; }
};

enum class StageTermination {
  kConverged,   ///< the algorithm's own tolerance was met
  kBudget,      ///< evaluation budget or wall time exhausted
  kStopped,     ///< stopped by the listener (Ctrl-C)
  kNoFeasible,  ///< no feasible point was found
  kFailure,     ///< the back-end reported an error (message says which)
};
inline constexpr EnumName<StageTermination> kStageTerminationNames[] = {
    {StageTermination::kConverged, "converged"},
    {StageTermination::kBudget, "budget"},
    {StageTermination::kStopped, "stopped"},
    {StageTermination::kNoFeasible, "no-feasible"},
    {StageTermination::kFailure, "failure"}};
constexpr EnumTable<StageTermination> EnumNames(StageTermination) { return kStageTerminationNames; }

struct StageOptions {
  /// NLopt name (GN_..., LN_..., "MLSL:<LN_...>", "AUGLAG:<LN_...>") or "ceres"; see
  /// KnownAlgorithms() and tuner/backend_nlopt.cpp for how each one treats constraints.
  std::string algorithm = "LN_BOBYQA";
  long max_evaluations = 1000;             ///< > 0
  double max_seconds = 0.0;                ///< wall time limit, 0: none
  unsigned long long seed = 1;             ///< for stochastic algorithms
  double xtol_rel = 1e-6;                  ///< relative tolerance on x, >= 0
  double ftol_rel = 1e-8;                  ///< relative tolerance on the cost, >= 0
  double constraint_tol = kConstraintTol;  ///< tolerance of g(x) <= 0
  /// Penalty weight for back-ends that cannot take constraints: cost + mu * sum max(0, g)^2.
  double penalty_mu = 1e3;
  /// Value passed to a back-end for a point that could not be evaluated (ok == false) when the
  /// back-end needs a number; the failure itself is recorded, never selected as a best point.
  double failure_value = 1e6;
  bool IsValid(std::string* error) const;
};

struct StageResult {
  StageTermination termination = StageTermination::kFailure;
  std::string message;
  /// Best feasible point: lowest cost with every g_i <= constraint_tol, ties keep the earlier
  /// one; empty if none (then termination is kNoFeasible, unless kStopped or kFailure).
  std::vector<double> best_x;
  ProblemEvaluation best;  ///< its evaluation
  long evaluations = 0;
  double seconds = 0.0;
};

/// Names accepted by RunStage; the error for an unknown name lists them.
const std::vector<std::string>& KnownAlgorithms();

/// Runs one optimisation stage from x0 (inside the bounds). Never throws for problem failures;
/// throws InputError for an unknown algorithm or invalid options.
StageResult RunStage(const Problem& problem, const StageOptions& options,
                     const std::vector<double>& x0, EvaluationListener* listener = nullptr);

}  // namespace smctune
