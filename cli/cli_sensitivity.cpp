// `smctune sensitivity`: builds the problem from the command line, runs the study, writes it.
#include "cli/cli_sensitivity.hpp"

#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <optional>
#include <ostream>
#include <sstream>

#include "cli/cli.hpp"
#include "cli/slow_phase.hpp"
#include "cli/study_dir.hpp"
#include "core/math.hpp"
#include "results/run_io.hpp"
#include "results/sensitivity_report.hpp"
#include "tuner/batch_evaluator.hpp"
#include "tuner/sensitivity.hpp"
#include "tuner/tuning_problem.hpp"

namespace smctune {

namespace {

// The set's recorded free parameters (tuning.free_parameters of a tuned set) as --free and
// --bounds of a tune command; nothing when the set has none (the structure's default set).
void FreeFromAnnotation(const std::string& file, TuneArgs* t) {
  const Json j = ReadJsonFile(file);
  if (!j.is_object() || !j.contains(kGainSetAnnotationKey)) return;
  const Json& tun = j[kGainSetAnnotationKey];
  if (!tun.is_object() || !tun.contains("free_parameters")) return;
  const Json& fp = tun["free_parameters"];
  const std::string where = file + ": tuning.free_parameters";
  if (!fp.is_array() || fp.empty()) throw InputError(where + " must be a non-empty array");
  std::string names;
  for (std::size_t i = 0; i < fp.size(); ++i) {
    const Json& p = fp[i];
    const std::string at = where + "[" + std::to_string(i) + "]";
    if (!p.is_object() || !p.contains("name") || !p["name"].is_string())
      throw InputError(at + ".name must be a string");
    const std::string name = p["name"].get<std::string>();
    names += (names.empty() ? "" : ",") + name;
    if (!p.contains("lo") || !p.contains("hi") || !p["lo"].is_number() || !p["hi"].is_number())
      throw InputError(at + ": lo and hi must be numbers");
    std::string b = name + "=" + FormatNumber("%.17g", p["lo"].get<double>()) + ":" +
                    FormatNumber("%.17g", p["hi"].get<double>());
    if (p.contains("scale") && p["scale"].is_string()) b += ":" + p["scale"].get<std::string>();
    t->bounds.push_back(b);
  }
  t->free = names;
}

}  // namespace

void AddSensitivityOptions(CLI::App* cmd, SensitivityArgs& a) {
  cmd->add_option("--gains", a.gains_file, "gain-set JSON file")->required();
  cmd->add_option("--scenario", a.scenarios,
                  "scenario(s): paper-4.1, paper-4.2 or FILE (default paper-4.1; none with "
                  "--ensemble)");
  cmd->add_option("--ensemble", a.ensemble, "an ensemble file: its training samples as one group");
  cmd->add_option("--train", a.train, "samples of --ensemble")->capture_default_str();
  cmd->add_option("--train-first", a.train_first, "index of the first sample")
      ->capture_default_str();
  cmd->add_option("--aggregate", a.aggregate,
                  "aggregate over the samples: mean | max | quantile:Q | cvar:ALPHA")
      ->capture_default_str();
  cmd->add_option("--objectives", a.objectives, "comma-separated metrics")->capture_default_str();
  cmd->add_option("--step", a.step, "local step h in ln theta (h and h/2 are both computed)")
      ->capture_default_str();
  cmd->add_option("--morris-trajectories", a.morris_trajectories, "Morris trajectories r")
      ->capture_default_str();
  cmd->add_option("--morris-levels", a.morris_levels, "Morris grid levels p (even)")
      ->capture_default_str();
  cmd->add_flag("--no-morris", a.no_morris, "local sensitivities only");
  cmd->add_option("--seed", a.seed, "seed of the Morris trajectories")
      ->check(kNonNegativeInteger)
      ->capture_default_str();
  cmd->add_option("--threads", a.threads, "worker threads (results do not depend on it)")
      ->capture_default_str();
  AddLanesOption(cmd, a.lanes);
  cmd->add_option("--out", a.out_dir, "output directory (must be empty, see --force)")->required();
  cmd->add_flag("--force", a.force, "replace a non-empty --out");
}

SensitivityOptions MakeSensitivityOptions(const SensitivityArgs& a) {
  SensitivityOptions o;
  o.objectives = SplitComma(a.objectives);
  o.step = a.step;
  o.morris = !a.no_morris;
  o.morris_options.trajectories = a.morris_trajectories;
  o.morris_options.levels = a.morris_levels;
  o.morris_options.seed = a.seed;
  std::string err;
  if (!o.IsValid(&err)) throw InputError(err);
  if (a.threads < 1 || a.threads > 256)
    throw InputError("threads = " + std::to_string(a.threads) + " violates 1 <= threads <= 256");
  return o;
}

SimulationTuningProblem MakeSensitivityProblem(const SensitivityArgs& a) {
  const SensitivityOptions o = MakeSensitivityOptions(a);
  TuneArgs t;
  t.run.gains_file = a.gains_file;
  t.run.controller = a.controller;
  t.run.reference_filter = a.reference_filter;
  if (a.gains_file) FreeFromAnnotation(*a.gains_file, &t);
  t.scenarios = a.scenarios;
  if (t.scenarios.empty() && !a.ensemble) t.scenarios = {"paper-4.1"};
  t.ensemble = a.ensemble;
  t.train = a.train;
  t.train_first = a.train_first;
  t.aggregate = a.aggregate;
  std::string objective;
  for (const std::string& m : o.objectives) objective += (objective.empty() ? "" : ",") + m + "=1";
  t.objective = objective;
  t.no_constraints = true;
  t.starts = t.threads = 1;  // one thread per evaluation: the study batches the points
  return MakeTuningProblem(t);
}

Json RunSensitivityJson(const SensitivityArgs& a) {
  const SensitivityOptions o = MakeSensitivityOptions(a);
  const SimulationTuningProblem problem = MakeSensitivityProblem(a);
  const SensitivityStudy st =
      RunSensitivity(problem, o, *MakeBatchEvaluator(a.threads, LaneCount(a.lanes)));
  Json j = SensitivityJson(st);
  Json groups = Json::array();
  for (const ScenarioGroup& g : problem.groups()) groups.push_back(g.name);
  j["scenario_groups"] = groups;
  return j;
}

int RunSensitivityCommand(const SensitivityArgs& a, std::ostream& out, std::ostream& err) {
  namespace fs = std::filesystem;
  if (!a.gains_file) throw InputError("sensitivity needs --gains FILE");
  if (a.out_dir.empty()) throw InputError("sensitivity needs --out DIR");
  std::error_code ec;
  if (!a.force && fs::is_directory(a.out_dir, ec) && !fs::is_empty(a.out_dir, ec))
    throw InputError("--out " + a.out_dir + " is not empty: pass --force to replace it");
  if (!a.force && fs::exists(a.out_dir + ".partial", ec))
    throw InputError(a.out_dir +
                     ".partial is left by an interrupted run: pass --force to "
                     "discard it");
  const SensitivityOptions o = MakeSensitivityOptions(a);
  const SimulationTuningProblem problem = MakeSensitivityProblem(a);  // validates all input
  err << "[sensitivity] " << problem.setup().space.base().name << ", " << problem.dim()
      << " free parameters, " << problem.setup().scenarios.size() << " scenario(s), " << a.threads
      << " thread(s)\n";
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<SensitivityStudy> study;
  {
    const SlowPhaseNotice notice(&err, "[sensitivity] simulating the local and Morris designs");
    study.emplace(RunSensitivity(problem, o, *MakeBatchEvaluator(a.threads, LaneCount(a.lanes))));
  }
  const SensitivityStudy& st = *study;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Json j = SensitivityJson(st);
  Json groups = Json::array();
  for (const ScenarioGroup& g : problem.groups()) groups.push_back(g.name);
  j["scenario_groups"] = groups;
  j["gains_file"] = *a.gains_file;
  Json prov = ProvenanceJson();
  prov["command"] = a.command;
  prov["threads"] = a.threads;
  prov["wall_seconds"] = wall;
  j["provenance"] = prov;
  // Every input is valid and the study has run: only now is anything created.
  const StudyDir dir = CreateStudyDir(a.out_dir, a.force);
  EnsureOutputDir(dir.work + "/plots");
  const PlotOutput plots =
      WritePlots(dir.work + "/plots", SensitivityDataFiles(j), SensitivityFigures(j), err);
  WriteFileAtomic(dir.work + "/sensitivity.json", j.dump(2) + "\n");
  const std::string md = SensitivityReportMarkdown(j);
  WriteFileAtomic(dir.work + "/report.md", md);
  dir.Commit();
  for (const std::string& f : plots.failures) err << "[sensitivity] " << f << "\n";
  for (const std::string& w : MorrisThinWarnings(j)) err << "[sensitivity] warning: " << w << "\n";
  out << md.substr(0, md.find("\n## Local")) << "\n";
  out << "wall time " << FormatNumber("%.1f", wall) << " s on " << a.threads << " thread(s)\n";
  out << "wrote " << dir.final << "/sensitivity.json, report.md and " << plots.scripts.size()
      << " figure script(s) in plots/";
  if (plots.gnuplot_found) out << " (" << plots.pngs.size() << " PNG rendered)";
  out << "\n";
  return plots.failures.empty() ? 0 : 1;
}

}  // namespace smctune
