#include "tuner/tune.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "core/math.hpp"
#include "core/reference.hpp"
#include "tuner/batch_evaluator.hpp"

namespace smctune {

std::vector<PipelineStage> ParsePipeline(const std::string& text) {
  std::vector<PipelineStage> out;
  std::stringstream ss(text);
  std::string item;
  const auto& known = KnownAlgorithms();
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    PipelineStage st;
    const auto at = item.find('@');
    st.algorithm = item.substr(0, at);
    if (at != std::string::npos) {
      char* end = nullptr;
      const std::string b = item.substr(at + 1);
      st.budget = std::strtol(b.c_str(), &end, 10);
      if (b.empty() || *end != '\0' || st.budget <= 0)
        throw InputError("--algorithm stage \"" + item +
                         "\": budget after @ must be an integer > 0");
    }
    const bool composite =
        st.algorithm.rfind("MLSL:", 0) == 0 || st.algorithm.rfind("AUGLAG:", 0) == 0;
    if (!composite && std::find(known.begin(), known.end(), st.algorithm) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw InputError("algorithm \"" + st.algorithm + "\" is not one of: " + list +
                       " (MLSL:<local> and AUGLAG:<local> take a local LN_ algorithm)");
    }
    out.push_back(st);
  }
  if (out.empty()) throw InputError("--algorithm \"" + text + "\" names no stage");
  return out;
}

bool TuneOptions::IsValid(std::string* error) const {
  if (pipeline.empty()) {
    if (error) *error = "algorithm pipeline is empty";
    return false;
  }
  if (budget <= 0) return Fail(error, "budget", budget, "budget > 0");
  // Integer fields: named with their integer values ("budget = 2000000 violates ...").
  auto fail_int = [error](const char* field, long long v, const std::string& rule) {
    if (error) *error = std::string(field) + " = " + std::to_string(v) + " violates " + rule;
    return false;
  };
  if (budget > kMaxTuneBudget)
    return fail_int("budget", budget, "budget <= " + std::to_string(kMaxTuneBudget));
  if (!(max_seconds >= 0.0)) return Fail(error, "max_seconds", max_seconds, "max_seconds >= 0");
  if (starts < 1) return Fail(error, "starts", starts, "starts >= 1");
  if (starts > budget)
    return fail_int("starts", starts, "starts <= budget (= " + std::to_string(budget) + ")");
  if (threads < 1 || threads > kMaxTuneThreads)
    return fail_int("threads", threads, "1 <= threads <= " + std::to_string(kMaxTuneThreads));
  if (batch_threads < 1) return Fail(error, "batch_threads", batch_threads, "batch_threads >= 1");
  if (!(validity_tol > 0.0) || !std::isfinite(validity_tol))
    return Fail(error, "validity_tol", validity_tol, "0 < validity_tol < inf");
  return true;
}

namespace {

using Clock = std::chrono::steady_clock;

// Per-start bookkeeping: history rows, the accepted best, and the validity check per stage.
class StartListener final : public EvaluationListener {
 public:
  StartListener(const SimulationTuningProblem& p, const TuneOptions& o, int start,
                Clock::time_point t0, const std::atomic<bool>* stop, std::atomic<long>* total,
                const std::function<void(double)>& on_best)
      : p_(p), o_(o), start_(start), t0_(t0), stop_(stop), total_(total), on_best_(on_best) {}

  void OnEvaluation(const EvaluationRecord& rec) override {
    HistoryRow row;
    row.start = start_;
    row.stage = stage_;
    row.index = index_++;
    row.eval = rec.eval;
    try {
      row.values = p_.setup().space.Values(p_.setup().space.Decode(rec.x));
    } catch (const std::exception&) {
    }
    row.wall_seconds = std::chrono::duration<double>(Clock::now() - t0_).count();
    total_->fetch_add(1);
    if (!rec.eval.ok) {
      ++failures[rec.eval.failure];
    } else if (rec.eval.Feasible(kConstraintTol) && (!found || rec.eval.cost < best_cost)) {
      // A candidate for the accepted best: checked when the stage ends (FinishStage).
      pending_.push_back({rec.eval.cost, history.size(), rec.x});
    }
    history.push_back(std::move(row));
  }

