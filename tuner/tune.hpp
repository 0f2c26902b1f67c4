#pragma once
// The tuning run: a pipeline of stages (e.g. GN_CRS2_LM then LN_BOBYQA) executed from several
// independent starts, on a pool of threads, under an evaluation budget and/or wall time.
//
//  - Start 0 begins at the base (paper) gains; start s > 0 at a point drawn uniformly in the
//    unit cube from a generator seeded by (seed, s). Each stage starts from the best point of
//    the previous stage. Stage seeds derive from (seed, start, stage).
//  - Every candidate that becomes the best so far of its start (feasible, lower cost) is checked
//    for integrator validity (objectives/checks.hpp) before it is accepted; one that fails is
//    counted as an integrator artefact and the start keeps its previous best.
//  - Starts are independent and each runs on one thread, so the result is identical for any
//    number of threads with the same seed; the problem's evaluator (TuningSetup::evaluator:
//    threads or MPI ranks) runs the (candidate, scenario) simulations of each evaluation and of
//    each batch (Problem::EvaluateBatch, a pagmo generation), and batch_threads, for any
//    problem, the candidates of one batch. The final
//    set is the lowest-cost accepted one (ties: lowest start index).
//  - Stopping (Ctrl-C, via the stop flag) ends every stage cleanly; the best accepted set so far
//    is returned.

#include <atomic>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "objectives/checks.hpp"
#include "tuner/problem.hpp"
#include "tuner/tuning_problem.hpp"

namespace smctune {

struct PipelineStage {
  std::string algorithm;
  long budget = 0;  ///< evaluations for this stage per start; 0: an equal share of the rest
};
/// "GN_CRS2_LM,LN_BOBYQA" or with explicit budgets "GN_CRS2_LM@1500,LN_BOBYQA@500".
/// Throws InputError for an unknown algorithm (listing the valid ones) or a bad budget.
std::vector<PipelineStage> ParsePipeline(const std::string& text);

/// Limits of one run: the history of every evaluation is kept in memory (a few hundred bytes
/// each), and a thread per start.
inline constexpr long kMaxTuneBudget = 1000000;
inline constexpr int kMaxTuneThreads = 256;

struct TuneOptions {
  std::vector<PipelineStage> pipeline;  ///< at least one stage
  long budget = 3000;  ///< evaluations over all starts (checks not included), 1 .. kMaxTuneBudget
  double max_seconds = 0.0;  ///< wall time over the whole run, 0: none
  unsigned long long seed = 1;
  int starts = 2;   ///< independent starts, 1 .. budget
  int threads = 1;  ///< 1 .. kMaxTuneThreads
  /// Threads per start for the candidates of one batch (a pagmo generation), >= 1; > 1 wraps
  /// the problem in BatchedProblem (tuner/batch_evaluator.hpp), so each candidate's Evaluate is
  /// one work item; the result is identical for any value. 1: batches go whole to the problem's
  /// EvaluateBatch (what `smctune tune` uses: its --batch-threads sets TuningSetup::evaluator).
  /// Not part of `threads`.
  int batch_threads = 1;
  double validity_tol = 0.01;  ///< relative tolerance of the integrator-validity check
  double xtol_rel = 1e-6, ftol_rel = 1e-8;
  bool IsValid(std::string* error) const;
};

struct HistoryRow {
  int start = 0;
  int stage = 0;
  long index = 0;              ///< evaluation index within the start
  std::vector<double> values;  ///< free parameters in gain units
  ProblemEvaluation eval;
  bool accepted_best = false;  ///< became the start's accepted best at its stage's end
  bool artefact = false;       ///< was checked at its stage's end and failed the validity check
  double wall_seconds = 0.0;   ///< since the start of the run (differs between runs)
};

struct StartSummary {
  int start = 0;
  std::vector<StageResult> stages;
  long evaluations = 0;
  bool found = false;
  std::vector<double> best_u;
  double best_cost = 0.0;
  std::optional<double> start_cost;  ///< start 0's point, when it was feasible and valid
};

struct TuneResult {
  bool found = false;  ///< a feasible, valid set was found
  bool interrupted = false;
  bool start_feasible = false;     ///< the base (or warm-start) gains were feasible and valid
  bool improved_on_start = false;  ///< the result is better than the start point
  ControllerConfig best;           ///< the tuned set (the base gains if !found)
  CandidateResult tuned;           ///< its runs
  CandidateResult paper;           ///< the base gains' runs
  ValidityReport validity;         ///< of the returned set
  JacobianReport jacobian;
  std::vector<SensitivityEntry> sensitivity;  ///< tuned set at Ts/2
  std::vector<SensitivityEntry> paper_sensitivity;
  long evaluations = 0;
  long check_simulations = 0;  ///< validity re-simulations of best-so-far candidates
  long artefacts = 0;
  std::map<std::string, long> failures;  ///< typed failures by kind
  double seconds = 0.0;
  std::vector<StartSummary> starts;
  std::vector<HistoryRow> history;  ///< ordered by (start, index)
};

/// Progress callback: evaluations so far, total budget, best cost so far (NaN if none).
using ProgressFn = std::function<void(long, long, double)>;

/// `evaluator`, when given, answers the back-ends' evaluations instead of `problem` (e.g. a
/// CachedProblem over a study store); it must describe the same problem.
TuneResult RunTune(const SimulationTuningProblem& problem, const TuneOptions& options,
                   const std::atomic<bool>* stop = nullptr, const ProgressFn& progress = {},
                   const Problem* evaluator = nullptr);

}  // namespace smctune
