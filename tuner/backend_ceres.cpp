// Ceres adapter behind RunStage() ("ceres"): bounded Levenberg-Marquardt on the problem's
// least-squares form (Problem::Residuals), with a Jacobian from our own one-sided finite
// differences that never leave the box.
//
// Evaluations and budget: every call of Problem::Residuals counts as one evaluation (a
// Jacobian costs 1 + dim of them). Residual evaluations use up the budget and the record
// indices; successful ones are not shown to the listener (they carry no cost/constraint
// evaluation), failed ones are (ok == false, failure "Residuals() returned false" or
// "exception: <what>").
// At every Ceres iteration the current point is evaluated with Problem::Evaluate (one more
// evaluation; skipped when the point equals the last one so evaluated, i.e. after a rejected
// step); those evaluations are reported to the listener and are the only ones that can become
// the best point, judged by cost and constraints exactly as for NLopt. So for this back-end
// the listener's record indices have gaps. The residual function refuses (returns false, which
// Ceres treats as an unsuccessful step) once the next evaluation would exceed
// max_evaluations or the listener asks to stop, and the iteration callback then ends the solve
// with SOLVER_TERMINATE_SUCCESSFULLY; evaluations never exceed max_evaluations.
//
// Bounds: Ceres projects every trial point onto the box set with SetParameterLower/UpperBound;
// the residual function clamps once more so that rounding can never produce an outside point.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <ceres/ceres.h>
#include <glog/logging.h>

#include "core/math.hpp"
#include "tuner/backends.hpp"

namespace smctune::backends {
namespace {

/// Finite-difference step relative to max(1, |x_i|): h_i = kFdRelativeStep * max(1, |x_i|).
/// Forward differences (error O(h)) are plenty for Levenberg-Marquardt; 1e-4 keeps the step
/// well above the noise of a simulated cost (relative ~1e-10) while staying local.
constexpr double kFdRelativeStep = 1e-4;

struct CeresState {
  const Problem* problem = nullptr;
  StageTracker* tracker = nullptr;
  std::vector<double> lower, upper;
  std::size_t num_residuals = 0;
  bool budget_hit = false;
  std::string residual_error;  ///< last exception text from Problem::Residuals, if any
};

/// Calls Problem::Residuals at x (counted; a failure is reported to the listener).
bool EvalResiduals(CeresState* s, const std::vector<double>& x, std::vector<double>* r) {
  std::string failure;
  try {
    r->assign(s->num_residuals, 0.0);
    if (!s->problem->Residuals(x, r)) failure = "Residuals() returned false";
  } catch (const std::exception& ex) {
    failure = std::string("exception: ") + ex.what();
  } catch (...) {
    failure = "exception: (not a std::exception)";
  }
  if (failure.empty() && r->size() != s->num_residuals)
    failure = "returned " + std::to_string(r->size()) + " residuals, expected " +
              std::to_string(s->num_residuals);
  if (failure.empty()) {
    for (double v : *r) {
      if (!std::isfinite(v)) {
        failure = "non-finite residual";
        break;
      }
    }
  }
  s->tracker->CountResidualEvaluation(x, failure.empty(), failure);
  if (!failure.empty()) s->residual_error = failure;
  return failure.empty();
}

class BoxFdCostFunction : public ceres::CostFunction {
 public:
  explicit BoxFdCostFunction(CeresState* state) : s_(state) {
    set_num_residuals(static_cast<int>(state->num_residuals));
    mutable_parameter_block_sizes()->push_back(static_cast<int32_t>(state->lower.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const std::size_t n = s_->lower.size();
    const std::size_t m = s_->num_residuals;
    const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    const long needed = 1 + (want_jacobian ? static_cast<long>(n) : 0);
    if (s_->tracker->PollStop()) return false;
    if (!s_->tracker->BudgetAllows(needed)) {
      s_->budget_hit = true;
      return false;
    }
    std::vector<double> x(parameters[0], parameters[0] + n);
    for (std::size_t i = 0; i < n; ++i) x[i] = std::clamp(x[i], s_->lower[i], s_->upper[i]);
    std::vector<double> r0;
    if (!EvalResiduals(s_, x, &r0)) return false;
    std::copy(r0.begin(), r0.end(), residuals);
    if (!want_jacobian) return true;

    double* J = jacobians[0];  // row-major m x n
    std::vector<double> xp = x, rp;
    for (std::size_t j = 0; j < n; ++j) {
      const double h = kFdRelativeStep * std::max(1.0, std::abs(x[j]));
      const double room_up = s_->upper[j] - x[j];
      const double room_down = x[j] - s_->lower[j];
      double step;  // signed
      if (h <= room_up) {
        step = h;
      } else if (h <= room_down) {
        step = -h;
      } else {
        // Both sides leave the box: the larger feasible one-sided step.
        step = room_up >= room_down ? room_up : -room_down;
      }
      xp[j] = x[j] + step;
      // x + step can round past the bound; it must not.
      xp[j] = std::clamp(xp[j], s_->lower[j], s_->upper[j]);
      const double actual = xp[j] - x[j];
      if (actual == 0.0) {
        // Degenerate box in this coordinate: no direction to differentiate along.
        for (std::size_t i = 0; i < m; ++i) J[i * n + j] = 0.0;
        xp[j] = x[j];
        continue;
      }
      if (!EvalResiduals(s_, xp, &rp)) return false;
      for (std::size_t i = 0; i < m; ++i) J[i * n + j] = (rp[i] - r0[i]) / actual;
      xp[j] = x[j];
    }
    return true;
  }

 private:
  CeresState* s_;
};

class StageCallback : public ceres::IterationCallback {
 public:
  StageCallback(CeresState* s, const std::vector<double>* x) : s_(s), x_(x) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    EvaluateCurrent();
    if (s_->tracker->PollStop()) return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    if (!s_->tracker->BudgetAllows(1)) {
      s_->budget_hit = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }

  /// Problem::Evaluate at the current state, unless it was the last point so evaluated.
  void EvaluateCurrent() {
    if (have_last_ && last_ == *x_) return;
    if (!s_->tracker->BudgetAllows(1) || s_->tracker->stop_requested()) return;
    last_ = *x_;
    for (std::size_t i = 0; i < last_.size(); ++i)
      last_[i] = std::clamp(last_[i], s_->lower[i], s_->upper[i]);
    have_last_ = true;
    s_->tracker->Evaluate(last_);
    last_ = *x_;
  }

 private:
  CeresState* s_;
  const std::vector<double>* x_;
  bool have_last_ = false;
  std::vector<double> last_;
};

}  // namespace

namespace {

/// Ceres logs through glog even with logging_type = SILENT (e.g. "Terminating: Residual and
/// Jacobian evaluation failed." at ERROR level when a residual evaluation is refused). Those
/// cases are handled here and reported in StageResult::message, so glog output below FATAL is
/// switched off once per process (glog is used by nothing else in smctune). Done through
/// std::call_once so that concurrent stages never race on the flag.
void SilenceGlog() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (FLAGS_minloglevel < google::GLOG_FATAL) FLAGS_minloglevel = google::GLOG_FATAL;
  });
}

/// Coordinates sitting on a bound with the gradient of 0.5 |r|^2 pointing out of the box:
/// the active set at a KKT point.
std::vector<int> OutwardActiveSet(const std::vector<double>& x, const std::vector<double>& grad,
                                  const CeresState& s) {
  std::vector<int> active;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if ((x[i] <= s.lower[i] && grad[i] > 0.0) || (x[i] >= s.upper[i] && grad[i] < 0.0))
      active.push_back(static_cast<int>(i));
  }
  return active;
}

