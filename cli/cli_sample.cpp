#include "cli/cli_sample.hpp"

#include <limits>
#include <ostream>

#include "cli/study_dir.hpp"
#include "core/math.hpp"

namespace smctune {

void CheckSampleRange(long long first, long long samples, long long cap) {
  if (first < 0) throw InputError("--first = " + std::to_string(first) + " violates --first >= 0");
  if (samples < 1 || samples > cap)
    throw InputError("--samples = " + std::to_string(samples) +
                     " violates 1 <= --samples <= " + std::to_string(cap));
  if (first > std::numeric_limits<long long>::max() - samples)
    throw InputError("--first = " + std::to_string(first) + " with --samples = " +
                     std::to_string(samples) + " runs past the last index 2^63 - 1");
}

Scenario ResolveEnsembleSample(const std::string& ensemble_file, long long index, const RunArgs& a,
                               Json* drawn) {
  if (index < 0)
    throw InputError("--sample = " + std::to_string(index) + " violates --sample >= 0");
  const Ensemble e = LoadEnsembleFile(ensemble_file);
  const EnsembleSample s = DrawSample(e, static_cast<std::uint64_t>(index));
  if (drawn) {
    *drawn = Json::object();
    (*drawn)["file"] = ensemble_file;
    (*drawn)["seed"] = e.seed;
    (*drawn)["index"] = s.index;
    (*drawn)["drawn"] = s.drawn;
  }
  return ApplyScenarioOverrides(s.scenario, a);
}

void RunSampleCommand(const SampleArgs& a, std::ostream& out) {
  CheckSampleRange(a.first, a.samples, kMaxEnsembleSamples);
  const Ensemble e = LoadEnsembleFile(a.ensemble);
  std::string text;
  for (long long i = a.first; i < a.first + a.samples; ++i)
    text += SampleToJson(DrawSample(e, static_cast<std::uint64_t>(i))).dump() + "\n";
  OutputRun dir(a.out_dir, a.force);  // every input is valid: only now is DIR.partial created
  WriteFileAtomic(dir.work() + "/samples.jsonl", text);
  dir.Commit();
  out << "wrote " << a.samples << " sample(s) " << a.first << ".." << a.first + a.samples - 1
      << " to " << dir.final() << "/samples.jsonl\n";
}

}  // namespace smctune
