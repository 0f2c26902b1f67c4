// `smctune pareto` (cli/cli_pareto.hpp).
#include "cli/cli_pareto.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <sstream>

#include "cli/study_dir.hpp"
#include "core/math.hpp"
#include "objectives/metric_table.hpp"
#include "results/pareto.hpp"
#include "results/plots.hpp"
#include "results/run_io.hpp"
#include "tuner/batch_evaluator.hpp"
#include "tuner/pareto.hpp"
#include "tuner/tuning_problem.hpp"

namespace smctune {

void AddParetoOptions(CLI::App* cmd, ParetoArgs& a) {
  AddProblemOptions(cmd, a.problem);
  cmd->add_option("--objectives", a.objectives,
                  "comma-separated metrics to minimise, each normalised by the paper's (>= 2)")
      ->capture_default_str();
  cmd->add_option("--constraint", a.constraints,
                  "METRIC<=LIMIT or METRIC<=FACTORx (repeatable; default: the input bound, "
                  "u_max<=50 for the pendulum, u_max<=U for an actuator limit U, else none); "
                  "infeasible points never enter the front");
  cmd->add_flag("--no-constraints", a.no_constraints, "drop the metric constraints");
  cmd->add_option("--algorithm", a.algorithm, "pagmo:nsga2 | pagmo:moead | pagmo:nspso")
      ->capture_default_str();
  cmd->add_option("--budget", a.budget, "evaluations")->capture_default_str();
  cmd->add_option("--population", a.population,
                  "population (multiple of 4, >= 8; 0: the multiple of 4 >= sqrt(budget))")
      ->capture_default_str();
  cmd->add_option("--seed", a.seed, "seed of the initial population and the algorithm")
      ->capture_default_str();
  cmd->add_option("--threads", a.threads, "threads the simulations of each batch run on")
      ->capture_default_str();
  AddLanesOption(cmd, a.problem.lanes);
  cmd->add_option("--out", a.out_dir, "output directory (default out/pareto; must be empty)");
  cmd->add_flag("--force", a.force, "replace a non-empty --out");
  cmd->add_option("--pick", a.pick,
                  "knee | index:I: write that point of the front in --from as --out/gains.json");
  cmd->add_option("--from", a.from, "folder of a front written by pareto (with --pick)");
}

std::vector<std::string> ParseParetoObjectives(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item.empty()) continue;
    if (!IsMetricName(item))
      throw InputError("--objectives: \"" + item +
                       "\" is not a metric (valid: " + MetricNameList() + ")");
    if (std::find(out.begin(), out.end(), item) != out.end())
      throw InputError("--objectives names " + item + " twice");
    out.push_back(item);
  }
  if (out.size() < 2)
    throw InputError("--objectives \"" + text + "\" names " + std::to_string(out.size()) +
                     " metric(s); a Pareto front needs at least 2");
  return out;
}

SimulationTuningProblem MakeParetoProblem(const ParetoArgs& a) {
  TuneArgs t = a.problem;
  const std::vector<std::string> objectives = ParseParetoObjectives(a.objectives);
  t.objective.clear();
  for (const std::string& o : objectives) t.objective += (t.objective.empty() ? "" : ",") + o;
  t.constraints = a.constraints;
  t.input_constraint_only = true;
  t.no_constraints = a.no_constraints;
  // Every (candidate, scenario) run of a batch is a work item of one evaluator: the threads
  // and the lanes (RunPareto hands whole populations to ParetoProblem::EvaluateBatch).
  t.starts = 1;
  t.threads = 1;
  if (a.threads < 1)
    throw InputError("--threads " + std::to_string(a.threads) + " violates threads >= 1");
  return MakeTuningProblem(t, MakeBatchEvaluator(a.threads, LaneCount(t.lanes)));
}

ParetoOptions MakeParetoOptions(const ParetoArgs& a) {
  if (a.seed < 0) throw InputError("--seed " + std::to_string(a.seed) + " violates seed >= 0");
  ParetoOptions o;
  o.algorithm = a.algorithm;
  o.budget = a.budget;
  o.population = a.population;
  o.seed = static_cast<unsigned long long>(a.seed);
  o.threads = a.threads;
  std::string err;
  if (!o.IsValid(&err)) throw InputError(err);
  return o;
}

