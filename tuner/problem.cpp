// RunStage dispatch, option validation and the bookkeeping shared by the back-end adapters
// (tuner/backends.hpp). The adapters themselves are in backend_nlopt.cpp and backend_ceres.cpp.

#include "tuner/problem.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>
#include <vector>

#include "core/math.hpp"
#include "tuner/backends.hpp"

namespace smctune {

namespace {

std::string UnknownAlgorithmMessage(const std::string& name) {
  std::string msg = "algorithm \"" + name + "\" is not one of: ";
  const auto& known = KnownAlgorithms();
  for (std::size_t i = 0; i < known.size(); ++i) {
    if (i > 0) msg += ", ";
    msg += known[i];
  }
  return msg;
}

bool IsKnownAlgorithm(const std::string& name) {
  const auto& known = KnownAlgorithms();
  return std::find(known.begin(), known.end(), name) != known.end();
}

}  // namespace

bool StageOptions::IsValid(std::string* error) const {
  if (!IsKnownAlgorithm(algorithm)) {
    if (error) *error = UnknownAlgorithmMessage(algorithm);
    return false;
  }
  if (!(max_evaluations > 0)) {
    // Integer field: formatted exactly rather than through FormatValue's shortest double form.
    if (error)
      *error =
          "max_evaluations = " + std::to_string(max_evaluations) + " violates max_evaluations > 0";
    return false;
  }
  return CheckNonNegative(error, "max_seconds", max_seconds) &&
         CheckNonNegative(error, "xtol_rel", xtol_rel) &&
         CheckNonNegative(error, "ftol_rel", ftol_rel) &&
         CheckNonNegative(error, "constraint_tol", constraint_tol) &&
         CheckPositive(error, "penalty_mu", penalty_mu) &&
         // Positive so that a failed point is infeasible when reported as a constraint value.
         CheckPositive(error, "failure_value", failure_value);
}

const std::vector<std::string>& KnownAlgorithms() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v = backends::NloptAlgorithmNames();
    v.push_back("ceres");
    return v;
  }();
  return names;
}

StageResult RunStage(const Problem& problem, const StageOptions& options,
                     const std::vector<double>& x0, EvaluationListener* listener) {
  if (!IsKnownAlgorithm(options.algorithm))
    throw InputError(UnknownAlgorithmMessage(options.algorithm));
  std::string error;
  if (!options.IsValid(&error)) throw InputError("stage options: " + error);
  if (options.algorithm == "ceres") return backends::RunCeresStage(problem, options, x0, listener);
  return backends::RunNloptStage(problem, options, x0, listener);
}

namespace backends {

StageTracker::StageTracker(const Problem& problem, const StageOptions& options,
                           EvaluationListener* listener)
    : problem_(problem),
      listener_(listener),
      constraint_tol_(options.constraint_tol),
      max_evaluations_(options.max_evaluations),
      num_constraints_(problem.num_constraints()) {}

const ProblemEvaluation& StageTracker::Evaluate(const std::vector<double>& x) {
  record_.index = evaluations_++;
  record_.x = x;
  ProblemEvaluation& e = record_.eval;
  try {
    e = problem_.Evaluate(x);
  } catch (const std::exception& ex) {
    e = ProblemEvaluation{};
    e.failure = std::string("exception: ") + ex.what();
  } catch (...) {
    e = ProblemEvaluation{};
    e.failure = "exception: (not a std::exception)";
  }
  if (e.ok && !std::isfinite(e.cost)) {
    e.ok = false;
    e.failure = "non-finite cost " + FormatValue(e.cost);
  } else if (e.ok && e.constraints.size() != num_constraints_) {
    e.ok = false;
    e.failure = "returned " + std::to_string(e.constraints.size()) + " constraints, expected " +
                std::to_string(num_constraints_);
  } else if (e.ok) {
    for (double g : e.constraints) {
      if (std::isnan(g)) {
        e.ok = false;
        e.failure = "NaN constraint value";
        break;
      }
    }
  }
  // Strictly lower cost replaces the best: ties keep the earlier point.
  if (e.Feasible(constraint_tol_) && (!has_best_ || e.cost < best_.cost)) {
    has_best_ = true;
    best_x_ = x;
    best_ = e;
  }
  Notify();
  return e;
}

void StageTracker::Notify() {
  if (!listener_ || !listener_error_.empty()) return;
  try {
    listener_->OnEvaluation(record_);
  } catch (const std::exception& ex) {
    listener_error_ = std::string("listener threw: ") + ex.what();
  } catch (...) {
    listener_error_ = "listener threw";
  }
}

void StageTracker::CountResidualEvaluation(const std::vector<double>& x, bool ok,
                                           const std::string& failure) {
  const long index = evaluations_++;
  if (ok || !listener_ || !listener_error_.empty()) return;
  record_.index = index;
  record_.x = x;
  record_.eval = ProblemEvaluation{};
  record_.eval.failure = failure;
  Notify();
}

bool StageTracker::PollStop() {
  if (stop_requested_) return true;
  if (!listener_error_.empty()) {
    stop_requested_ = true;
    return true;
  }
  if (listener_) {
    try {
      stop_requested_ = listener_->ShouldStop();
    } catch (const std::exception& ex) {
      listener_error_ = std::string("listener threw: ") + ex.what();
      stop_requested_ = true;
    } catch (...) {
      listener_error_ = "listener threw";
      stop_requested_ = true;
    }
  }
  return stop_requested_;
}

StageResult StageTracker::Finish(StageTermination term, std::string message,
                                 std::chrono::steady_clock::time_point t0) const {
  StageResult result;
  result.evaluations = evaluations_;
  if (has_best_) {
    result.best_x = best_x_;
    result.best = best_;
  } else if (term != StageTermination::kFailure && term != StageTermination::kStopped) {
    message += "; no feasible point among " + std::to_string(evaluations_) + " evaluations";
    term = StageTermination::kNoFeasible;
  }
  result.termination = term;
  result.message = std::move(message);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

std::vector<double> PrepareStart(const Problem& problem, const std::vector<double>& x0) {
  const std::size_t n = problem.dim();
  if (n == 0) throw InputError("problem dimension = 0 violates dimension > 0");
  const std::vector<double> lo = problem.lower_bounds();
  const std::vector<double> hi = problem.upper_bounds();
  if (lo.size() != n || hi.size() != n)
    throw InputError("problem bounds have " + std::to_string(lo.size()) + " / " +
                     std::to_string(hi.size()) + " entries, expected dimension " +
                     std::to_string(n));
  if (x0.size() != n)
    throw InputError("x0 has " + std::to_string(x0.size()) + " entries, expected dimension " +
                     std::to_string(n));
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::string idx = "[";  // built piecewise: "[" + std::string&& trips GCC 12's -Wrestrict
    idx += std::to_string(i);
    idx += ']';
    if (std::isnan(lo[i]) || std::isnan(hi[i]) || !(lo[i] <= hi[i]))
      throw InputError("lower_bounds" + idx + " = " + FormatValue(lo[i]) +
                       " violates <= " + "upper_bounds" + idx + " = " + FormatValue(hi[i]));
    if (!std::isfinite(x0[i])) {
      std::string err;
      Fail(&err, "x0" + idx, x0[i], "must be finite");
      throw InputError(err);
    }
    x[i] = std::clamp(x0[i], lo[i], hi[i]);
  }
  return x;
}

}  // namespace backends
}  // namespace smctune
