// Pareto fronts with pagmo2 (tuner/pareto.hpp): the options, the algorithm driver and the
// assembly of the front (the objectives problem: tuner/pareto_problem.cpp; the figures of merit:
// tuner/pareto_front.cpp).
//
// Algorithms (pagmo 2.18), population P (ParetoOptions::Population), G = (budget - P) / P
// generations of P evaluations each after the P initial ones, so at most P (G + 1) <= budget:
//   pagmo:nsga2  NSGA-II, crossover probability 0.9, SBX index 15, mutation probability 1/n,
//                mutation index 20 (Deb's usual settings; pagmo's default 0.01 mutation is for
//                long chromosomes); offspring of a generation go to the bfe in one batch.
//   pagmo:moead  MOEA/D-DE, "low discrepancy" weights (any P), Tchebycheff decomposition,
//                min(20, P - 1) neighbours, pagmo's other defaults. It is steady state: each
//                offspring depends on the fitness of the previous one, so its evaluations are
//                batches of one and run on one thread.
//   pagmo:nspso  non-dominated sorting PSO, pagmo's defaults, memory on (velocities carried
//                between the one-generation evolve calls); generations go to the bfe.
// Initial population: the paper's gains (the space's base, encoded) as individual 0, the others
// uniform in the unit cube from a 64-bit Mersenne Twister seeded with the seed; the algorithms'
// 32-bit seeds fold the same seed. Every evaluation is kept in an archive in evaluation order
// (index = position), from which the front is filtered (tuner/pareto.hpp).

#include "tuner/pareto.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/moead.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/algorithms/nspso.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <random>
#include <stdexcept>

#include "core/math.hpp"
#include "core/parameters.hpp"
#include "tuner/backends.hpp"
#include "tuner/batch_evaluator.hpp"

namespace smctune {

// ---------------------------------------------------------------------------------------------
// Options

namespace {
enum class Algo { kNsga2, kMoead, kNspso };
constexpr std::pair<const char*, Algo> kAlgos[] = {
    {"pagmo:nsga2", Algo::kNsga2}, {"pagmo:moead", Algo::kMoead}, {"pagmo:nspso", Algo::kNspso}};
}  // namespace

const std::vector<std::string>& ParetoAlgorithmNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& a : kAlgos) v.push_back(a.first);
    return v;
  }();
  return names;
}

long ParetoOptions::Population() const {
  if (population > 0) return population;
  const long root =
      static_cast<long>(std::ceil(std::sqrt(static_cast<double>(std::max(0L, budget)))));
  return std::max(8L, (root + 3) / 4 * 4);
}

bool ParetoOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  const auto& names = ParetoAlgorithmNames();
  if (std::find(names.begin(), names.end(), algorithm) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    return fail("--algorithm " + algorithm + " is not a multi-objective algorithm (valid: " + list +
                ")");
  }
  if (population != 0 && (population < 8 || population % 4 != 0))
    return fail("population = " + std::to_string(population) +
                " violates population = 0 (automatic) or a multiple of 4 >= 8");
  if (budget < 2 * Population())
    return fail("--budget " + std::to_string(budget) + " violates budget >= 2 x population (" +
                std::to_string(2 * Population()) + "): one generation after the initial one");
  if (threads < 1) return fail("--threads " + std::to_string(threads) + " violates threads >= 1");
  if (!(penalty_mu > 0.0) || !std::isfinite(penalty_mu))
    return fail("penalty_mu = " + FormatValue(penalty_mu) + " violates 0 < penalty_mu < inf");
  if (!(hv_reference > 1.0) || !std::isfinite(hv_reference))
    return fail("hv_reference = " + FormatValue(hv_reference) + " violates 1 < hv_reference < inf");
  return true;
}

// ---------------------------------------------------------------------------------------------
// The driver

