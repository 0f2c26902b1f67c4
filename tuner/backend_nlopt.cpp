// NLopt adapter behind RunStage().
//
// Algorithms (all derivative-free; NLopt never asks for a gradient):
//   GN_DIRECT_L, GN_CRS2_LM, GN_ISRES, GN_ESCH            global, need finite bounds
//   LN_BOBYQA, LN_COBYLA, LN_SBPLX, LN_NELDERMEAD          local
//   MLSL:<LN_...>    NLopt G_MLSL_LDS (low-discrepancy multistart) with the given local solver
//   AUGLAG:<LN_...>  NLopt AUGLAG (augmented Lagrangian) with the given subsidiary solver
//
// Constraints g_i(x) <= 0:
//   * LN_COBYLA, GN_ISRES and AUGLAG:* take them natively: one add_inequality_constraint per
//     g_i with tolerance options.constraint_tol. NLopt calls the objective and every
//     constraint separately at the same point, so the last evaluation is cached (keyed on exact
//     equality of x) and the problem is evaluated once per point.
//   * Every other algorithm sees the penalty wrapper
//         value = cost + penalty_mu * sum_i max(0, g_i)^2
//     whose minimiser is slightly infeasible (by O(1/penalty_mu)); the reported best is still
//     the lowest-cost point that satisfied g_i <= constraint_tol, so a run can end with a best
//     point that is feasible but not on the penalty minimiser, or with kNoFeasible.
//
// Failures: a point with ok == false yields options.failure_value for the objective and
// +failure_value for each constraint; it is recorded (the listener sees it) but can never
// become the best point. No exception reaches NLopt: callback bodies are wrapped in
// try/catch(...), and Problem::Evaluate exceptions become failures "exception: <what>".
//
// Budget: NLopt's maxeval is set to max_evaluations, and the callback also refuses to
// evaluate beyond it (DIRECT and the composites may otherwise overshoot by a few calls), so
// StageResult::evaluations <= max_evaluations always.
//
// Seeding: nlopt::srand(options.seed) is called right before optimize(), on the calling thread.
// NLopt 2.7.1 as packaged by Debian keeps its Mersenne-Twister state (and the "seeded" flag) in
// thread-local storage (libnlopt.so.0 has a PT_TLS segment of 0x9f4 bytes = the MT19937 state;
// test TunerBackends.ConcurrentStochasticStagesMatchSequential checks this behaviourally by
// running two stochastic stages in two threads while a third thread keeps reseeding NLopt).
// So concurrent stages on different threads are independent and reproducible without a lock.
// If a build of NLopt without thread-local RNG state is ever used, that test fails; the fix is
// to hold a process-wide mutex around srand()+optimize() for the stochastic algorithms.

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <deque>
#include <exception>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlopt.hpp>

#include "tuner/backends.hpp"

