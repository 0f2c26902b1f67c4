// `smctune tune`: builds the tuning problem from the command line and runs it.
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

double ParseBound(const std::string& text, const std::string& whole) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v))
    throw InputError("--bounds " + whole + ": \"" + text + "\" is not a finite number");
  return v;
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

}  // namespace

std::vector<std::string> SplitComma(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

int TuneArgs::ResolvedBatchThreads() const {
  if (batch_threads < 0 || batch_threads > 256)
    throw InputError("--batch-threads = " + std::to_string(batch_threads) +
                     " violates 0 <= --batch-threads <= 256 (0: the threads left over by the "
                     "starts)");
  if (batch_threads > 0) return batch_threads;
  const int s = std::max(1, starts), t = std::max(1, threads);
  return std::max(1, t / std::min(t, s));
}

std::optional<std::string> DefaultInputConstraint(const std::vector<Scenario>& scenarios) {
  if (scenarios.empty()) return std::nullopt;
  const bool pendulum = std::all_of(scenarios.begin(), scenarios.end(), [](const Scenario& s) {
    return std::holds_alternative<InvertedPendulum::Params>(s.plant);
  });
  if (pendulum) return "u_max<=50";
  double limit = 0.0;
  for (const Scenario& s : scenarios) {
    if (!std::isfinite(s.actuator.u_limit)) return std::nullopt;
    limit = std::max(limit, s.actuator.u_limit);
  }
  char buf[64];  // the shortest text that reads back as limit ("20", "12.5")
  const auto end = std::to_chars(buf, buf + sizeof buf, limit).ptr;
  return "u_max<=" + std::string(buf, end);
}

std::vector<std::string> TuneArgs::DefaultConstraints(
    const std::vector<Scenario>& scenarios) const {
  std::vector<std::string> out;
  if (auto u = DefaultInputConstraint(scenarios)) out.push_back(*u);
  if (!input_constraint_only) {
    out.push_back("tv_u<=1x");
    out.push_back("effort<=1x");
  }
  return out;
}

SimulationTuningProblem MakeTuningProblem(const TuneArgs& a,
                                          std::shared_ptr<const BatchEvaluator> evaluator) {
  RunArgs run = a.run;
  if (!run.reference_filter && !run.gains_file)
    run.reference_filter = ToString(kTuneReferenceFilter);
  const ControllerConfig base = ResolveController(run);
  std::vector<std::string> names = a.free ? SplitComma(*a.free) : ParameterSpace::DefaultFree(base);
  if (names.empty()) throw InputError("--free names no parameter");
  std::vector<FreeParameter> free;
  for (const std::string& n : names) free.push_back(ParameterSpace::DefaultBounds(n));
  for (const std::string& b : a.bounds) {
    const auto eq = b.find('=');
    if (eq == std::string::npos)
      throw InputError("--bounds " + b + " must read NAME=LO:HI[:log|:linear]");
    const std::string name = ParameterSpace::Canonical(b.substr(0, eq));
    std::vector<std::string> parts;
    std::stringstream ss(b.substr(eq + 1));
    std::string item;
    while (std::getline(ss, item, ':')) parts.push_back(item);
    if (parts.size() < 2 || parts.size() > 3)
      throw InputError("--bounds " + b + " must read NAME=LO:HI[:log|:linear]");
    auto it = std::find_if(free.begin(), free.end(),
                           [&](const FreeParameter& f) { return f.name == name; });
    if (it == free.end())
      throw InputError("--bounds " + b + ": parameter " + name + " is not free (see --free)");
    it->lo = ParseBound(parts[0], b);
    it->hi = ParseBound(parts[1], b);
    if (parts.size() == 3) {
      if (parts[2] == "log")
        it->scale = Scale::kLog;
      else if (parts[2] == "linear")
        it->scale = Scale::kLinear;
      else
        throw InputError("--bounds " + b + ": scale must be log or linear");
    }
  }
  ParameterSpace space(base, free);
  std::vector<Scenario> scenarios;
  std::vector<ScenarioGroup> groups;
  std::vector<std::string> names_given = a.scenarios;
  if (names_given.empty() && !a.ensemble) names_given = {"paper-4.1", "paper-4.2"};
  for (const std::string& s : names_given) {
    scenarios.push_back(ResolveScenario(s, run));
    groups.push_back({scenarios.back().name, scenarios.size() - 1, 1, Aggregation{}, 0.0});
  }
  if (a.ensemble) {
    CheckSampleRange(a.train_first, a.train, kMaxEnsembleSamples);
    const Ensemble e = LoadEnsembleFile(*a.ensemble);
    ScenarioGroup g{"ensemble[" + std::to_string(a.train_first) + ".." +
                        std::to_string(a.train_first + a.train - 1) + "]",
                    scenarios.size(), static_cast<std::size_t>(a.train),
                    ParseAggregation(a.aggregate), a.max_failure_rate};
    std::string err;
    if (!g.aggregate.IsValid(&err)) throw InputError("--aggregate: " + err);
    if (!(a.max_failure_rate >= 0.0 && a.max_failure_rate < 1.0))
      throw InputError("--max-failure-rate = " + FormatValue(a.max_failure_rate) +
                       " violates 0 <= rate < 1");
    for (long long i = a.train_first; i < a.train_first + a.train; ++i)
      scenarios.push_back(DrawSample(e, static_cast<std::uint64_t>(i)).scenario);
    groups.push_back(g);
  }
  if (scenarios.empty()) throw InputError("--scenario names no scenario");
  std::unordered_set<std::string_view> seen;  // linear in the number of scenarios
  for (const Scenario& sc : scenarios)
    if (!seen.insert(sc.name).second) throw InputError("scenario " + sc.name + " is given twice");
  SimOptions sim = ResolveSimOptions(run);
  sim.fail_on_b_floor = true;  // a tuned set must not lean on the b_hat floor
  CostSpec cost;
  cost.terms = ParseObjective(a.objective);
  if (!a.no_constraints) {
    const auto cons = a.constraints.empty() ? a.DefaultConstraints(scenarios) : a.constraints;
    for (const std::string& c : cons) cost.constraints.push_back(ParseConstraint(c));
  }
  TuningSetup setup{std::move(space),
                    std::move(scenarios),
                    sim,
                    cost,
                    a.stiffness_margin,
                    1,
                    1e3,
                    std::move(groups),
                    nullptr};
  // Threads beyond one per start (or --batch-threads) run the simulations of each evaluation.
  setup.scenario_threads = a.ResolvedBatchThreads();
  setup.evaluator = std::move(evaluator);
  return SimulationTuningProblem(std::move(setup));
}

TuneOptions MakeTuneOptions(const TuneArgs& a) {
  TuneOptions o;
  o.pipeline = ParsePipeline(a.algorithm);
  o.budget = a.budget;
  o.max_seconds = a.max_seconds;
  o.seed = a.seed;
  o.starts = a.starts;
  o.threads = a.threads;
  o.validity_tol = a.validity_tol;
  std::string err;
  if (!o.IsValid(&err)) throw InputError(err);
  return o;
}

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
  std::unique_ptr<StudyStore> store;
  try {
    store = std::make_unique<StudyStore>(dir.store_path());
    if (!given.resume) {
      store->SetMeta("command", Json(RecordedCommand(a.command)).dump());
      store->SetMeta("inputs", inputs);
    }
    store->SetMeta("status", "running");
  } catch (const InputError& e) {
    if (given.resume) throw;
    // A new study whose first records could not be written (the disk full) holds nothing a
    // resume could use: DIR.partial goes, and the line says the study can simply be run again.
    store.reset();
    std::error_code ec;
    std::filesystem::remove_all(dir.work, ec);
    throw InputError(std::string(e.what()) + "; nothing was recorded (" + dir.work +
                     " removed): run the study again once the store can be written");
  }
  // A failed write stops the run (the evaluations are sound; only their record failed): it
  // ends below with exit 2, leaving DIR.partial to be resumed.
  store->SetOnWriteFailure([] { g_interrupted.store(true); });
  InstallTestInterruptHook(store.get());
  const long resumed = store->loaded();
  const CachedProblem cached(problem, store.get());
  TuneProvenance prov;
  prov.pipeline = a.algorithm;
  prov.objective = problem.setup().cost.ObjectiveString();
  for (const auto& c : problem.setup().cost.constraints) prov.constraints.push_back(c.ToString());
  prov.seed = a.seed;
  prov.threads = a.threads;
  prov.batch_threads = a.ResolvedBatchThreads();
  prov.lanes = evaluator->lanes();
  prov.mpi_ranks = MpiSize();
  prov.starts = a.starts;
  prov.budget = a.budget;
  prov.max_seconds = a.max_seconds;

  g_interrupted = false;
  g_signal = 0;
  // Kept until the last file is written: a signal during the final checks must not kill the
  // run before gains.json exists (the guard restores the previous handlers on every exit).
  struct SignalGuard {
    void (*previous_int)(int) = std::signal(SIGINT, OnStopSignal);
    void (*previous_term)(int) = std::signal(SIGTERM, OnStopSignal);
    ~SignalGuard() {
      std::signal(SIGINT, previous_int);
      std::signal(SIGTERM, previous_term);
    }
  } const signal_guard;
  const bool tty = isatty(STDERR_FILENO);
  long last_logged = -1;
  double last_best = std::numeric_limits<double>::quiet_NaN();
  const auto t0 = std::chrono::steady_clock::now();
  ProgressFn progress = [&](long done, long total, double best) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
  err << "[tune] " << problem.setup().space.base().name << " (reference filter "
      << ToString(problem.setup().space.base().reference_filter) << "), " << problem.dim()
      << " free parameters, " << problem.setup().scenarios.size() << " scenario(s), pipeline "
      << a.algorithm << ", budget " << a.budget << ", " << a.starts << " start(s) on " << a.threads
      << " thread(s)"
      << (MpiSize() > 1 ? " x " + std::to_string(MpiSize()) + " MPI ranks" : std::string())
      << "; paper cost " << problem.paper_cost() << "\n";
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
  gains[kGainSetAnnotationKey]["provenance"]["resumed_evaluations"] = resumed;
  gains[kGainSetAnnotationKey]["provenance"]["store_hits"] = cached.hits();
  gains[kGainSetAnnotationKey]["provenance"]["simulated_evaluations"] = cached.misses();
  store->Flush();
  store->SetMeta("status", r.interrupted ? "interrupted" : "done");
  WriteFileAtomic(dir.work + "/gains.json", gains.dump(2) + "\n");
  // history.csv is the export of the store's history table (one source of truth).
  store->SetHistory(HistoryOf(problem, r));
  WriteFileAtomic(dir.work + "/history.csv", HistoryCsv(store->GetHistory()));
  WriteFileAtomic(dir.work + "/per-sample.csv", TunePerSampleCsv(problem, r));
  store.reset();  // closes the database (and checkpoints its WAL) before the rename
  dir.Commit();
  out << TuneResultMarkdown(problem, r);
  out << "\nwrote " << dir.final << "/gains.json, history.csv, per-sample.csv and study.db\n";
  // A signal after the run ended (in the final checks) stops nothing: the outputs are whole,
  // and the exit code still says that a stop was asked for.
  if (!r.interrupted && g_signal.load() == 0) return 0;
  return g_signal.load() == SIGTERM ? 143 : 130;
}

}  // namespace smctune