/// One bounded Levenberg-Marquardt solve from x with the coordinates in `fixed` held constant;
/// the final state is judged too, since a callback need not have seen it (e.g. convergence
/// detected inside an iteration).
void SolveOnce(CeresState* state, const StageOptions& options, const std::vector<int>& fixed,
               std::chrono::steady_clock::time_point t0, StageCallback* callback,
               std::vector<double>* x, ceres::Solver::Summary* summary) {
  const std::size_t n = x->size();
  ceres::Problem::Options popts;
  ceres::Problem cp(popts);
  cp.AddResidualBlock(new BoxFdCostFunction(state), nullptr, x->data());  // owned by cp
  for (std::size_t i = 0; i < n; ++i) {
    const int idx = static_cast<int>(i);
    if (std::isfinite(state->lower[i])) cp.SetParameterLowerBound(x->data(), idx, state->lower[i]);
    if (std::isfinite(state->upper[i])) cp.SetParameterUpperBound(x->data(), idx, state->upper[i]);
  }
  if (!fixed.empty()) cp.SetManifold(x->data(), new ceres::SubsetManifold(int(n), fixed));

  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.num_threads = 1;
  so.minimizer_progress_to_stdout = false;
  so.logging_type = ceres::SILENT;
  so.max_num_iterations = static_cast<int>(std::min<long>(options.max_evaluations, 1000000L));
  if (options.max_seconds > 0.0) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    so.max_solver_time_in_seconds = std::max(1e-3, options.max_seconds - elapsed);
  }
  so.function_tolerance = options.ftol_rel;
  so.parameter_tolerance = options.xtol_rel;
  so.update_state_every_iteration = true;  // x holds the current point in the callback
  so.callbacks.push_back(callback);

  *summary = ceres::Solver::Summary{};
  ceres::Solve(so, &cp, summary);
  callback->EvaluateCurrent();
}

