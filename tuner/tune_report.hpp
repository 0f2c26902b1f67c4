#pragma once
// What `smctune tune` writes:
//   gains.json  - the tuned gain set (replayable with `simulate --gains`), plus a "tuning"
//                 annotation: metrics of the tuned and the paper's gains per scenario, costs,
//                 constraint values (label, limit, value of the tuned and the paper's gains,
//                 g), the design metrics of both at the first scenario's Ts, every check with its
//                 figures (results/checks_json.hpp: the same form as comparison.json), and
//                 provenance (version, commit, algorithms and settings, seed, threads, evaluations,
//                 failures by kind, wall time);
//   history.csv - one row per evaluation: start, stage, index, free parameters, cost, feasible,
//                 outcome, metrics per scenario, accepted_best, artefact, wall_seconds (last, so
//                 that two runs compare equal apart from that column). It is the export of the
//                 study store's history table (tuner/study_store.hpp): the run's rows go into
//                 the store (HistoryOf, StudyStore::SetHistory) and the file is
//                 HistoryCsv(store.GetHistory()).
//   per-sample.csv - the paper's and the tuned gains' metrics on every scenario
//                 (TunePerSampleCsv); the terminal summary shows each group's aggregate.

#include <string>

#include "results/json_io.hpp"
#include "tuner/study_store.hpp"
#include "tuner/tune.hpp"

namespace smctune {

struct TuneProvenance {
  std::string pipeline;  ///< as given
  std::string objective;
  std::vector<std::string> constraints;
  unsigned long long seed = 1;
  int threads = 1;
  int batch_threads = 1;  ///< threads per start for the simulations of an evaluation
  int lanes = 1;          ///< runs simulated together on SIMD lanes (BatchEvaluator::lanes())
  int mpi_ranks = 1;      ///< processes the work items were spread over (cli/mpi.hpp)
  int starts = 1;
  long budget = 0;
  double max_seconds = 0.0;
};

Json TuneResultJson(const SimulationTuningProblem& p, const TuneOptions& o,
                    const TuneProvenance& prov, const TuneResult& r);
/// The run's history as the study store's table: column names and rows (r.history).
StudyStore::History HistoryOf(const SimulationTuningProblem& p, const TuneResult& r);
/// history.csv from a history table (doubles with %.17g, non-finite values empty).
std::string HistoryCsv(const StudyStore::History& h);
/// per-sample.csv: one row per scenario and objective or constraint metric (scenario, group,
/// metric, both outcomes, the paper's and the tuned value, ratio; a failed run's value empty).
std::string TunePerSampleCsv(const SimulationTuningProblem& p, const TuneResult& r);
/// A short human summary (Markdown) of the result for stdout: one row per metric and group (a
/// sampled ensemble's aggregate, as the cost read it).
std::string TuneResultMarkdown(const SimulationTuningProblem& p, const TuneResult& r);

}  // namespace smctune