namespace {

/// Thrown from a fitness callback past the budget (the schedule never gets there; a guard).
struct StopEvolve {};

/// Every evaluation of the run, in order; what pagmo's fitness callbacks go through.
struct Archive {
  const Problem* problem = nullptr;  // the batched ParetoProblem
  const ParetoOptions* options = nullptr;
  std::size_t K = 0;
  long budget = 0;
  std::vector<std::vector<double>> xs;
  std::vector<ProblemEvaluation> evals;
  ParetoProgressFn progress;
  pagmo::vector_double lb, ub;

  /// pagmo's objective vector: ratios plus the shared penalty, failure_value for a failure.
  void AppendFitness(const ProblemEvaluation& e, pagmo::vector_double* f) const {
    StageOptions so;
    so.penalty_mu = options->penalty_mu;
    so.failure_value = options->failure_value;
    ProblemEvaluation z = e;
    z.cost = 0.0;
    const double pen = backends::PenaltyValue(z, so);
    for (std::size_t k = 0; k < K; ++k) f->push_back(e.ok ? e.extras[k] + pen : pen);
  }

  pagmo::vector_double Batch(const pagmo::vector_double& dvs) {
    const std::size_t n = lb.size(), count = dvs.size() / n;
    if (static_cast<long>(evals.size() + count) > budget) throw StopEvolve{};
    std::vector<std::vector<double>> batch(count);
    for (std::size_t i = 0; i < count; ++i)
      batch[i].assign(dvs.begin() + static_cast<long>(i * n),
                      dvs.begin() + static_cast<long>((i + 1) * n));
    std::vector<ProblemEvaluation> es = problem->EvaluateBatch(batch);
    pagmo::vector_double f;
    for (std::size_t i = 0; i < count; ++i) {
      AppendFitness(es[i], &f);
      xs.push_back(std::move(batch[i]));
      evals.push_back(std::move(es[i]));
    }
    if (progress) progress(static_cast<long>(evals.size()), budget);
    return f;
  }
};

class Udp {
 public:
  Udp() = default;
  explicit Udp(Archive* a) : a_(a) {}
  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return a_->Batch(x); }
  pagmo::vector_double batch_fitness(const pagmo::vector_double& dvs) const {
    return a_->Batch(dvs);
  }
  bool has_batch_fitness() const { return true; }
  pagmo::vector_double::size_type get_nobj() const { return a_->K; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {a_->lb, a_->ub};
  }
  std::string get_name() const { return "smctune pareto problem"; }

 private:
  Archive* a_ = nullptr;
};

pagmo::algorithm MakeAlgorithm(Algo kind, std::size_t dim, long population, unsigned seed) {
  switch (kind) {
    case Algo::kNsga2: {
      pagmo::nsga2 a(1u, 0.9, 15.0, 1.0 / static_cast<double>(dim), 20.0, seed);
      a.set_bfe(pagmo::bfe{pagmo::member_bfe{}});
      return pagmo::algorithm{a};
    }
    case Algo::kMoead:
      return pagmo::algorithm{
          pagmo::moead(1u, "low discrepancy", "tchebycheff",
                       static_cast<pagmo::population::size_type>(std::min(20L, population - 1)),
                       1.0, 0.5, 20.0, 0.9, 2u, true, seed)};
    case Algo::kNspso: {
      pagmo::nspso a(1u, 0.6, 2.0, 2.0, 1.0, 0.5, 60u, "crowding distance", true, seed);
      a.set_bfe(pagmo::bfe{pagmo::member_bfe{}});
      return pagmo::algorithm{a};
    }
  }
  throw std::logic_error("MakeAlgorithm: unhandled kind");
}

Algo FindAlgo(const std::string& name) {
  for (const auto& a : kAlgos)
    if (name == a.first) return a.second;
  throw std::logic_error("unknown algorithm " + name);
}

}  // namespace

namespace {
// Builds the front from the archive (tuner/pareto.hpp): filter, sort, figures of merit.
ParetoFront BuildFront(const SimulationTuningProblem& problem, const ParetoProblem& pp,
                       const Archive& a, const ParetoOptions& o);
}  // namespace

