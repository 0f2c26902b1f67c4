// pagmo2 adapter behind RunStage(): population algorithms of pagmo 2.18.
//
// Algorithms (all derivative-free, single objective, box bounds required):
//   pagmo:cmaes    CMA-ES, sigma0 = 0.25 of the box, bounds forced (clamped)
//   pagmo:xnes     exponential natural evolution strategy, sigma0 = 0.25, bounds forced
//   pagmo:sade     self-adaptive DE (jDE adaptation, variant 2 rand/1/exp)
//   pagmo:de       classic DE (F = 0.8, CR = 0.9, variant 2 rand/1/exp)
//   pagmo:pso_gen  generational particle swarm (pagmo defaults: constriction variant 5, lbest ring)
//
// Constraints: pagmo's fitness here is the penalty form shared with the NLopt wrapper
// (PenaltyValue in tuner/backends.hpp): cost + penalty_mu * sum max(0, g_i)^2, and
// failure_value for a point that could not be evaluated. None of these algorithms takes
// constraints natively (pagmo's own penalty wrapper, problems/unconstrain.hpp, would need the
// constraints in the fitness vector and knows nothing of failures), so one formula serves every
// penalised back-end. The reported best is, as everywhere, the lowest-cost point with every
// g_i <= constraint_tol (StageTracker), never a failure.
//
// Population size P and generations G from the budget B (n = dimension):
//   cmaes, xnes:   P = 4 + floor(3 ln n)  (Hansen's default lambda), at least 5
//   sade, de:      P = max(2n, 7 or 5)     (pagmo's minimum: 7 for sade, 5 for de)
//   pso_gen:       P = max(2n, 10)
//   If B < 2P, P = max(minimum, B / 2) so that at least one generation runs. The initial
//   population costs P evaluations and every generation P more, so G = (B - P) / P and the
//   stage never uses more than P (G + 1) <= B evaluations. If B < 2 minimum, no generation
//   fits: the stage evaluates B initial points (x0 and a random search) and ends with kBudget.
// Initial population: x0 (the stage's start, clamped into the bounds) as individual 0, the
// rest uniform in the bounds from a generator seeded by StageOptions::seed. CMA-ES and xNES
// centre their first distribution on the best individual, i.e. on x0 unless a random point is
// better. Algorithm seeds derive from the same seed: same seed, same history.
//
// Batch evaluation: the initial population and every pso_gen generation go through pagmo's
// batch fitness evaluation (pagmo::member_bfe -> the UDP's batch_fitness ->
// StageTracker::EvaluateBatch -> Problem::EvaluateBatch). cmaes, xnes, sade and de have no bfe
// hook in pagmo 2.18 and ask for one fitness at a time; for them each generation is run twice:
// first a copy of the algorithm (same RNG state, same memory) evolves a copy of the population
// with a recording fitness, which yields the generation's points (in these four algorithms the
// points of a generation depend only on the previous generation and the RNG, not on the
// fitness of each other); those are computed as one batch (StageTracker::ComputeBatch); then
// the real algorithm evolves and each fitness it asks for is taken from that batch and
// recorded in request order. A point missing from the batch is evaluated on the spot, so the
// history is exactly that of a serial run in any case; the message reports misses (expected 0).
// Between generations the adapter polls the listener and checks the budget; the stage ends
// kConverged when the population is flat (f_worst - f_best <= ftol_rel max(1, |f_best|), or
// every coordinate within xtol_rel of the box width of the best) or when cmaes/xnes stop on
// their own tolerances, kBudget after G generations.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>

#include "tuner/backends.hpp"

namespace smctune::backends {
namespace {

enum class Kind { kCmaes, kXnes, kSade, kDe, kPsoGen };

struct PagmoSpec {
  const char* name;
  Kind kind;
  unsigned min_pop;  ///< pagmo's minimum population for the algorithm
};

constexpr PagmoSpec kSpecs[] = {{"pagmo:cmaes", Kind::kCmaes, 5},
                                {"pagmo:xnes", Kind::kXnes, 5},
                                {"pagmo:sade", Kind::kSade, 7},
                                {"pagmo:de", Kind::kDe, 5},
                                {"pagmo:pso_gen", Kind::kPsoGen, 10}};

constexpr double kSigma0 = 0.25;  // initial CMA-ES / xNES step, fraction of the box width

/// Thrown from a fitness callback to leave pagmo's evolve() (budget, listener stop).
struct StopEvolve {};

/// State of one stage run, shared by every copy of the UDP (pagmo copies problems freely).
struct Shared {
  StageTracker* tracker = nullptr;
  const StageOptions* options = nullptr;
  pagmo::vector_double lb, ub;
  bool recording = false;                     ///< dry run: collect points, return a dummy
  std::vector<std::vector<double>> recorded;  ///< points of the dry run, in request order
  std::vector<ProblemEvaluation> computed;    ///< their evaluations (ComputeBatch)
  std::vector<bool> consumed;
  long misses = 0;  ///< real-run requests not found in the computed batch
  bool budget_hit = false;

