#pragma once
// Output folders (--out DIR of every subcommand that writes one): a run's files appear
// together or not at all.
//
//  - The run works in the sibling folder DIR.partial (a study's store study.db is written there
//    as the run goes); when the run ends (a study: cleanly or by SIGINT/SIGTERM) its outputs
//    are written there too and DIR.partial is renamed to DIR in one step.
//  - DIR.partial is created only after every input has been validated, so bad input creates
//    nothing; an unwritable DIR (under a regular file, in /proc, ...) is refused before any work.
//  - A DIR that is not empty (another run's outputs, or anything else) is refused unless
//    --force, which replaces it whole when the new run ends; a DIR.partial left by a killed run
//    is refused unless --force (which discards it) or, for a study, --resume DIR (which
//    continues it).
//  - A live folder is locked: the run holds an advisory flock on DIR.partial/smctune.lock (the
//    file holds its pid) from the moment DIR.partial exists until DIR is in place, and a
//    resume takes the lock of the folder it continues first. Another run into the same --out
//    (even with --force) and a --resume of it are refused naming that pid; the kernel releases
//    the lock when its holder dies, so a killed run's folder is taken over.
//  - CreateOutputDir is the one implementation; CreateStudyDir (tune) and OutputRun (simulate,
//    paper, compare, validate, sample) are it with their messages and clean-up.

#include <memory>
#include <string>
#include <vector>

#include "cli/cli.hpp"
#include "results/json_io.hpp"

namespace smctune {

class SimulationTuningProblem;
class StudyStore;

/// The lock of a live folder: an advisory flock(LOCK_EX) on DIR/smctune.lock, which holds the
/// holder's pid; released (the file closed) on destruction or by Release.
class FolderLock {
 public:
  /// Takes the lock of folder `dir` (creating its lock file). Throws InputError
  /// "<what>: a running smctune (pid N) is writing <dir>; ..." if a live process holds it.
  FolderLock(const std::string& dir, const std::string& what);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  /// The pid that holds the lock of `dir`, or 0 if nobody does (no lock file, or its holder
  /// died). -1: held, but the pid is unreadable.
  static long Holder(const std::string& dir);
  /// Removes the lock file, now in folder `dir`, and releases the lock.
  void Release(const std::string& dir);

 private:
  int fd_ = -1;
};

struct StudyDir {
  std::string final;  ///< DIR
  std::string work;   ///< DIR.partial
  bool replace = false;
  std::shared_ptr<FolderLock> lock;  ///< held while work (or a resumed final) is live
  std::string store_path() const { return work + "/study.db"; }
  /// Renames work to final (replacing final when `replace`), then releases the lock. Throws
  /// InputError on failure.
  void Commit() const;
};

/// Checks `out` and creates DIR.partial (removing a stale one when `force`), locked. Throws
/// InputError (nothing created) if a live run holds the lock of DIR.partial or DIR (naming its
/// pid, with or without `force`), `out` is empty or names ".", ".." or "/", exists and is not a
/// folder,
/// is not empty and !force, a DIR.partial exists and !force, or DIR.partial cannot be created
/// and written. `hint` is appended to the refusals that --force would lift (e.g. ", or --resume
/// DIR to continue the study it holds").
StudyDir CreateOutputDir(const std::string& out, bool force, const std::string& hint = "");
/// For a new study into `out`: CreateOutputDir with the --resume hints.
StudyDir CreateStudyDir(const std::string& out, bool force);

/// The output folder of one run of simulate, paper, compare, validate or sample: created by
/// CreateOutputDir, written in work(), renamed to final() by Commit(); a run that ends without
/// Commit (an exception) removes DIR.partial, so it leaves nothing behind.
class OutputRun {
 public:
  OutputRun(const std::string& out, bool force) : dir_(CreateOutputDir(out, force)) {}
  ~OutputRun();
  OutputRun(const OutputRun&) = delete;
  OutputRun& operator=(const OutputRun&) = delete;
  const std::string& work() const { return dir_.work; }
  const std::string& final() const { return dir_.final; }
  void Commit();

 private:
  StudyDir dir_;
  bool committed_ = false;
};
/// For `--resume dir`: the study's folder (DIR.partial of a killed run, or DIR of a run that was
/// stopped by a signal or has ended), locked first (refused, naming the pid, while a live run
/// holds it), whose recorded inputs must equal `inputs`.
StudyDir ResumeStudyDir(const std::string& dir, const std::string& inputs);
/// The tune arguments `args` as a study records them: the files named by --scenario, --gains
/// and --ensemble by absolute path, so that --resume works from any working directory.
std::vector<std::string> RecordedCommand(const std::vector<std::string>& args);
/// The tune arguments recorded in the study in `dir`, with `out_dir` = dir.
TuneArgs ResumedTuneArgs(const std::string& dir);
/// The resolved inputs of a study (scenarios, base gain set, free parameters and bounds, cost,
/// pipeline, budget, seed, starts): what must not change between a run and its resumption.
Json StudyInputs(const SimulationTuningProblem& problem, const TuneArgs& a);
/// Test hook, from the environment: SMCTUNE_TEST_INTERRUPT="INT|TERM|KILL:N[:flush]" raises that
/// signal once N new evaluations have been recorded in this process (flushing them first with
/// ":flush"), to interrupt a study at a deterministic point; SMCTUNE_TEST_STORE_FULL=N caps the
/// store at its size once N evaluations have been recorded (a full disk, StudyStore::SetFullHook).
/// Unset: nothing.
void InstallTestInterruptHook(StudyStore* store);
/// Test hook: SMCTUNE_TEST_INTERRUPT="INT|TERM:final" names the signal to raise once the tuning
/// run has ended, in its final checks (0 otherwise).
int TestFinalSignal();

}  // namespace smctune