/// After a converged solve: the coordinates to hold on their bound in the next round, or
/// nothing when the active set is final (no coordinate on a bound, no budget or a failure for
/// the gradient, or a KKT point).
std::optional<std::vector<int>> NextFixedSet(const CeresState& state, const StageTracker& tracker,
                                             const BoxFdCostFunction& gradient_fd,
                                             const std::vector<double>& x,
                                             const std::vector<int>& fixed) {
  const std::size_t n = x.size();
  bool on_bound = !fixed.empty();
  for (std::size_t i = 0; i < n; ++i)
    on_bound = on_bound || x[i] <= state.lower[i] || x[i] >= state.upper[i];
  if (!on_bound) return std::nullopt;
  if (!tracker.BudgetAllows(1 + static_cast<long>(n))) return std::nullopt;
  std::vector<double> r(state.num_residuals), jac(state.num_residuals * n);
  const double* params[] = {x.data()};
  double* jacs[] = {jac.data()};
  if (!gradient_fd.Evaluate(params, r.data(), jacs)) return std::nullopt;
  std::vector<double> grad(n, 0.0);
  for (std::size_t i = 0; i < state.num_residuals; ++i)
    for (std::size_t j = 0; j < n; ++j) grad[j] += jac[i * n + j] * r[i];
  std::vector<int> active = OutwardActiveSet(x, grad, state);
  if (active == fixed || active.size() == n) return std::nullopt;  // nothing to free or to fix
  return active;
}

/// The stage's termination and its message, from the listener, the budget and the last solve.
StageTermination CeresTermination(const StageTracker& tracker, const CeresState& state,
                                  const StageOptions& options,
                                  const ceres::Solver::Summary& summary, int rounds,
                                  std::string* message) {
  if (!tracker.listener_error().empty()) {
    *message = "ceres: " + tracker.listener_error();
    return StageTermination::kFailure;
  }
  if (tracker.stop_requested()) {
    *message = "ceres: stopped by the listener";
    return StageTermination::kStopped;
  }
  if (state.budget_hit) {
    *message = "ceres: evaluation budget of " + std::to_string(options.max_evaluations) +
               " exhausted (" + summary.message + ")";
    return StageTermination::kBudget;
  }
  StageTermination term = StageTermination::kFailure;
  switch (summary.termination_type) {
    case ceres::CONVERGENCE:
      term = StageTermination::kConverged;
      break;
    case ceres::NO_CONVERGENCE:  // iteration or time limit
    case ceres::USER_SUCCESS:
      term = StageTermination::kBudget;
      break;
    default:  // FAILURE, USER_FAILURE
      term = StageTermination::kFailure;
      break;
  }
  *message = "ceres: " + summary.message;
  if (rounds > 1) *message += " (" + std::to_string(rounds) + " active-set rounds)";
  if (term == StageTermination::kFailure && !state.residual_error.empty())
    *message += " (" + state.residual_error + ")";
  return term;
}

}  // namespace

// Active-set refinement. Ceres handles bounds by projecting each trial point onto the box. With
// coupled coordinates, the projected Levenberg-Marquardt step can vanish at a point that is not
// a KKT point (the full step pushes a bounded coordinate outward, and the step of the free
// coordinates that goes with it is zero), and Ceres then stops on its parameter tolerance
// there. So after a solve that ends with some coordinate on a bound, the gradient is computed
// (1 + dim counted evaluations); coordinates on a bound whose gradient points outward are held
// constant (SubsetManifold) and the others are solved again, until the active set no longer
// changes (at most 2 dim + 1 rounds).
StageResult RunCeresStage(const Problem& problem, const StageOptions& options,
                          const std::vector<double>& x0, EvaluationListener* listener) {
  if (!problem.has_residuals())
    throw InputError("algorithm ceres needs a problem with a least-squares form");
  std::vector<double> x = PrepareStart(problem, x0);
  if (problem.num_residuals() == 0)
    throw InputError("algorithm ceres: num_residuals = 0 violates num_residuals > 0");
  SilenceGlog();
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = x.size();

  StageTracker tracker(problem, options, listener);
  CeresState state;
  state.problem = &problem;
  state.tracker = &tracker;
  state.lower = problem.lower_bounds();
  state.upper = problem.upper_bounds();
  state.num_residuals = problem.num_residuals();

  StageTermination term = StageTermination::kFailure;
  std::string message;
  StageCallback callback(&state, &x);
  try {
    BoxFdCostFunction gradient_fd(&state);  // for the active-set check
    std::vector<int> fixed;                 // coordinates held on their bound
    ceres::Solver::Summary summary;
    int rounds = 0;
    for (;;) {
      ++rounds;
      SolveOnce(&state, options, fixed, t0, &callback, &x, &summary);
      if (summary.termination_type != ceres::CONVERGENCE || tracker.stop_requested() ||
          state.budget_hit || rounds > static_cast<int>(2 * n))
        break;
      std::optional<std::vector<int>> next = NextFixedSet(state, tracker, gradient_fd, x, fixed);
      if (!next) break;
      fixed = std::move(*next);
    }
    term = CeresTermination(tracker, state, options, summary, rounds, &message);
  } catch (const std::exception& ex) {
    term = StageTermination::kFailure;
    message = std::string("ceres: ") + ex.what();
  }

  return tracker.Finish(term, message, t0);
}

}  // namespace smctune::backends
