#pragma once
// Pareto fronts of gain sets with pagmo2's multi-objective algorithms (`smctune pareto`).
//
// Problem. The tuning problem (tuner/tuning_problem.hpp: scenarios or ensemble groups, free gains
// in the unit cube, metric constraints) with its cost terms read as K >= 2 separate objectives,
// each normalised by the paper's gains (results/pareto.hpp: ratio_k, the paper at 1).
//
// Constraints. None of pagmo's multi-objective algorithms (nsga2, moead, nspso in 2.18) takes
// constraints, so the search sees the penalty form shared with the single-objective back-ends
// (PenaltyValue, tuner/backends.hpp) added to every objective:
//     f_k = ratio_k + penalty_mu * sum_i max(0, g_i)^2,   f_k = failure_value for a failure
// and the front is FILTERED: it is the non-dominated set of every feasible evaluation of the run
// (ok, every g_i <= kConstraintTol), not the final population, so an infeasible or failed point
// never enters it and a good point found early and later lost by the population is kept.
// Points with identical ratio vectors enter once (the earliest evaluation).
//
// Dominance (minimisation): a dominates b iff a_k <= b_k for every k and a_k < b_k for one.
//
// Hypervolume: pagmo::hypervolume of the front's ratio vectors against the reference point
// (1.1, ..., 1.1); points not strictly inside the box [.., 1.1)^K add nothing and are left out
// (pagmo refuses them). The paper's point alone has 0.1^K.
//
// Knee (FindKnee): on the front's ratio vectors, with z the ideal point (component-wise minimum).
// The extreme point of axis k minimises the achievement scalarising function
// max_j (f_j - z_j) / w_j with w_k = 1 and w_j = 1e-6 for j != k (ties: the lowest index), the
// point nearest the axis through z (the extreme points of NSGA-III's normalisation, Deb and Jain
// 2014); with two objectives these are the two ends of the front. The hyperplane H through the
// K extreme points has unit normal n oriented so that z lies on its positive side; the knee is
// the point of largest signed distance n . (p - e_1) to H (ties: lowest index): the point that
// bulges most towards the ideal point (an extreme point has distance 0). Degenerate cases:
//   - no point: no knee (method "none");
//   - one point: that point (method "single");
//   - the extreme points do not span a hyperplane (fewer than K distinct extremes, or affinely
//     dependent: singular value of the edge matrix below 1e-12 of the largest), or z lies on H:
//     the point nearest z in objectives scaled by their range over the front (an objective with
//     zero range is left out), ties lowest index (method "ideal-distance").
// RunPareto applies FindKnee to the front points inside the hypervolume's reference box (every
// ratio < 1.1: at most 10% worse than the paper's gains in any objective), or to the whole front
// when the box holds none. A front spans orders of magnitude (IAE from 0.64x to 109x the
// paper's on paper-4.1, where effort is halved by barely controlling); through such extremes
// the hyperplane describes the extremes, not the trade-off near the paper's gains.

#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "results/pareto.hpp"
#include "tuner/problem.hpp"
#include "tuner/tuning_problem.hpp"

namespace smctune {

/// a dominates b (minimisation, same size).
bool Dominates(const std::vector<double>& a, const std::vector<double>& b);
/// Indices of the non-dominated points, ascending; of identical points only the first.
std::vector<std::size_t> NonDominated(const std::vector<std::vector<double>>& f);
/// pagmo::hypervolume of the points strictly inside [-inf, reference)^K (others dropped; 0 if
/// none); points and reference of one size K >= 2.
double Hypervolume(const std::vector<std::vector<double>>& f, const std::vector<double>& reference,
                   long* used = nullptr);

struct KneeResult {
  std::optional<std::size_t> index;
  std::string method;     ///< "hyperplane", "ideal-distance", "single", "none"
  double distance = 0.0;  ///< signed distance to H (hyperplane) or to z (ideal-distance)
};
KneeResult FindKnee(const std::vector<std::vector<double>>& f);

struct ParetoOptions {
  /// pagmo:nsga2 (default), pagmo:moead, pagmo:nspso.
  std::string algorithm = "pagmo:nsga2";
  long budget = 3000;  ///< evaluations, >= 2 populations
  unsigned long long seed = 1;
  int threads = 2;      ///< threads the runs of a batch go to (the inner problem's evaluator), >= 1
  long population = 0;  ///< 0: the smallest multiple of 4 >= sqrt(budget), at least 8
  double penalty_mu = 1e3;
  double failure_value = 1e6;
  double hv_reference = 1.1;
  bool IsValid(std::string* error) const;
  /// Population actually used (nsga2 needs a multiple of 4, moead more than 1 neighbour).
  long Population() const;
};

/// Names accepted by ParetoOptions::algorithm.
const std::vector<std::string>& ParetoAlgorithmNames();

/// The tuning problem's objectives as a Problem: cost = the sum of the ratios, constraints the
/// tuning problem's, extras = the K ratios, then the raw values (group-major, G * K). A batch's
/// runs go to the inner problem's evaluator together (threads, lanes).
class ParetoProblem final : public Problem {
 public:
  /// The objectives are inner's cost terms (their weights are ignored); throws InputError if
  /// there are fewer than 2.
  explicit ParetoProblem(const SimulationTuningProblem& inner);
  std::size_t dim() const override { return inner_.dim(); }
  std::vector<double> lower_bounds() const override { return inner_.lower_bounds(); }
  std::vector<double> upper_bounds() const override { return inner_.upper_bounds(); }
  std::size_t num_constraints() const override { return inner_.num_constraints(); }
  std::vector<std::string> extra_names() const override;
  /// EvaluateBatch({u})[0].
  ProblemEvaluation Evaluate(const std::vector<double>& u) const override;
  /// Every candidate's runs as one batch of the inner problem (SimulationTuningProblem::
  /// RunBatch: its evaluator's threads, ranks and lanes), then each candidate's objectives.
  std::vector<ProblemEvaluation> EvaluateBatch(
      const std::vector<std::vector<double>>& us) const override;
  std::size_t num_objectives() const { return objectives_.size(); }
  const std::vector<std::string>& objectives() const { return objectives_; }
  const SimulationTuningProblem& inner() const { return inner_; }

 private:
  const SimulationTuningProblem& inner_;
  std::vector<std::string> objectives_;
};

/// Called after every batch: evaluations done, budget.
using ParetoProgressFn = std::function<void(long, long)>;

/// Runs the algorithm from a population of the paper's gains and seeded uniform points, and
/// builds the front (filtered, sorted, hypervolume, knee, dominance). Deterministic: same seed,
/// same front, for any thread count. Throws InputError for invalid options.
ParetoFront RunPareto(const SimulationTuningProblem& problem, const ParetoOptions& options,
                      const ParetoProgressFn& progress = {});

}  // namespace smctune
