#pragma once
// `smctune validate`: gain sets against the paper's gains on held-out ensemble samples.
//
//   smctune validate --gains A.json [--gains B.json ...] --ensemble E.json [--first K]
//                    --samples M [--threads N] [--allow-overlap] [--out DIR]
//
// Every set and the paper set of its controller (the Table 2 preset, one per distinct
// controller) are simulated on samples K..K+M-1 (RK4, one step per control period, no
// trajectories), on N threads; results are collected by index, so they do not depend on N.
// DIR/validation.json, DIR/samples.csv and DIR/report.md are written (results/validation.hpp),
// and the figures in DIR/plots/ (results/validation_plots.hpp).
// A set whose gain-set file records a training range (tuning.ensemble.train) that overlaps
// K..K+M-1 is refused unless --allow-overlap. Every sample is drawn and validated before the
// output directory is touched; bad input throws InputError (exit code 2) and writes nothing.

#include <iosfwd>
#include <string>
#include <vector>

#include "results/validation.hpp"
#include "tuner/batch_evaluator.hpp"

namespace smctune {

inline constexpr int kMaxValidateThreads = 256;

struct ValidateArgs {
  std::vector<std::string> gains_files;  ///< at least one
  std::string ensemble;                  ///< required
  long long first = 0;                   ///< >= 0
  long long samples = 0;                 ///< 1 .. kMaxEnsembleSamples, required
  int threads = 2;                       ///< 1 .. kMaxValidateThreads
  std::string lanes = "on";              ///< --lanes on|off (AddLanesOption)
  bool allow_overlap = false;
  /// --constraint: limits every set's verdict judges on the held-out p90 (results/verdict_rule.hpp)
  std::vector<std::string> constraints;
  std::string out_dir = "out/validate";
  bool force = false;  ///< replace a non-empty out_dir (cli/study_dir.hpp)
};

/// Loads the sets and the ensemble, checks the ranges and draws every sample (no simulation,
/// nothing written). scenarios receives the drawn scenarios, one per sample.
ValidationData PrepareValidation(const ValidateArgs& a, std::vector<Scenario>* scenarios);
/// Simulates every (sample, set) pair into d.runs: item s * K + k of one serialised batch
/// (set s, sample k of K), so an MPI evaluator (cli/mpi.hpp) spreads them over ranks and
/// consecutive items fill the lanes. Identical results for every evaluator.
void RunValidationSimulations(ValidationData& d, const std::vector<Scenario>& scenarios,
                              const BatchEvaluator& evaluator);
/// The same on `threads` threads.
void RunValidationSimulations(ValidationData& d, const std::vector<Scenario>& scenarios,
                              int threads);
/// Runs `validate`. Returns 0, or 1 if gnuplot failed on a figure (everything else is written).
/// Throws InputError for bad input, before writing anything.
int RunValidateCommand(const ValidateArgs& a, std::ostream& out, std::ostream& err);

}  // namespace smctune
