#include "cli/cli_validate.hpp"

#include <map>
#include <ostream>

#include "cli/cli_compare.hpp"
#include "cli/cli_sample.hpp"
#include "cli/parallel.hpp"
#include "cli/study_dir.hpp"
#include "core/limits.hpp"
#include "core/math.hpp"
#include "results/ensemble.hpp"
#include "results/run_io.hpp"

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
  const std::vector<ValidationSet> given = LoadSets(a);
  for (const ValidationSet& s : given) {
    if (!s.train_first || a.allow_overlap) continue;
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
  d.first = a.first;
  d.samples = a.samples;
  // One paper set per distinct controller, first; "paper" when there is only one.
  std::map<std::string, int> paper_of;
  for (const ValidationSet& s : given) paper_of.emplace(PaperSetFor(s.config).name, -1);
  for (auto& [name, index] : paper_of) {
    ValidationSet p;
    p.config = PaperPreset(PaperControllerFromString(name));
    p.id = paper_of.size() == 1 ? "paper" : "paper-" + name;
    p.label = p.id;
    index = static_cast<int>(d.sets.size());
    d.sets.push_back(std::move(p));
  }
  for (ValidationSet s : given) {
    s.paper_index = paper_of.at(PaperSetFor(s.config).name);
    d.sets.push_back(std::move(s));
  }
  const Ensemble e = LoadEnsembleFile(a.ensemble);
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

void RunValidationSimulations(ValidationData& d, const std::vector<Scenario>& scenarios,
                              int threads) {
  const std::size_t ns = d.sets.size();
  d.runs.assign(scenarios.size(), std::vector<ValidationRun>(ns));
  ParallelFor(scenarios.size() * ns, static_cast<unsigned>(threads), [&](std::size_t job) {
    const std::size_t k = job / ns, s = job % ns;
    const Evaluation ev = Evaluate(d.sets[s].config, scenarios[k], d.options, false);
    d.runs[k][s] = {ev.sim.outcome, ev.metrics, scenarios[k].duration};
  });
}

void RunValidateCommand(const ValidateArgs& a, std::ostream& out, std::ostream& err) {
  std::vector<Scenario> scenarios;
  ValidationData d = PrepareValidation(a, &scenarios);
  OutputRun dir(a.out_dir, a.force);  // every input is valid: only now is DIR.partial created
  err << "[validate] " << d.sets.size() << " set(s) including the paper's on samples "
      << Range(a.first, a.samples) << ", " << a.threads << " thread(s)\n";
  RunValidationSimulations(d, scenarios, a.threads);
  const Json j = ValidationJson(d);
  WriteFileAtomic(dir.work() + "/validation.json", j.dump(2) + "\n");
  WriteFileAtomic(dir.work() + "/samples.csv", ValidationSamplesCsv(d));
  WriteFileAtomic(dir.work() + "/report.md", ValidationReportMarkdown(j));
  dir.Commit();
  out << "wrote " << dir.final() << "/report.md, " << dir.final() << "/validation.json and "
      << dir.final() << "/samples.csv\n";
}

}  // namespace smctune
