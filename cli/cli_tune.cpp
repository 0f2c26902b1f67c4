// `smctune tune`: runs the tuning problem (cli_tune_problem.cpp) into a study folder.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string_view>
#include <thread>
#include <unordered_set>
#include <variant>

#include "cli/cli.hpp"
#include "cli/cli_sample.hpp"
#include "cli/mpi.hpp"
#include "cli/slow_phase.hpp"
#include "cli/study_dir.hpp"
#include "core/math.hpp"
#include "results/compare_report.hpp"
#include "results/ensemble.hpp"
#include "results/json_io.hpp"
#include "results/run_io.hpp"
#include "tuner/robustness.hpp"
#include "tuner/study_store.hpp"
#include "tuner/tune.hpp"
#include "tuner/tune_report.hpp"
#include "tuner/tuning_problem.hpp"

namespace smctune {

namespace {

// The only process-wide state: set by SIGINT or SIGTERM (what `timeout` and batch schedulers
// send), polled by the tuner between evaluations.
std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};
extern "C" void OnStopSignal(int sig) {
  g_signal.store(sig);
  g_interrupted.store(true);
}

// tuning.ensemble of gains.json: what the set was tuned on, so that `validate` can refuse an
// overlap with the training range and anyone can redraw the same samples.
Json EnsembleAnnotation(const TuneArgs& a, const Ensemble& e) {
  const Json contents = ReadJsonFile(*a.ensemble);
  Json j;
  j["file"] = *a.ensemble;
  j["fnv1a64"] = EnsembleContentHash(contents);  // what validate tells ensembles apart by
  j["contents"] = contents;
  j["seed"] = e.seed;
  j["train"] = {{"first", a.train_first}, {"samples", a.train}};
  j["aggregate"] = a.aggregate;
  j["max_failure_rate"] = a.max_failure_rate;
  return j;
}

// The study's store in dir: a new study's command and inputs recorded, the status "running".
std::unique_ptr<StudyStore> OpenStudyStore(const TuneArgs& a, bool resume, const StudyDir& dir,
                                           const std::string& inputs) {
  std::unique_ptr<StudyStore> store;
  try {
    store = std::make_unique<StudyStore>(dir.store_path());
    if (!resume) {
      store->SetMeta("command", Json(RecordedCommand(a.command)).dump());
      store->SetMeta("inputs", inputs);
    }
    store->SetMeta("status", "running");
  } catch (const InputError& e) {
    if (resume) throw;
    // A new study whose first records could not be written (the disk full) holds nothing a
    // resume could use: DIR.partial goes, and the line says the study can simply be run again.
    store.reset();
    std::error_code ec;
    std::filesystem::remove_all(dir.work, ec);
    throw InputError(std::string(e.what()) + "; nothing was recorded (" + dir.work +
                     " removed): run the study again once the store can be written");
  }
  return store;
}

TuneProvenance MakeProvenance(const TuneArgs& a, const SimulationTuningProblem& problem,
                              const BatchEvaluator& evaluator) {
  TuneProvenance prov;
  prov.pipeline = a.algorithm;
  prov.objective = problem.setup().cost.ObjectiveString();
  for (const auto& c : problem.setup().cost.constraints) prov.constraints.push_back(c.ToString());
  prov.seed = a.seed;
  prov.threads = a.threads;
  prov.batch_threads = a.ResolvedBatchThreads();
  prov.lanes = evaluator.lanes();
  prov.mpi_ranks = MpiSize();
  prov.starts = a.starts;
  prov.budget = a.budget;
  prov.max_seconds = a.max_seconds;
  return prov;
}

// SIGINT and SIGTERM stop the run; the guard restores the previous handlers on every exit.
struct StopSignalGuard {
  void (*previous_int)(int) = std::signal(SIGINT, OnStopSignal);
  void (*previous_term)(int) = std::signal(SIGTERM, OnStopSignal);
  ~StopSignalGuard() {
    std::signal(SIGINT, previous_int);
    std::signal(SIGTERM, previous_term);
  }
};

// The progress line on err: rewritten in place on a terminal, else a line every tenth of the
// budget and every new best.
ProgressFn MakeProgress(std::ostream& err, bool tty) {
  struct State {
    long last_logged = -1;
    double last_best = std::numeric_limits<double>::quiet_NaN();
    std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  };
  const auto state = std::make_shared<State>();
  return [&err, tty, state](long done, long total, double best) {
    long& last_logged = state->last_logged;
    double& last_best = state->last_best;
    const double el =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - state->t0).count();
    const double eta = done > 0 ? el * (static_cast<double>(total) / done - 1.0) : 0.0;
    char line[160];
    std::snprintf(
        line, sizeof line, "[tune] %ld/%ld evaluations  best cost %s  %.0f s elapsed  ETA %.0f s",
        done, total, std::isnan(best) ? "-" : std::to_string(best).c_str(), el, std::max(0.0, eta));
    if (tty) {
      err << "\r" << line << "   " << std::flush;
    } else if (done / std::max(1L, total / 10) != last_logged ||
               (!std::isnan(best) && !(best == last_best))) {
      // Every tenth of the budget, and every new best: the last line shows the best cost the
      // summary reports.
      last_logged = done / std::max(1L, total / 10);
      err << line << "\n";
    }
    last_best = best;
  };
}