std::size_t ResolvePick(const std::string& pick, const Json& front, const std::string& from) {
  const std::size_t n =
      front.contains("points") && front["points"].is_array() ? front["points"].size() : 0;
  if (pick == "knee") {
    if (!front.contains("knee") || !front["knee"].contains("index") ||
        !front["knee"]["index"].is_number_unsigned())
      throw InputError("--pick knee: the front in " + from + " has no knee (it is empty)");
    return front["knee"]["index"].get<std::size_t>();
  }
  const std::string prefix = "index:";
  const std::string digits = pick.rfind(prefix, 0) == 0 ? pick.substr(prefix.size()) : "";
  if (digits.empty() || digits.size() > 9 ||
      digits.find_first_not_of("0123456789") != std::string::npos)
    throw InputError("--pick \"" + pick + "\" must read knee or index:I (I a front index)");
  const std::size_t i = std::stoul(digits);
  if (i >= n)
    throw InputError("--pick " + pick + ": the front in " + from +
                     (n == 0 ? std::string(" has no points")
                             : " has " + std::to_string(n) + " points (index 0.." +
                                   std::to_string(n - 1) + ")"));
  return i;
}

namespace {

int RunPick(const ParetoArgs& a, std::ostream& out) {
  if (!a.from) throw InputError("--pick needs --from DIR (a folder written by smctune pareto)");
  if (!a.out_dir) throw InputError("--pick needs --out DIR2 (where gains.json is written)");
  if (!a.problem.scenarios.empty() || a.problem.ensemble)
    throw InputError("--pick reads the front in --from; it takes no --scenario or --ensemble");
  const std::string file = *a.from + "/front.json";
  const Json front = ReadJsonFile(file);
  const std::size_t i = ResolvePick(*a.pick, front, *a.from);
  const Json gains = PickedGainSetJson(front, i, *a.from);
  Json plain = gains;
  plain.erase(kGainSetAnnotationKey);
  GainSetFromJson(plain);  // validates the gain set before anything is created
  StudyDir dir = CreateOutputDir(*a.out_dir, a.force);
  WriteFileAtomic(dir.work + "/gains.json", gains.dump(2) + "\n");
  dir.Commit();
  out << "point " << i << " of " << file << " -> " << dir.final << "/gains.json\n";
  return 0;
}

}  // namespace

int RunParetoCommand(const ParetoArgs& a, std::ostream& out, std::ostream& err) {
  if (a.pick) return RunPick(a, out);
  if (a.from) throw InputError("--from DIR needs --pick knee|index:I");
  const ParetoOptions opt = MakeParetoOptions(a);
  const SimulationTuningProblem problem = MakeParetoProblem(a);  // validates all input
  StudyDir dir = CreateOutputDir(a.OutDir(), a.force);
  err << "[pareto] " << problem.setup().space.base().name << ", " << problem.dim()
      << " free parameters, " << problem.setup().scenarios.size() << " scenario(s), objectives "
      << a.objectives << ", " << opt.algorithm << ", population " << opt.Population() << ", budget "
      << opt.budget << ", " << opt.threads << " thread(s)\n";
  const auto t0 = std::chrono::steady_clock::now();
  long last = -1;
  const ParetoFront front = RunPareto(problem, opt, [&](long done, long total) {
    if (done * 10 / total == last) return;
    last = done * 10 / total;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    err << "[pareto] " << done << "/" << total << " evaluations, " << FormatNumber("%.0f", el)
        << " s\n";
  });
  WriteFileAtomic(dir.work + "/front.json", ParetoFrontJson(front).dump(2) + "\n");
  WriteFileAtomic(dir.work + "/front.csv", ParetoFrontCsv(front));
  const std::string md = ParetoReportMarkdown(front);
  WriteFileAtomic(dir.work + "/report.md", md);
  EnsureOutputDir(dir.work + "/plots");
  const ParetoPlots plots = ParetoFigures(front);
  const PlotOutput po = WritePlots(dir.work + "/plots", plots.data_files, plots.figures, err);
  dir.Commit();
  out << md.substr(0, md.find("\n## ")) << "\n";
  out << "wrote " << dir.final << "/front.json, front.csv, report.md and plots/ (" << po.pngs.size()
      << " figures)\n";
  for (const std::string& f : po.failures) err << "[pareto] plot failed: " << f << "\n";
  return po.failures.empty() ? 0 : 1;
}

}  // namespace smctune