namespace smctune::backends {
namespace {

struct AlgorithmSpec {
  const char* name;
  nlopt::algorithm algorithm;
  bool native_constraints;
};

// Plain algorithms, in the order KnownAlgorithms() lists them.
constexpr AlgorithmSpec kPlain[] = {
    {"GN_DIRECT_L", nlopt::GN_DIRECT_L, false}, {"GN_CRS2_LM", nlopt::GN_CRS2_LM, false},
    {"GN_ISRES", nlopt::GN_ISRES, true},        {"GN_ESCH", nlopt::GN_ESCH, false},
    {"LN_BOBYQA", nlopt::LN_BOBYQA, false},     {"LN_COBYLA", nlopt::LN_COBYLA, true},
    {"LN_SBPLX", nlopt::LN_SBPLX, false},       {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD, false},
};

// Local solvers accepted inside "MLSL:<local>" and "AUGLAG:<local>".
constexpr const char* kLocalNames[] = {"LN_BOBYQA", "LN_COBYLA", "LN_SBPLX", "LN_NELDERMEAD"};

const AlgorithmSpec* FindPlain(const std::string& name) {
  for (const auto& s : kPlain)
    if (name == s.name) return &s;
  return nullptr;
}

struct ParsedAlgorithm {
  enum class Kind { kPlain, kMlsl, kAuglag } kind = Kind::kPlain;
  nlopt::algorithm main = nlopt::LN_BOBYQA;
  nlopt::algorithm local = nlopt::LN_BOBYQA;
  bool native_constraints = false;
};

std::optional<ParsedAlgorithm> Parse(const std::string& name) {
  ParsedAlgorithm p;
  if (const AlgorithmSpec* s = FindPlain(name)) {
    p.main = s->algorithm;
    p.native_constraints = s->native_constraints;
    return p;
  }
  const auto colon = name.find(':');
  if (colon == std::string::npos) return std::nullopt;
  const std::string outer = name.substr(0, colon);
  const std::string inner = name.substr(colon + 1);
  bool local_ok = false;
  for (const char* l : kLocalNames) local_ok = local_ok || inner == l;
  if (!local_ok) return std::nullopt;
  p.local = FindPlain(inner)->algorithm;
  if (outer == "MLSL") {
    p.kind = ParsedAlgorithm::Kind::kMlsl;
    p.main = nlopt::G_MLSL_LDS;
    p.native_constraints = false;  // MLSL takes no constraints: penalty wrapper
  } else if (outer == "AUGLAG") {
    p.kind = ParsedAlgorithm::Kind::kAuglag;
    p.main = nlopt::AUGLAG;
    p.native_constraints = true;
  } else {
    return std::nullopt;
  }
  return p;
}

const char* ResultName(nlopt::result r) {
  switch (r) {
    case nlopt::FAILURE:
      return "FAILURE";
    case nlopt::INVALID_ARGS:
      return "INVALID_ARGS";
    case nlopt::OUT_OF_MEMORY:
      return "OUT_OF_MEMORY";
    case nlopt::ROUNDOFF_LIMITED:
      return "ROUNDOFF_LIMITED";
    case nlopt::FORCED_STOP:
      return "FORCED_STOP";
    case nlopt::SUCCESS:
      return "SUCCESS";
    case nlopt::STOPVAL_REACHED:
      return "STOPVAL_REACHED";
    case nlopt::FTOL_REACHED:
      return "FTOL_REACHED";
    case nlopt::XTOL_REACHED:
      return "XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED:
      return "MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED:
      return "MAXTIME_REACHED";
    default:
      return "UNKNOWN";
  }
}

/// State shared by the objective and constraint callbacks of one optimize() call.
struct Context {
  StageTracker* tracker = nullptr;
  nlopt::opt* opt = nullptr;
  const StageOptions* options = nullptr;
  bool penalty = false;  ///< objective = penalty wrapper (constraints not given to NLopt)
  bool budget_forced = false;
  std::string callback_error;  ///< first unexpected exception inside a callback
  // Cache of the last evaluated point (exact equality of x).
  bool cache_valid = false;
  std::vector<double> cache_x;
  ProblemEvaluation cache_eval;

  void ForceStop() {
    try {
      opt->force_stop();
    } catch (...) {
      // nlopt_set_force_stop cannot fail for a valid opt; nothing more to do.
    }
  }

  /// The evaluation at x, or nullptr if the stage is stopping (listener, budget).
  const ProblemEvaluation* At(unsigned n, const double* x) {
    if (cache_valid && cache_x.size() == n) {
      bool same = true;
      for (unsigned i = 0; i < n && same; ++i) same = cache_x[i] == x[i];
      if (same) return &cache_eval;
    }
    if (tracker->PollStop()) {
      ForceStop();
      return nullptr;
    }
    if (!tracker->BudgetAllows()) {
      budget_forced = true;
      ForceStop();
      return nullptr;
    }
    cache_valid = false;
    cache_x.assign(x, x + n);
    cache_eval = tracker->Evaluate(cache_x);
    cache_valid = true;
    // The listener may ask to stop in OnEvaluation: stop right after this point.
    if (tracker->PollStop()) ForceStop();
    return &cache_eval;
  }