  void CheckContinue(long n) {
    if (tracker->PollStop()) throw StopEvolve{};
    if (!tracker->BudgetAllows(n)) {
      budget_hit = true;
      throw StopEvolve{};
    }
  }

  double Fitness(const pagmo::vector_double& x) {
    if (recording) {
      recorded.push_back(x);
      return 0.0;  // discarded with the dry run's copy of the algorithm
    }
    CheckContinue(1);
    for (std::size_t i = 0; i < recorded.size(); ++i) {
      if (!consumed[i] && recorded[i] == x) {
        consumed[i] = true;
        return PenaltyValue(tracker->Record(x, computed[i]), *options);
      }
    }
    ++misses;
    return PenaltyValue(tracker->Evaluate(x), *options);
  }

  pagmo::vector_double Batch(const pagmo::vector_double& dvs) {
    const std::size_t n = lb.size();
    const std::size_t k = dvs.size() / n;
    CheckContinue(static_cast<long>(k));
    std::vector<std::vector<double>> xs(k);
    for (std::size_t i = 0; i < k; ++i)
      xs[i].assign(dvs.begin() + i * n, dvs.begin() + (i + 1) * n);
    const std::vector<ProblemEvaluation> es = tracker->EvaluateBatch(xs);
    pagmo::vector_double f(k);
    for (std::size_t i = 0; i < k; ++i) f[i] = PenaltyValue(es[i], *options);
    return f;
  }
};

/// pagmo user-defined problem: a view of the stage's Shared state.
class Udp {
 public:
  Udp() = default;
  explicit Udp(Shared* s) : s_(s) {}
  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return {s_->Fitness(x)}; }
  pagmo::vector_double batch_fitness(const pagmo::vector_double& dvs) const {
    return s_->Batch(dvs);
  }
  bool has_batch_fitness() const { return true; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {s_->lb, s_->ub};
  }
  std::string get_name() const { return "smctune problem"; }

 private:
  Shared* s_ = nullptr;
};

const PagmoSpec& FindSpec(const std::string& name) {
  for (const auto& s : kSpecs)
    if (name == s.name) return s;
  throw std::logic_error("RunPagmoStage: unknown algorithm " + name);
}

unsigned DefaultPopulation(const PagmoSpec& spec, std::size_t n) {
  const unsigned two_n = static_cast<unsigned>(2 * n);
  switch (spec.kind) {
    case Kind::kCmaes:
    case Kind::kXnes:
      return std::max(spec.min_pop, 4u + static_cast<unsigned>(
                                             std::floor(3.0 * std::log(static_cast<double>(n)))));
    case Kind::kSade:
    case Kind::kDe:
    case Kind::kPsoGen:
      return std::max(spec.min_pop, two_n);
  }
  return spec.min_pop;
}

/// The algorithm for one-generation steps with memory (state carried between evolve calls).
pagmo::algorithm MakeAlgorithm(const PagmoSpec& spec, const StageOptions& o, unsigned gen,
                               unsigned seed) {
  const double ftol = o.ftol_rel, xtol = o.xtol_rel;
  switch (spec.kind) {
    case Kind::kCmaes:
      return pagmo::algorithm{
          pagmo::cmaes(gen, -1, -1, -1, -1, kSigma0, ftol, xtol, true, true, seed)};
    case Kind::kXnes:
      return pagmo::algorithm{pagmo::xnes(gen, -1, -1, -1, kSigma0, ftol, xtol, true, true, seed)};
    case Kind::kSade:
      return pagmo::algorithm{pagmo::sade(gen, 2u, 1u, ftol, xtol, true, seed)};
    case Kind::kDe:
      return pagmo::algorithm{pagmo::de(gen, 0.8, 0.9, 2u, ftol, xtol, seed)};
    case Kind::kPsoGen: {
      pagmo::pso_gen pso(gen, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, false, seed);
      pso.set_bfe(pagmo::bfe{pagmo::member_bfe{}});
      return pagmo::algorithm{pso};
    }
  }
  throw std::logic_error("MakeAlgorithm: unhandled kind");
}

/// x0 first, the rest uniform in the bounds (53-bit doubles from a 64-bit Mersenne Twister).
std::vector<std::vector<double>> InitialPoints(const std::vector<double>& x0,
                                               const pagmo::vector_double& lb,
                                               const pagmo::vector_double& ub, unsigned count,
                                               unsigned long long seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::vector<double>> xs{x0};
  for (unsigned i = 1; i < count; ++i) {
    std::vector<double> x(x0.size());
    for (std::size_t j = 0; j < x.size(); ++j) {
      const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
      x[j] = lb[j] + u * (ub[j] - lb[j]);
    }
    xs.push_back(std::move(x));
  }
  return xs;
}

bool PopulationFlat(const pagmo::population& pop, const Shared& s, const StageOptions& o) {
  const auto& f = pop.get_f();
  const auto& x = pop.get_x();
  const auto best = pop.best_idx(), worst = pop.worst_idx();
  const double fb = f[best][0];
  if (f[worst][0] - fb <= o.ftol_rel * std::max(1.0, std::abs(fb))) return true;
  for (const auto& xi : x)
    for (std::size_t j = 0; j < xi.size(); ++j)
      if (std::abs(xi[j] - x[best][j]) > o.xtol_rel * (s.ub[j] - s.lb[j])) return false;
  return true;
}

/// One generation of a non-bfe algorithm: dry run on copies, one batch, then the real run.
/// Returns false if the algorithm stopped on its own tolerance (asked for no point).
bool StepGeneration(pagmo::algorithm* algo, pagmo::population* pop, Shared* s) {
  s->recorded.clear();
  s->recording = true;
  {
    pagmo::algorithm dry = *algo;
    dry.evolve(*pop);
  }
  s->recording = false;
  if (s->recorded.empty()) return false;
  s->CheckContinue(static_cast<long>(s->recorded.size()));
  s->computed = s->tracker->ComputeBatch(s->recorded);
  s->consumed.assign(s->recorded.size(), false);
  *pop = algo->evolve(*pop);
  return true;
}

}  // namespace