  // Accepts the stage's best valid point. The optimiser never sees the check, so checking the
  // stage's feasible points below the best at its start in ascending cost (the first of equal
  // costs first) until one passes accepts the same point as checking each new best as it
  // comes, with one integrator-validity check per stage instead of one per improvement.
  void FinishStage() {
    std::stable_sort(pending_.begin(), pending_.end(),
                     [](const Pending& a, const Pending& b) { return a.cost < b.cost; });
    for (Pending& c : pending_) {
      if (found && !(c.cost < best_cost)) break;
      const ValidityReport v =
          CheckIntegratorValidity(p_.setup().space.Decode(c.x), p_.setup().scenarios,
                                  p_.setup().sim, p_.objective_metrics(), o_.validity_tol);
      check_simulations += 3 * static_cast<long>(p_.setup().scenarios.size());
      if (v.pass) {
        found = true;
        best_cost = c.cost;
        best_u = std::move(c.x);
        history[c.row].accepted_best = true;
        if (on_best_) on_best_(best_cost);
        break;
      }
      history[c.row].artefact = true;
      ++artefacts;
    }
    pending_.clear();
  }

  bool ShouldStop() const override {
    if (stop_ && stop_->load()) return true;
    if (o_.max_seconds > 0.0 &&
        std::chrono::duration<double>(Clock::now() - t0_).count() > o_.max_seconds)
      return true;
    return false;
  }

  void SetStage(int s) { stage_ = s; }

  std::vector<HistoryRow> history;
  std::map<std::string, long> failures;
  long artefacts = 0, check_simulations = 0;
  bool found = false;
  double best_cost = 0.0;
  std::vector<double> best_u;