  void NoteException(const char* what) {
    if (callback_error.empty()) callback_error = what;
    ForceStop();
  }
};

struct ConstraintData {
  Context* ctx;
  std::size_t index;
};

double Objective(unsigned n, const double* x, double* grad, void* data) {
  auto* c = static_cast<Context*>(data);
  try {
    if (grad)
      for (unsigned i = 0; i < n; ++i) grad[i] = 0.0;  // never requested (LN_/GN_ only)
    const ProblemEvaluation* e = c->At(n, x);
    if (e == nullptr || !e->ok) return c->options->failure_value;
    if (!c->penalty) return e->cost;
    return PenaltyValue(*e, *c->options);
  } catch (const std::exception& ex) {
    c->NoteException(ex.what());
  } catch (...) {
    c->NoteException("unknown exception");
  }
  return c->options->failure_value;
}

double Constraint(unsigned n, const double* x, double* grad, void* data) {
  auto* d = static_cast<ConstraintData*>(data);
  Context* c = d->ctx;
  try {
    if (grad)
      for (unsigned i = 0; i < n; ++i) grad[i] = 0.0;
    const ProblemEvaluation* e = c->At(n, x);
    if (e == nullptr || !e->ok) return c->options->failure_value;
    return e->constraints[d->index];
  } catch (const std::exception& ex) {
    c->NoteException(ex.what());
  } catch (...) {
    c->NoteException("unknown exception");
  }
  return c->options->failure_value;
}

/// What optimize() returned or threw.
struct OptimizeOutcome {
  nlopt::result result = nlopt::FAILURE;
  bool roundoff = false;
  bool forced = false;
  std::string error;  ///< what() of any other exception
};

/// Sets up opt for the parsed algorithm: bounds, the objective (plain or penalty wrapper), the
/// native constraints, the budget and tolerances, and the subsidiary solver of a composite.
void ConfigureOpt(const ParsedAlgorithm& parsed, const Problem& problem,
                  const StageOptions& options, StageTracker* tracker, nlopt::opt* opt, Context* ctx,
                  std::deque<ConstraintData>* constraint_data) {
  const unsigned n = static_cast<unsigned>(problem.dim());
  const std::size_t m = problem.num_constraints();
  *opt = nlopt::opt(parsed.main, n);
  ctx->tracker = tracker;
  ctx->opt = opt;
  ctx->options = &options;
  ctx->penalty = !(parsed.native_constraints) && m > 0;

  opt->set_lower_bounds(problem.lower_bounds());
  opt->set_upper_bounds(problem.upper_bounds());
  opt->set_min_objective(Objective, ctx);
  if (parsed.native_constraints) {
    for (std::size_t i = 0; i < m; ++i) {
      constraint_data->push_back(ConstraintData{ctx, i});
      opt->add_inequality_constraint(Constraint, &constraint_data->back(), options.constraint_tol);
    }
  }
  opt->set_maxeval(static_cast<int>(std::min<long>(options.max_evaluations, 2147483647L)));
  if (options.max_seconds > 0.0) opt->set_maxtime(options.max_seconds);
  opt->set_xtol_rel(options.xtol_rel);
  opt->set_ftol_rel(options.ftol_rel);
  if (parsed.kind != ParsedAlgorithm::Kind::kPlain) {
    // The subsidiary solver stops on the same relative tolerances; its evaluation budget is
    // what remains of the overall maxeval (NLopt passes it down).
    nlopt::opt local(parsed.local, n);
    local.set_xtol_rel(options.xtol_rel);
    local.set_ftol_rel(options.ftol_rel);
    opt->set_local_optimizer(local);
  }
}

/// Seeds NLopt's generator on this thread and runs optimize() from x.
OptimizeOutcome Optimize(const StageOptions& options, nlopt::opt* opt, std::vector<double>* x) {
  OptimizeOutcome out;
  double f = 0.0;
  try {
    nlopt::srand(static_cast<unsigned long>(options.seed));
    out.result = opt->optimize(*x, f);
  } catch (const nlopt::roundoff_limited&) {
    out.roundoff = true;
  } catch (const nlopt::forced_stop&) {
    out.forced = true;
  } catch (const std::exception& ex) {
    out.error = ex.what();
    // optimize() throws after storing the result code.
    out.result = opt->last_optimize_result();
  }
  return out;
}

/// The stage's termination and its message, from the callbacks, the listener and optimize().
StageTermination NloptTermination(const Context& ctx, const StageTracker& tracker,
                                  const StageOptions& options, const OptimizeOutcome& out,
                                  std::string* message) {
  const std::string prefix = "NLopt " + options.algorithm + ": ";
  if (!ctx.callback_error.empty()) {
    *message = prefix + "exception in callback: " + ctx.callback_error;
    return StageTermination::kFailure;
  }
  if (!tracker.listener_error().empty()) {
    *message = prefix + tracker.listener_error();
    return StageTermination::kFailure;
  }
  if (tracker.stop_requested()) {
    *message = prefix + "stopped by the listener";
    return StageTermination::kStopped;
  }
  if (out.forced && ctx.budget_forced) {
    *message =
        prefix + "evaluation budget of " + std::to_string(options.max_evaluations) + " exhausted";
    return StageTermination::kBudget;
  }
  if (out.forced) {
    *message = prefix + "forced stop";
    return StageTermination::kFailure;
  }
  if (out.roundoff) {
    *message = prefix + "roundoff-limited (treated as converged)";
    return StageTermination::kConverged;
  }
  if (!out.error.empty()) {
    *message = prefix + ResultName(out.result) + ": " + out.error;
    return StageTermination::kFailure;
  }
  StageTermination term = StageTermination::kFailure;
  switch (out.result) {
    case nlopt::SUCCESS:
    case nlopt::STOPVAL_REACHED:
    case nlopt::FTOL_REACHED:
    case nlopt::XTOL_REACHED:
      term = StageTermination::kConverged;
      break;
    case nlopt::MAXEVAL_REACHED:
    case nlopt::MAXTIME_REACHED:
      term = StageTermination::kBudget;
      break;
    default:
      term = StageTermination::kFailure;
      break;
  }
  *message = prefix + ResultName(out.result);
  return term;
}

}  // namespace

const std::vector<std::string>& NloptAlgorithmNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& s : kPlain) v.push_back(s.name);
    for (const char* l : kLocalNames) v.push_back(std::string("MLSL:") + l);
    for (const char* l : kLocalNames) v.push_back(std::string("AUGLAG:") + l);
    return v;
  }();
  return names;
}