ParetoFront RunPareto(const SimulationTuningProblem& problem, const ParetoOptions& options,
                      const ParetoProgressFn& progress) {
  std::string err;
  if (!options.IsValid(&err)) throw InputError(err);
  const auto t0 = std::chrono::steady_clock::now();
  const ParetoProblem pp(problem);
  const long P = options.Population();
  const long G = (options.budget - P) / P;
  Archive a;
  a.problem = &pp;  // whole batches: the inner problem's evaluator (threads, lanes)
  a.options = &options;
  a.K = pp.num_objectives();
  a.budget = options.budget;
  a.progress = progress;
  a.lb = pp.lower_bounds();
  a.ub = pp.upper_bounds();
  const auto seed32 = static_cast<unsigned>(options.seed ^ (options.seed >> 32));
  long generations = 0;
  try {
    pagmo::problem prob{Udp{&a}};
    pagmo::population pop{prob, 0u, seed32};
    // Initial population: the paper's gains, then uniform points (53-bit doubles).
    std::mt19937_64 rng(options.seed);
    std::vector<double> x0 = problem.setup().space.Encode(problem.setup().space.base());
    pagmo::vector_double flat = x0;
    for (long i = 1; i < P; ++i)
      for (std::size_t j = 0; j < x0.size(); ++j)
        flat.push_back(a.lb[j] +
                       static_cast<double>(rng() >> 11) * 0x1.0p-53 * (a.ub[j] - a.lb[j]));
    const pagmo::vector_double f = a.Batch(flat);
    for (long i = 0; i < P; ++i)
      pop.push_back(pagmo::vector_double(flat.begin() + i * static_cast<long>(x0.size()),
                                         flat.begin() + (i + 1) * static_cast<long>(x0.size())),
                    pagmo::vector_double(f.begin() + i * static_cast<long>(a.K),
                                         f.begin() + (i + 1) * static_cast<long>(a.K)));
    pagmo::algorithm algo = MakeAlgorithm(FindAlgo(options.algorithm), x0.size(), P, seed32);
    for (; generations < G; ++generations) pop = algo.evolve(pop);
  } catch (const StopEvolve&) {
    // a guard only: the schedule above never passes the budget
  }
  ParetoFront front = BuildFront(problem, pp, a, options);
  front.run.population = P;
  front.run.generations = generations;
  front.run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return front;
}