 private:
  const SimulationTuningProblem& p_;
  const TuneOptions& o_;
  int start_;
  int stage_ = 0;
  long index_ = 0;
  Clock::time_point t0_;
  const std::atomic<bool>* stop_;
  std::atomic<long>* total_;
  std::function<void(double)> on_best_;
  struct Pending {
    double cost;
    std::size_t row;  // index into history
    std::vector<double> x;
  };
  std::vector<Pending> pending_;
};

struct StartOutput {
  StartSummary summary;
  std::vector<HistoryRow> history;
  std::map<std::string, long> failures;
  long artefacts = 0, check_simulations = 0;
};

std::vector<double> StartPoint(const SimulationTuningProblem& p, unsigned long long seed,
                               int start) {
  if (start == 0) return p.setup().space.Encode(p.setup().space.base());
  NoiseSource rng(seed * 0x9E3779B97F4A7C15ULL + static_cast<unsigned long long>(start));
  std::vector<double> u(p.dim());
  for (double& x : u) x = 0.5 * (rng.Next() + 1.0);
  return u;
}

StartOutput RunOneStart(const SimulationTuningProblem& p, const Problem& eval_problem,
                        const TuneOptions& o, int start, long budget, Clock::time_point t0,
                        const std::atomic<bool>* stop, std::atomic<long>* total,
                        const std::function<void(double)>& on_best) {
  StartOutput out;
  out.summary.start = start;
  StartListener lis(p, o, start, t0, stop, total, on_best);
  // Batches (pagmo generations) go to the problem's own EvaluateBatch (for the simulation
  // problem: (candidate, scenario) items on its evaluator); batch_threads > 1 adds threads over
  // the candidates of a batch for any problem. Identical results either way.
  std::unique_ptr<BatchEvaluator> evaluator;
  std::optional<BatchedProblem> wrapped;
  if (o.batch_threads > 1) {
    evaluator = MakeBatchEvaluator(o.batch_threads);
    wrapped.emplace(eval_problem, *evaluator);
  }
  const Problem& batched = wrapped ? static_cast<const Problem&>(*wrapped) : eval_problem;
  std::vector<double> x = StartPoint(p, o.seed, start);
  long remaining = budget;
  if (start == 0 && remaining > 0) {
    // The start point (the base or warm-start gains) is evaluated first, through the same
    // listener as every other point: if it is feasible and valid it is the accepted best, so a
    // tune never returns a set worse than the one it started from.
    EvaluationRecord rec;
    rec.x = x;
    rec.eval = batched.Evaluate(x);
    lis.OnEvaluation(rec);
    lis.FinishStage();
    --remaining;
    if (lis.found) out.summary.start_cost = lis.best_cost;
  }
  const int n = static_cast<int>(o.pipeline.size());
  // The last stage restarts from the best point while budget remains and its run improved
  // the best: a converged local solver restarted with a fresh model often finds more, and the
  // budget of stages that converge early would otherwise go unused.
  constexpr long kMinRestartBudget = 20;
  unsigned long long restarts = 0;
  for (int si = 0; si < n && remaining > 0 && !lis.ShouldStop(); ++si) {
    const PipelineStage& st = o.pipeline[si];
    StageOptions so;
    so.algorithm = st.algorithm;
    so.max_evaluations = st.budget > 0 ? std::min(st.budget, remaining) : remaining / (n - si);
    if (so.max_evaluations <= 0) continue;
    so.seed = o.seed * 1000003ULL + static_cast<unsigned long long>(start) * 101ULL +
              static_cast<unsigned long long>(si) + 7919ULL * restarts;
    const double best_before = lis.found ? lis.best_cost : std::numeric_limits<double>::infinity();
    so.xtol_rel = o.xtol_rel;
    so.ftol_rel = o.ftol_rel;
    so.penalty_mu = p.setup().penalty_mu;
    lis.SetStage(si);
    const long before = static_cast<long>(lis.history.size());
    StageResult r = RunStage(batched, so, x, &lis);
    lis.FinishStage();
    remaining -= static_cast<long>(lis.history.size()) - before;
    out.summary.stages.push_back(r);
    if (lis.found)
      x = lis.best_u;  // continue from the best accepted point
    else if (!r.best_x.empty())
      x = r.best_x;
    const bool improved = lis.found && lis.best_cost < best_before * (1.0 - 1e-6);
    if (si == n - 1 && improved && remaining >= kMinRestartBudget &&
        r.termination == StageTermination::kConverged) {
      ++restarts;
      --si;  // run the last stage again from the new best
    }
  }
  out.summary.evaluations = static_cast<long>(lis.history.size());
  out.summary.found = lis.found;
  out.summary.best_u = lis.best_u;
  out.summary.best_cost = lis.best_cost;
  out.history = std::move(lis.history);
  out.failures = std::move(lis.failures);
  out.artefacts = lis.artefacts;
  out.check_simulations = lis.check_simulations;
  return out;
}

// Rejects invalid options, and a ceres stage on a problem without a least-squares form.
void CheckTuneInputs(const SimulationTuningProblem& problem, const TuneOptions& options) {
  std::string err;
  if (!options.IsValid(&err)) throw InputError(err);
  for (const PipelineStage& st : options.pipeline)
    if (st.algorithm == "ceres" && !problem.has_residuals())
      throw InputError("algorithm ceres needs a least-squares problem");
}

// Runs every start on its share of the budget on up to options.threads threads (the calling
// one included) and, with a progress function, reports the evaluations so far and the best
// cost seen about every half second while they run and once at the end.
std::vector<StartOutput> RunStarts(const SimulationTuningProblem& problem,
                                   const Problem& eval_problem, const TuneOptions& options,
                                   const std::atomic<bool>* stop, const ProgressFn& progress,
                                   Clock::time_point t0) {
  const int S = options.starts;
  // Budget per start: an equal share, the first starts taking the remainder.
  std::vector<long> budgets(S, options.budget / S);
  for (long i = 0; i < options.budget % S; ++i) ++budgets[i];

  std::atomic<long> total{0};
  std::mutex best_mu;
  double best_seen = std::numeric_limits<double>::quiet_NaN();
  auto on_best = [&](double c) {
    std::lock_guard<std::mutex> lk(best_mu);
    if (std::isnan(best_seen) || c < best_seen) best_seen = c;
  };

  std::vector<StartOutput> outs(S);
  std::atomic<int> next{0};
  const int workers = std::min(options.threads, S);
  auto worker = [&] {
    for (int s = next.fetch_add(1); s < S; s = next.fetch_add(1))
      outs[s] =
          RunOneStart(problem, eval_problem, options, s, budgets[s], t0, stop, &total, on_best);
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(worker);
  std::atomic<bool> done{false};
  std::thread reporter;
  if (progress) {
    reporter = std::thread([&] {
      while (!done.load()) {
        double b;
        {
          std::lock_guard<std::mutex> lk(best_mu);
          b = best_seen;
        }
        progress(total.load(), options.budget, b);
        for (int i = 0; i < 5 && !done.load(); ++i)
          std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    });
  }
  worker();
  for (auto& t : pool) t.join();
  done = true;
  if (reporter.joinable()) reporter.join();
  if (progress) progress(total.load(), options.budget, best_seen);
  return outs;
}

// Merges the starts into res in start order (deterministic for any thread count); returns the
// first start with the lowest accepted cost, or -1 if no start accepted a point.
int MergeStarts(std::vector<StartOutput>& outs, TuneResult* res) {
  int best_start = -1;
  for (int s = 0; s < static_cast<int>(outs.size()); ++s) {
    StartOutput& o = outs[s];
    res->evaluations += o.summary.evaluations;
    res->artefacts += o.artefacts;
    res->check_simulations += o.check_simulations;
    for (const auto& [k, v] : o.failures) res->failures[k] += v;
    for (auto& row : o.history) res->history.push_back(std::move(row));
    if (o.summary.found &&
        (best_start < 0 || o.summary.best_cost < outs[best_start].summary.best_cost))
      best_start = s;
    res->starts.push_back(o.summary);
  }
  return best_start;
}

// Sets res's best gains, found, start_feasible and improved_on_start from the best start.
void ChooseBest(const SimulationTuningProblem& problem, const std::vector<StartOutput>& outs,
                int best_start, TuneResult* res) {
  const ControllerConfig& base = problem.setup().space.base();
  if (best_start >= 0) {
    res->found = true;
    res->best = problem.setup().space.Decode(outs[best_start].summary.best_u);
    const StartSummary& s0 = outs[0].summary;
    res->start_feasible = s0.start_cost.has_value();
    res->improved_on_start =
        !res->start_feasible || outs[best_start].summary.best_cost < *s0.start_cost;
    // Nothing better than the start: the start itself, not its image through the parameter
    // space (whose log-scale round trip need not give the same bits, nor the same cost).
    if (!res->improved_on_start) res->best = base;
  } else {
    res->best = base;
  }
}

}  // namespace

TuneResult RunTune(const SimulationTuningProblem& problem, const TuneOptions& options,
                   const std::atomic<bool>* stop, const ProgressFn& progress,
                   const Problem* evaluator) {
  const Problem& eval_problem = evaluator ? *evaluator : problem;
  CheckTuneInputs(problem, options);

  const auto t0 = Clock::now();
  TuneResult res;
  std::vector<StartOutput> outs = RunStarts(problem, eval_problem, options, stop, progress, t0);
  const int best_start = MergeStarts(outs, &res);
  res.interrupted = stop && stop->load();
  const ControllerConfig& base = problem.setup().space.base();
  res.paper = problem.EvaluateConfig(base);
  const std::vector<std::string> metrics = problem.objective_metrics();
  ChooseBest(problem, outs, best_start, &res);
  res.tuned = problem.EvaluateConfig(res.best);
  res.validity = CheckIntegratorValidity(res.best, problem.setup().scenarios, problem.setup().sim,
                                         metrics, options.validity_tol);
  res.jacobian = ProbeJacobian(res.best, problem.setup().scenarios, problem.setup().sim);
  res.sensitivity =
      SampleRateSensitivity(res.best, problem.setup().scenarios, problem.setup().sim, metrics);
  res.paper_sensitivity =
      SampleRateSensitivity(base, problem.setup().scenarios, problem.setup().sim, metrics);
  res.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return res;
}

}  // namespace smctune