void PrintHeader(const TuneArgs& a, const SimulationTuningProblem& problem, std::ostream& err) {
  err << "[tune] " << problem.setup().space.base().name << " (reference filter "
      << ToString(problem.setup().space.base().reference_filter) << "), " << problem.dim()
      << " free parameters, " << problem.setup().scenarios.size() << " scenario(s), pipeline "
      << a.algorithm << ", budget " << a.budget << ", " << a.starts << " start(s) on " << a.threads
      << " thread(s)"
      << (MpiSize() > 1 ? " x " + std::to_string(MpiSize()) + " MPI ranks" : std::string())
      << "; paper cost " << problem.paper_cost() << "\n";
}

// The annotation's ensemble entry and the robustness check of the best set, into gains.
void AddChecks(const TuneArgs& a, const SimulationTuningProblem& problem, const TuneResult& r,
               Json* gains_json, std::ostream& err) {
  Json& gains = *gains_json;
  // The ensemble is read once here for the annotation and the robustness check's base.
  const std::optional<Ensemble> ensemble =
      a.ensemble ? std::optional<Ensemble>(LoadEnsembleFile(*a.ensemble)) : std::nullopt;
  if (ensemble) gains[kGainSetAnnotationKey]["ensemble"] = EnsembleAnnotation(a, *ensemble);
  // The robustness check (tuner/robustness.hpp) on the base of what was tuned.
  const Scenario robust_base = a.ensemble && a.scenarios.empty()
                                   ? ScenarioFromJson(ensemble->base)
                                   : problem.setup().scenarios.front();
  const ControllerConfig paper = PaperSetFor(r.best);
  const RobustnessOptions robust_options = RobustnessLimitsFrom(problem.setup().cost.constraints);
  const RobustnessReport robust =
      CheckRobustness(r.best, paper, robust_base, problem.setup().sim, robust_options);
  gains[kGainSetAnnotationKey]["checks"]["robustness"] = RobustnessJson(robust, robust_options);
  gains[kGainSetAnnotationKey]["fragile"] = robust.fragile;
  err << (robust.fragile
              ? "[tune] FRAGILE: " + robust.reason
              : "[tune] robustness: p90 IAE " +
                    FormatNumber("%.3g", robust.tuned_p90_iae / robust.paper_p90_iae) +
                    "x, p90 effort " +
                    FormatNumber("%.3g", robust.tuned_p90_effort / robust.paper_p90_effort) +
                    "x the paper's on the +-20% plant mismatch ensemble")
      << "\n";
}

// gains.json, history.csv and per-sample.csv into DIR.partial, the store closed, then
// DIR.partial renamed to DIR.
void WriteOutputs(const SimulationTuningProblem& problem, const TuneResult& r, const Json& gains,
                  std::unique_ptr<StudyStore>& store, const StudyDir& dir) {
  store->Flush();
  store->SetMeta("status", r.interrupted ? "interrupted" : "done");
  WriteFileAtomic(dir.work + "/gains.json", gains.dump(2) + "\n");
  // history.csv is the export of the store's history table (one source of truth).
  store->SetHistory(HistoryOf(problem, r));
  WriteFileAtomic(dir.work + "/history.csv", HistoryCsv(store->GetHistory()));
  WriteFileAtomic(dir.work + "/per-sample.csv", TunePerSampleCsv(problem, r));
  store.reset();  // closes the database (and checkpoints its WAL) before the rename
  dir.Commit();
}

}  // namespace

