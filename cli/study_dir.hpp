#pragma once
// Output folders of a study (`smctune tune`): a run's files appear together or not at all.
//
//  - The study works in the sibling folder DIR.partial (its store study.db is written there as
//    the run goes); when the run ends, cleanly or by SIGINT/SIGTERM, its outputs are written
//    there too and DIR.partial is renamed to DIR in one step.
//  - DIR.partial is created only after every input has been validated, so bad input creates
//    nothing.
//  - A DIR that is not empty (another run's outputs, or anything else) is refused unless
//    --force, which replaces it whole when the new run ends; a DIR.partial left by a killed run
//    is refused unless --force (which discards it) or --resume DIR (which continues it).

#include <string>

#include "cli/cli.hpp"
#include "results/json_io.hpp"

namespace smctune {

class SimulationTuningProblem;
class StudyStore;

struct StudyDir {
  std::string final;  ///< DIR
  std::string work;   ///< DIR.partial
  bool replace = false;
  std::string store_path() const { return work + "/study.db"; }
  /// Renames work to final (replacing final when `replace`). Throws InputError on failure.
  void Commit() const;
};

/// For a new study into `out`. Throws InputError (nothing created) if `out` is not empty and
/// !force, or a DIR.partial exists and !force.
StudyDir CreateStudyDir(const std::string& out, bool force);
/// For `--resume dir`: the study's folder (DIR.partial of a killed run, or DIR of a run that was
/// stopped by a signal or has ended), whose recorded inputs must equal `inputs`.
StudyDir ResumeStudyDir(const std::string& dir, const std::string& inputs);
/// The tune arguments recorded in the study in `dir`, with `out_dir` = dir.
TuneArgs ResumedTuneArgs(const std::string& dir);
/// The resolved inputs of a study (scenarios, base gain set, free parameters and bounds, cost,
/// pipeline, budget, seed, starts): what must not change between a run and its resumption.
Json StudyInputs(const SimulationTuningProblem& problem, const TuneArgs& a);
/// Test hook, from the environment: SMCTUNE_TEST_INTERRUPT="INT|TERM|KILL:N[:flush]" raises that
/// signal once N new evaluations have been recorded in this process (flushing them first with
/// ":flush"), to interrupt a study at a deterministic point. Unset: nothing.
void InstallTestInterruptHook(StudyStore* store);

}  // namespace smctune