StageResult RunNloptStage(const Problem& problem, const StageOptions& options,
                          const std::vector<double>& x0, EvaluationListener* listener) {
  const auto parsed = Parse(options.algorithm);
  if (!parsed) throw std::logic_error("RunNloptStage: unknown algorithm " + options.algorithm);
  std::vector<double> x = PrepareStart(problem, x0);
  const auto t0 = std::chrono::steady_clock::now();

  StageTracker tracker(problem, options, listener);
  StageTermination term = StageTermination::kFailure;
  std::string message;

  nlopt::opt opt;  // assigned below, never moved afterwards (callbacks keep its address)
  Context ctx;
  std::deque<ConstraintData> constraint_data;  // stable addresses
  try {
    ConfigureOpt(*parsed, problem, options, &tracker, &opt, &ctx, &constraint_data);
    const OptimizeOutcome out = Optimize(options, &opt, &x);
    term = NloptTermination(ctx, tracker, options, out, &message);
  } catch (const std::exception& ex) {
    // Setting up the optimiser failed (bad bounds for a global algorithm, ...).
    term = StageTermination::kFailure;
    message = "NLopt " + options.algorithm + ": setup failed: " + ex.what();
  }

  return tracker.Finish(term, message, t0);
}

}  // namespace smctune::backends