int RunTuneCommand(const TuneArgs& given, std::ostream& out, std::ostream& err) {
  // --resume DIR: the study's own command, replayed against its store (tuner/study_store.hpp).
  // Under MPI every rank builds the same problem from the same command line (cli/mpi.hpp); an
  // input error on any rank stops every rank before anything is created.
  std::optional<TuneArgs> args;
  std::optional<TuneOptions> options;
  std::optional<SimulationTuningProblem> made;
  std::shared_ptr<const BatchEvaluator> evaluator;
  SetUpOnEveryRank("the tuning problem", [&] {
    args.emplace(given.resume ? ResumedTuneArgs(*given.resume) : given);
    options.emplace(MakeTuneOptions(*args));
    evaluator = MakeCommandEvaluator(args->ResolvedBatchThreads(), LaneCount(args->lanes));
    // The set-up simulates the paper's gains on every scenario before the header can name the
    // paper's cost (a large --train takes minutes): a set-up past 2 s says so, every 10 s.
    const SlowPhaseNotice notice(MpiRank() == 0 ? &err : nullptr,
                                 "[tune] set-up: drawing the scenarios and simulating the "
                                 "paper's gains on them");
    made.emplace(MakeTuningProblem(*args, evaluator));  // validates all input
  });
  const TuneArgs& a = *args;
  const TuneOptions& opt = *options;
  const SimulationTuningProblem& problem = *made;
  if (MpiRank() != 0) {  // a server rank: answer work items until rank 0 is done
    if (const auto* mpi = dynamic_cast<const MpiBatchEvaluator*>(evaluator.get()))
      mpi->Serve(problem.SerialRange());
    return 0;
  }
  const MpiStopGuard release_servers(evaluator.get());
  const std::string inputs = StudyInputs(problem, a).dump();
  // Only now, with every input valid, is anything created: the study lives in DIR.partial
  // until it ends, then DIR.partial becomes DIR in one rename.
  StudyDir dir =
      given.resume ? ResumeStudyDir(*given.resume, inputs) : CreateStudyDir(a.out_dir, a.force);
  std::unique_ptr<StudyStore> store = OpenStudyStore(a, given.resume.has_value(), dir, inputs);
  // A failed write stops the run (the evaluations are sound; only their record failed): it
  // ends below with exit 2, leaving DIR.partial to be resumed.
  store->SetOnWriteFailure([] { g_interrupted.store(true); });
  InstallTestInterruptHook(store.get());
  const long resumed = store->loaded();
  const CachedProblem cached(problem, store.get());
  const TuneProvenance prov = MakeProvenance(a, problem, *evaluator);

  g_interrupted = false;
  g_signal = 0;
  // Kept until the last file is written: a signal during the final checks must not kill the
  // run before gains.json exists.
  const StopSignalGuard signal_guard;
  const bool tty = isatty(STDERR_FILENO);
  ProgressFn progress = MakeProgress(err, tty);
  PrintHeader(a, problem, err);
  if (resumed > 0)
    err << "[tune] resuming " << dir.final << ": " << resumed << " stored evaluations\n";
  TuneResult r = RunTune(problem, opt, &g_interrupted, progress, &cached);
  if (tty) err << "\n";
  if (const auto failure = store->write_failure())
    throw InputError(*failure + "; the study so far is in " + dir.work + ": --resume " + dir.final +
                     " continues it");
  if (const int sig = TestFinalSignal()) std::raise(sig);  // a test stands for a late signal
  if (r.interrupted) err << "[tune] interrupted: writing the best valid set so far\n";
  Json gains = TuneResultJson(problem, opt, prov, r);
  AddChecks(a, problem, r, &gains, err);
  gains[kGainSetAnnotationKey]["provenance"]["resumed_evaluations"] = resumed;
  gains[kGainSetAnnotationKey]["provenance"]["store_hits"] = cached.hits();
  gains[kGainSetAnnotationKey]["provenance"]["simulated_evaluations"] = cached.misses();
  WriteOutputs(problem, r, gains, store, dir);
  out << TuneResultMarkdown(problem, r);
  out << "\nwrote " << dir.final << "/gains.json, history.csv, per-sample.csv and study.db\n";
  // A signal after the run ended (in the final checks) stops nothing: the outputs are whole,
  // and the exit code still says that a stop was asked for.
  if (!r.interrupted && g_signal.load() == 0) return 0;
  return g_signal.load() == SIGTERM ? 143 : 130;
}

}  // namespace smctune