const std::vector<std::string>& PagmoAlgorithmNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& s : kSpecs) v.push_back(s.name);
    return v;
  }();
  return names;
}

StageResult RunPagmoStage(const Problem& problem, const StageOptions& options,
                          const std::vector<double>& x0, EvaluationListener* listener) {
  const PagmoSpec& spec = FindSpec(options.algorithm);
  const std::vector<double> x = PrepareStart(problem, x0);
  const auto t0 = std::chrono::steady_clock::now();
  StageTracker tracker(problem, options, listener);
  const std::string prefix = options.algorithm + ": ";

  Shared shared;
  shared.tracker = &tracker;
  shared.options = &options;
  shared.lb = problem.lower_bounds();
  shared.ub = problem.upper_bounds();
  for (std::size_t j = 0; j < x.size(); ++j)
    if (!std::isfinite(shared.lb[j]) || !std::isfinite(shared.ub[j]))
      return tracker.Finish(StageTermination::kFailure, prefix + "needs finite bounds", t0);

  const long budget = options.max_evaluations;
  unsigned pop_size = DefaultPopulation(spec, x.size());
  if (budget < 2L * pop_size)
    pop_size = static_cast<unsigned>(std::max<long>(spec.min_pop, budget / 2));
  // Below two minimal populations no generation fits: spend the budget on initial points.
  if (budget < 2L * spec.min_pop) pop_size = static_cast<unsigned>(budget);
  const long generations = pop_size >= spec.min_pop ? (budget - pop_size) / pop_size : 0;
  // 32-bit seeds for pagmo: fold the 64-bit stage seed; the population's generator gets all 64.
  const auto algo_seed = static_cast<unsigned>(options.seed ^ (options.seed >> 32));

  StageTermination term = StageTermination::kBudget;
  std::string message;
  long done = 0;
  try {
    pagmo::problem prob{Udp{&shared}};
    pagmo::population pop{prob, 0u, algo_seed};
    const auto xs = InitialPoints(x, shared.lb, shared.ub, pop_size, options.seed);
    pagmo::vector_double flat;
    for (const auto& xi : xs) flat.insert(flat.end(), xi.begin(), xi.end());
    const pagmo::vector_double f = pagmo::bfe{pagmo::member_bfe{}}(prob, flat);
    for (unsigned i = 0; i < pop_size; ++i) pop.push_back(xs[i], {f[i]});

    if (generations > 0 && spec.kind == Kind::kPsoGen) {
      // pso_gen evaluates each generation through the bfe; one call runs them all.
      pagmo::algorithm algo =
          MakeAlgorithm(spec, options, static_cast<unsigned>(generations), algo_seed);
      pop = algo.evolve(pop);
      done = generations;
    } else if (generations > 0) {
      pagmo::algorithm algo = MakeAlgorithm(spec, options, 1u, algo_seed);
      for (; done < generations; ++done) {
        if (tracker.PollStop()) break;
        if (!StepGeneration(&algo, &pop, &shared) || PopulationFlat(pop, shared, options)) {
          term = StageTermination::kConverged;
          ++done;
          break;
        }
      }
    }
    message = prefix + std::to_string(done) + " generations of " + std::to_string(pop_size);
  } catch (const StopEvolve&) {
    message = prefix + "stopped in generation " + std::to_string(done + 1);
  } catch (const std::exception& ex) {
    term = StageTermination::kFailure;
    message = prefix + "pagmo error: " + ex.what();
  }
  if (!tracker.listener_error().empty()) {
    term = StageTermination::kFailure;
    message = prefix + tracker.listener_error();
  } else if (tracker.stop_requested()) {
    term = StageTermination::kStopped;
    message = prefix + "stopped by the listener";
  } else if (shared.budget_hit) {
    term = StageTermination::kBudget;
    message += "; evaluation budget of " + std::to_string(budget) + " exhausted";
  }
  if (shared.misses > 0)
    message +=
        "; " + std::to_string(shared.misses) + " points were not in their generation's batch";
  return tracker.Finish(term, message, t0);
}

}  // namespace smctune::backends
