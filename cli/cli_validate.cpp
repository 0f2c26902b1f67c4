#include "cli/cli_validate.hpp"

#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <set>

#include "cli/cli.hpp"
#include "cli/cli_compare.hpp"
#include "cli/cli_sample.hpp"
#include "cli/mpi.hpp"
#include "cli/slow_phase.hpp"
#include "cli/study_dir.hpp"
#include "core/limits.hpp"
#include "core/math.hpp"
#include "objectives/cost.hpp"
#include "results/ensemble.hpp"
#include "results/run_io.hpp"
#include "results/validation_plots.hpp"

namespace smctune {
namespace {

std::string Range(long long first, long long n) {
  return std::to_string(first) + ".." + std::to_string(first + n - 1);
}

/// The given sets, loaded and labelled as `compare` does, with their training ranges.
std::vector<ValidationSet> LoadSets(const ValidateArgs& a) {
  CompareArgs ca;
  ca.gains_files = a.gains_files;
  ca.scenarios = {"paper-4.1"};
  const CompareData cd = PrepareCompare(ca);
  std::vector<ValidationSet> out;
  for (std::size_t i = 1; i < cd.sets.size(); ++i) {  // sets[0] is compare's paper set
    const CompareSet& cs = cd.sets[i];
    ValidationSet s;
    s.id = cs.id;
    s.label = cs.label;
    s.file = cs.file;
    s.config = cs.config;
    if (cs.tuning) ReadTrainRange(*cs.tuning, cs.file, s);
    if (cs.tuning) ReadTunedEnsemble(*cs.tuning, s);
    const Json summary = TuningSummaryJson(cs.tuning);
    if (!summary["objective_assumed"].get<bool>()) {
      s.objective = summary["objective"].get<std::string>();
      try {
        (void)ParseObjective(s.objective);
      } catch (const InputError& e) {
        throw InputError(cs.file + ": tuning.objective: " + e.what());
      }
    }                                               // named: a temporary's member would
    for (const Json& c : summary["constraints"]) {  // dangle in the range-for (C++20)
      const std::string text = c.get<std::string>();
      try {
        (void)ParseConstraint(text);
      } catch (const InputError& e) {
        throw InputError(cs.file + ": tuning.constraints: " + e.what());
      }
      s.constraints.push_back(text);
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

ValidationData PrepareValidation(const ValidateArgs& a, std::vector<Scenario>* scenarios) {
  if (a.gains_files.empty()) throw InputError("validate needs at least one --gains FILE");
  CheckSampleRange(a.first, a.samples, kMaxEnsembleSamples);
  if (a.threads < 1 || a.threads > kMaxValidateThreads)
    throw InputError("--threads = " + std::to_string(a.threads) +
                     " violates 1 <= --threads <= " + std::to_string(kMaxValidateThreads));
  for (const std::string& c : a.constraints)
    if (ParseConstraint(c).design())
      throw InputError("--constraint \"" + c +
                       "\": a design metric is a property of the gains, not of a held-out "
                       "sample; validate judges run metrics only (compare reads design metrics)");
  const std::vector<ValidationSet> given = LoadSets(a);
  const Ensemble e = LoadEnsembleFile(a.ensemble);
  const std::string hash = EnsembleContentHash(ReadJsonFile(a.ensemble));
  for (const ValidationSet& s : given) {
    // The training range is a range of this ensemble only when the set was tuned on it.
    if (!s.train_first || a.allow_overlap || TunedOnAnotherEnsemble(s, hash)) continue;
    const long long lo = std::max(a.first, *s.train_first);
    const long long hi = std::min(a.first + a.samples, *s.train_first + *s.train_samples);
    if (lo < hi)
      throw InputError(s.file + " was tuned on samples " + Range(*s.train_first, *s.train_samples) +
                       " (" + kTrainAnnotation + "), which overlaps the validation samples " +
                       Range(a.first, a.samples) +
                       "; choose another --first or pass --allow-overlap");
  }
  ValidationData d;
  d.ensemble_file = a.ensemble;
  d.units = SignalUnitsOf(e.base);
  d.ensemble_hash = hash;
  d.user_constraints = a.constraints;
  d.first = a.first;
  d.samples = a.samples;
  // One paper set per distinct (controller, reference filter), first (PaperSetFor: the set's
  // own filter on both sides); "paper" when there is only one, else named by what differs.
  std::map<std::pair<std::string, std::string>, int> paper_of;
  std::set<std::string> names, filters;
  auto key = [](const ControllerConfig& c) {
    const ControllerConfig p = PaperSetFor(c);
    return std::make_pair(p.name, ToString(p.reference_filter));
  };
  for (const ValidationSet& s : given) {
    paper_of.emplace(key(s.config), -1);
    names.insert(key(s.config).first);
    filters.insert(key(s.config).second);
  }
  for (const ValidationSet& s : given) {
    int& index = paper_of.at(key(s.config));
    if (index >= 0) continue;
    ValidationSet p;
    p.config = PaperSetFor(s.config);
    p.id = "paper";
    if (names.size() > 1) p.id += "-" + p.config.name;
    if (filters.size() > 1) p.id += "-" + ToString(p.config.reference_filter);
    p.label = p.id;
    index = static_cast<int>(d.sets.size());
    d.sets.push_back(std::move(p));
  }
  for (ValidationSet s : given) {
    s.paper_index = paper_of.at(key(s.config));
    d.sets.push_back(std::move(s));
  }
  d.seed = e.seed;
  scenarios->clear();
  for (long long i = a.first; i < a.first + a.samples; ++i) {
    EnsembleSample s = DrawSample(e, static_cast<std::uint64_t>(i));
    std::string err;
    if (!CheckRunSize(s.scenario.duration, s.scenario.sample_time, d.options.integrator, false,
                      &err))
      throw InputError("ensemble sample " + std::to_string(i) + ": " + err);
    d.drawn.push_back(std::move(s.drawn));
    scenarios->push_back(std::move(s.scenario));
  }
  return d;
}

namespace {

// Job s * K + k: set s on sample k of K (set-major, so that consecutive jobs share a
// controller structure and fill the lanes); its outcome and metrics as bytes (EncodeRun). A
// range of jobs goes to EvaluateRuns on `lanes` lanes (the same bytes for any lane count).
BatchEvaluator::SerialRangeFn ValidationRange(const ValidationData& d,
                                              const std::vector<Scenario>& scenarios, int lanes) {
  return [&d, &scenarios, lanes](const std::string&, std::size_t begin, std::size_t end) {
    const std::size_t K = scenarios.size();
    std::vector<LaneRun> runs;
    for (std::size_t job = begin; job < end; ++job)
      runs.push_back({d.sets[job / K].config, scenarios[job % K]});
    std::vector<std::string> out;
    for (const Evaluation& ev : EvaluateRuns(runs, d.options, lanes))
      out.push_back(EncodeRun(ev.sim.outcome, ev.metrics));
    return out;
  };
}

}  // namespace

void RunValidationSimulations(ValidationData& d, const std::vector<Scenario>& scenarios,
                              const BatchEvaluator& evaluator) {
  const std::size_t ns = d.sets.size(), K = scenarios.size();
  const std::vector<std::string> items =
      evaluator.RunSerialised(K * ns, "", ValidationRange(d, scenarios, evaluator.lanes()));
  d.runs.assign(K, std::vector<ValidationRun>(ns));
  for (std::size_t job = 0; job < items.size(); ++job) {
    ValidationRun& run = d.runs[job % K][job / K];
    DecodeRun(items[job], &run.outcome, &run.metrics);
    run.window_end = scenarios[job % K].duration;
  }
}

void RunValidationSimulations(ValidationData& d, const std::vector<Scenario>& scenarios,
                              int threads) {
  RunValidationSimulations(d, scenarios, *MakeBatchEvaluator(threads));
}

int RunValidateCommand(const ValidateArgs& a, std::ostream& out, std::ostream& err) {
  // Every MPI rank prepares the same samples and sets (cli/mpi.hpp); rank 0 writes.
  std::vector<Scenario> scenarios;
  std::optional<ValidationData> prepared;
  SetUpOnEveryRank("the validation", [&] { prepared.emplace(PrepareValidation(a, &scenarios)); });
  ValidationData& d = *prepared;
  const std::shared_ptr<const BatchEvaluator> evaluator =
      MakeCommandEvaluator(a.threads, LaneCount(a.lanes));
  if (MpiRank() != 0) {
    if (const auto* mpi = dynamic_cast<const MpiBatchEvaluator*>(evaluator.get()))
      mpi->Serve(ValidationRange(d, scenarios, mpi->lanes()));
    return 0;
  }
  const MpiStopGuard release_servers(evaluator.get());
  OutputRun dir(a.out_dir, a.force);  // every input is valid: only now is DIR.partial created
  const std::string plots_dir = dir.work() + "/plots";
  EnsureOutputDir(plots_dir);
  err << "[validate] " << d.sets.size() << " set(s) including the paper's on samples "
      << Range(a.first, a.samples) << ", " << a.threads << " thread(s)"
      << (MpiSize() > 1 ? " x " + std::to_string(MpiSize()) + " MPI ranks" : std::string()) << "\n";
  for (const ValidationSet& s : d.sets)
    if (TunedOnAnotherEnsemble(s, d.ensemble_hash))
      err << "[validate] " << s.label << " was tuned on another ensemble (" << s.tuned_ensemble_file
          << ", fnv1a64 " << s.tuned_ensemble_hash << ") than " << d.ensemble_file << " (fnv1a64 "
          << d.ensemble_hash << ")\n";
  {
    const SlowPhaseNotice notice(&err, "[validate] simulating " + std::to_string(d.sets.size()) +
                                           " set(s) on " + std::to_string(a.samples) +
                                           " sample(s)");
    RunValidationSimulations(d, scenarios, *evaluator);
  }
  const ValidationPlots plots = MakeValidationPlots(d);
  const PlotOutput rendered = WriteValidationPlots(plots_dir, plots, err);
  for (const std::string& f : rendered.failures) err << "[validate] " << f << "\n";
  const Json j = ValidationJson(d, ValidationPlotsJson(plots, rendered));
  WriteFileAtomic(dir.work() + "/validation.json", j.dump(2) + "\n");
  WriteFileAtomic(dir.work() + "/samples.csv", ValidationSamplesCsv(d));
  WriteFileAtomic(dir.work() + "/report.md", ValidationReportMarkdown(j));
  dir.Commit();
  out << "wrote " << dir.final() << "/report.md, " << dir.final() << "/validation.json, "
      << dir.final() << "/samples.csv and " << rendered.scripts.size() << " figure script(s) in "
      << dir.final() << "/plots";
  if (rendered.gnuplot_found) out << " (" << rendered.pngs.size() << " PNG rendered)";
  out << "\n";
  return rendered.failures.empty() ? 0 : 1;
}

}  // namespace smctune