namespace {

// What the front is of: objectives, raw columns, the paper's values, free parameters, run.
ParetoFront DescribeFront(const SimulationTuningProblem& problem, const ParetoProblem& pp,
                          const Archive& a, const ParetoOptions& o) {
  const ParameterSpace& space = problem.setup().space;
  const auto& groups = problem.groups();
  const auto& paper = problem.paper_group_metrics();
  const auto& d = problem.group_durations();
  ParetoFront front;
  front.objectives = pp.objectives();
  for (const ScenarioGroup& g : groups) front.groups.push_back(g.name);
  for (std::size_t g = 0; g < groups.size(); ++g)
    for (const std::string& m : front.objectives) {
      front.raw_columns.push_back(RawColumnName(groups[g].name, m, groups.size() > 1));
      front.paper_raw.push_back(paper[g].Get(m, d[g]));
    }
  const std::vector<double> paper_values = space.Values(space.base());
  const std::vector<double> paper_unit = space.Encode(space.base());
  for (std::size_t i = 0; i < space.dim(); ++i) {
    const FreeParameter& fp = space.parameters()[i];
    const ParameterInfo* info = FindParameter(fp.name);
    front.free.push_back({fp.name, info ? std::string(info->path) : fp.name, fp.lo, fp.hi,
                          ToString(fp.scale), paper_values[i], paper_unit[i]});
  }
  for (const MetricConstraint& c : problem.setup().cost.constraints)
    front.constraints.push_back(c.ToString());
  front.run.algorithm = o.algorithm;
  front.run.budget = o.budget;
  front.run.seed = o.seed;
  front.run.threads = o.threads;
  front.run.evaluations = static_cast<long>(a.evals.size());
  front.scenarios = problem.setup().scenarios;
  front.sim = problem.setup().sim;
  return front;
}

// The non-dominated feasible evaluations as points, sorted by the first ratio, then index.
void AddPoints(const SimulationTuningProblem& problem, const Archive& a, ParetoFront* front) {
  const std::size_t K = front->objectives.size(), G = problem.groups().size();
  const ParameterSpace& space = problem.setup().space;
  std::vector<std::size_t> feasible;
  std::vector<std::vector<double>> ratios;
  for (std::size_t i = 0; i < a.evals.size(); ++i) {
    const ProblemEvaluation& e = a.evals[i];
    if (!e.ok) {
      ++front->run.failures[e.failure];
    } else if (!e.Feasible(kConstraintTol)) {
      ++front->run.infeasible;
    } else {
      feasible.push_back(i);
      ratios.emplace_back(e.extras.begin(), e.extras.begin() + static_cast<long>(K));
    }
  }
  front->run.feasible = static_cast<long>(feasible.size());
  std::vector<std::size_t> nd = NonDominated(ratios);
  std::stable_sort(nd.begin(), nd.end(),
                   [&](std::size_t x, std::size_t y) { return ratios[x][0] < ratios[y][0]; });
  const std::vector<std::string> cnames = problem.constraint_names();
  const auto& cons = problem.setup().cost.constraints;
  for (std::size_t j : nd) {
    const std::size_t i = feasible[j];
    const ProblemEvaluation& e = a.evals[i];
    ParetoPoint p;
    p.evaluation = static_cast<long>(i);
    p.gains = space.Decode(a.xs[i]);
    p.ratio = ratios[j];
    p.raw.assign(e.extras.begin() + static_cast<long>(K),
                 e.extras.begin() + static_cast<long>(K + K * G));
    p.free_values = space.Values(p.gains);
    p.free_unit = a.xs[i];
    for (std::size_t c = 0; c < cons.size(); ++c)
      for (std::size_t g = 0; g < G; ++g) {
        const std::size_t at = c * G + g;
        const double value = e.extras[K + K * G + at];
        const double limit = ConstraintLimit(cons[c], problem.paper_group_metrics()[g],
                                             problem.group_durations()[g]);
        p.constraints.push_back({cnames[at], value, limit, limit - value, e.constraints[at]});
      }
    p.dominates_paper = Dominates(p.ratio, std::vector<double>(K, 1.0));
    if (p.dominates_paper) front->dominating.push_back(front->points.size());
    front->points.push_back(std::move(p));
  }
}

// Hypervolume and knee (the knee among the points inside the reference box, else all).
void AddFiguresOfMerit(const ParetoOptions& o, ParetoFront* front) {
  const std::size_t K = front->objectives.size();
  std::vector<std::vector<double>> fr;
  for (const ParetoPoint& p : front->points) fr.push_back(p.ratio);
  front->hv_reference = o.hv_reference;
  front->hypervolume = Hypervolume(fr, std::vector<double>(K, o.hv_reference), &front->hv_points);
  front->paper_hypervolume = std::pow(o.hv_reference - 1.0, static_cast<double>(K));
  std::vector<std::size_t> region;
  for (std::size_t i = 0; i < fr.size(); ++i)
    if (std::all_of(fr[i].begin(), fr[i].end(), [&](double r) { return r < o.hv_reference; }))
      region.push_back(i);
  front->knee_region = region.empty() ? "whole front" : "reference box";
  if (region.empty()) {
    region.resize(fr.size());
    std::iota(region.begin(), region.end(), std::size_t{0});
  }
  std::vector<std::vector<double>> kf;
  for (std::size_t i : region) kf.push_back(fr[i]);
  const KneeResult knee = FindKnee(kf);
  if (knee.index) front->knee = region[*knee.index];
  front->knee_method = knee.method;
  front->knee_distance = knee.distance;
}

ParetoFront BuildFront(const SimulationTuningProblem& problem, const ParetoProblem& pp,
                       const Archive& a, const ParetoOptions& o) {
  ParetoFront front = DescribeFront(problem, pp, a, o);
  AddPoints(problem, a, &front);
  AddFiguresOfMerit(o, &front);
  return front;
}

}  // namespace

}  // namespace smctune
