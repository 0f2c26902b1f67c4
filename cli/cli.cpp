#include "cli/cli.hpp"

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "cli/cli_compare.hpp"
#include "cli/cli_export.hpp"
#include "cli/cli_pareto.hpp"
#include "cli/cli_report.hpp"
#include "cli/cli_sample.hpp"
#include "cli/cli_sensitivity.hpp"
#include "cli/cli_suggest.hpp"
#include "cli/cli_validate.hpp"
#include "cli/mpi.hpp"
#include "cli/study_dir.hpp"
#include "core/limits.hpp"
#include "core/math.hpp"
#include "core/parameters.hpp"
#include "objectives/aggregate.hpp"
#include "objectives/evaluate.hpp"
#include "results/json_io.hpp"
#include "results/paper_table.hpp"
#include "results/plots.hpp"
#include "results/run_io.hpp"
#include "tuner/tune.hpp"
#include "tuner/tuning_problem.hpp"

namespace smctune {

ControllerConfig ResolveController(const RunArgs& a) {
  if (a.controller && a.gains_file)
    throw InputError("--controller and --gains both name a gain set; give one of them");
  ControllerConfig c =
      a.gains_file ? LoadGainSetFile(*a.gains_file)
                   : PaperPreset(PaperControllerFromString(a.controller.value_or("RBFDOSPNFTSM")));
  if (a.reference_filter) c.reference_filter = ReferenceFilterFromString(*a.reference_filter);
  if (a.realisation) c.realisation = FromString<Realisation>(*a.realisation, "--realisation");
  if (!a.set.empty()) {
    Json j = GainSetToJson(c);
    for (const std::string& s : a.set) ApplyGainSetOverride(j, s);
    c = GainSetFromJson(j);
  }
  std::string err;
  if (!c.IsValid(&err)) throw InputError(err);
  return c;
}

Scenario ResolveScenario(const std::string& name_or_path, const RunArgs& a) {
  return ApplyScenarioOverrides(LoadScenario(name_or_path), a);
}

Scenario ApplyScenarioOverrides(Scenario s, const RunArgs& a) {
  if (a.sample_time) s.sample_time = *a.sample_time;
  if (a.duration) s.duration = *a.duration;
  if (a.u_limit) s.actuator.u_limit = *a.u_limit;  // overrides scenario.actuator.u_limit
  std::string err;
  if (!s.IsValid(&err)) throw InputError(err);
  return s;
}

SimOptions ResolveSimOptions(const RunArgs& a) {
  SimOptions o;
  o.integrator.kind = FromString<IntegratorKind>(a.integrator, "integrator");
  o.integrator.substeps = a.substeps;
  o.integrator.rtol = a.rtol;
  o.integrator.atol = a.atol;
  std::string err;
  if (!o.IsValid(&err)) throw InputError(err);
  return o;
}

namespace {

std::string Num(double v) { return FormatNumber("%.6g", v); }

void PrintMetrics(std::ostream& out, const ControllerConfig& c, const Scenario& sc,
                  const SimOptions& o, const Evaluation& ev) {
  out << "controller " << c.name << " on " << sc.name << " (reference filter "
      << ToString(c.reference_filter) << ", " << ToString(o.integrator.kind);
  if (o.integrator.kind == IntegratorKind::kRk4) out << " x" << o.integrator.substeps;
  out << ", Ts = " << Num(sc.sample_time) << " s, T = " << Num(sc.duration) << " s)\n";
  out << "outcome: " << ToString(ev.sim.outcome);
  if (!ev.sim.message.empty()) out << " (" << ev.sim.message << ")";
  out << "\n\n| metric | value |\n|---|---|\n";
  for (const std::string& name : MetricNames()) {
    if (!ev.metrics.Has(name)) continue;
    const MetricDef& d = MetricByName(name);
    if (MayNeverHappen(d.fold) && !ev.metrics.Value(d.id)) {
      const std::string unit = sc.units.x1_unit.empty() ? "" : " " + sc.units.x1_unit;
      if (d.fold == MetricFold::kArrival)
        out << "| " << name << " | never (band " << Num(sc.metrics.arrival_band) << unit << ") |\n";
      else
        out << "| " << name << " | never (90% of the move to " << Num(MetricTarget(sc)) << unit
            << ") |\n";
      continue;
    }
    out << "| " << name << " | " << Num(ev.metrics.Get(name, sc.duration)) << " |\n";
  }
  if (ev.sim.b_floor_hits > 0)
    out << "\nb_hat floor acted at " << ev.sim.b_floor_hits << " instants\n";
  if (ev.sim.saturated_steps > 0)
    out << "\n|u| clipped to u_limit at " << ev.sim.saturated_steps << " instants\n";
}

}  // namespace

void AddRunOptions(CLI::App* sub, RunArgs& a) {
  sub->add_option("--controller", a.controller,
                  "paper preset: NTSM, NFTSM, SPNFTSM, RBFSPNFTSM, RBFDOSPNFTSM (default "
                  "RBFDOSPNFTSM; case-insensitive)");
  sub->add_option("--gains", a.gains_file, "gain-set JSON file (instead of --controller)");
  sub->add_option("--set", a.set, "override a gain-set value, e.g. --set gains.k3=80 (repeatable)")
      ->allow_extra_args(false);
  sub->add_option("--reference-filter", a.reference_filter, "none | fd | atd");
  sub->add_option("--realisation", a.realisation,
                  "continuous | discrete: how the controller's states advance (docs/export.md)");
  sub->add_option("--sample-time", a.sample_time, "controller sample period Ts, s");
  sub->add_option("--duration", a.duration, "simulated time T, s");
  sub->add_option("--integrator", a.integrator, "rk4 | dopri5")->capture_default_str();
  sub->add_option("--substeps", a.substeps, "RK4 steps per control period")->capture_default_str();
  sub->add_option("--rtol", a.rtol, "dopri5 relative tolerance")->capture_default_str();
  sub->add_option("--atol", a.atol, "dopri5 absolute tolerance")->capture_default_str();
  sub->add_option("--u-limit", a.u_limit,
                  "actuator limit |u| <= U (clipped; overrides scenario.actuator.u_limit)");
}

void RunSimulate(const SimulateArgs& a, std::ostream& out) {
  const ControllerConfig c = ResolveController(a.run);
  if (a.ensemble && a.scenario)
    throw InputError("--scenario and --ensemble both name the scenario; give one of them");
  if (a.ensemble.has_value() != a.sample.has_value())
    throw InputError(a.ensemble ? "--ensemble needs --sample I (the sample's index)"
                                : "--sample needs --ensemble FILE");
  Json drawn;
  const Scenario sc = a.ensemble ? ResolveEnsembleSample(*a.ensemble, *a.sample, a.run, &drawn)
                                 : ResolveScenario(a.scenario.value_or("paper-4.1"), a.run);
  const SimOptions o = ResolveSimOptions(a.run);
  if (a.plots && !a.out_dir) throw InputError("--plots needs --out DIR");
  std::string err;
  if (!CheckRunSize(sc.duration, sc.sample_time, o.integrator, a.out_dir.has_value(), &err))
    throw InputError(err);
  // Every input is valid: only now is DIR.partial created (fails here if it cannot be).
  std::optional<OutputRun> dir;
  if (a.out_dir) dir.emplace(*a.out_dir, a.force);
  const Evaluation ev = Evaluate(c, sc, o, /*record=*/a.out_dir.has_value());
  PrintMetrics(out, c, sc, o, ev);
  if (dir) {
    Json summary = RunSummaryJson(c, sc, o, ev);
    if (a.ensemble) summary["ensemble_sample"] = drawn;
    WriteFileAtomic(dir->work() + "/summary.json", summary.dump(2) + "\n");
    WriteFileAtomic(dir->work() + "/trajectory.csv", TrajectoryCsv(ev.trajectory));
    PlotOutput po;
    if (a.plots) {  // the standard figures of compare, for this one run, in the scenario's units
      const std::string plots = dir->work() + "/plots";
      EnsureOutputDir(plots);
      const std::string title = c.name + " on " + sc.name;
      const PlotRun run{title, "run.dat", c.use_observer, "", sc.units};
      po = WritePlots(plots, {{"run.dat", PlotDataText(ev.trajectory, sc.units)}},
                      StandardFigures("run", title, {run}), out);
      for (const std::string& f : po.failures) out << "[simulate] plot failed: " << f << "\n";
    }
    dir->Commit();
    out << "\nwrote " << dir->final() << "/summary.json and " << dir->final() << "/trajectory.csv";
    if (a.plots)
      out << " and " << po.scripts.size() << " figure script(s) in " << dir->final() << "/plots ("
          << po.pngs.size() << " PNG rendered)";
    out << "\n";
  }
}

int RunPaperCommand(const PaperArgs& a, std::ostream& out) {
  const SimOptions o = ResolveSimOptions(a.run);
  if (a.plots && !a.out_dir) throw InputError("--plots needs --out DIR");
  std::optional<OutputRun> dir;
  if (a.out_dir) dir.emplace(*a.out_dir, a.force);
  const PaperReport rep = RunPaperReport(o);
  const std::string md = PaperReportMarkdown(rep);
  out << md;
  if (!dir) return 0;
  WriteFileAtomic(dir->work() + "/table3.json", PaperReportJson(rep).dump(2) + "\n");
  WriteFileAtomic(dir->work() + "/table3.md", md);
  const bool plots_ok = !a.plots || WritePaperFigures(dir->work(), out).failures.empty();
  dir->Commit();
  out << "\nwrote " << dir->final() << "/table3.json and " << dir->final() << "/table3.md";
  if (a.plots) out << " and the figures in " << dir->final() << "/plots";
  out << "\n";
  return plots_ok ? 0 : 1;
}

// CLI11 reads "-1" into an unsigned option as 2^64 - 1 (and may saturate 2^64); this refuses
// both by name: digits only, and a value that fits in 64 bits.
const CLI::Validator kNonNegativeInteger(
    [](std::string& v) {
      const bool digits = !v.empty() && v.find_first_not_of("0123456789") == std::string::npos;
      if (!digits) return "\"" + v + "\" is not a non-negative integer";
      errno = 0;
      (void)std::strtoull(v.c_str(), nullptr, 10);
      return errno == ERANGE ? "\"" + v + "\" is not a non-negative integer below 2^64"
                             : std::string();
    },
    "UINT");

// CLI11 saturates a 64-bit option given out of range ("--samples 99999999999999999999" reads
// as 2^63 - 1, and the message would name that value); this refuses the text as given.
const CLI::Validator kInteger64(
    [](std::string& v) {
      errno = 0;
      char* end = nullptr;
      (void)std::strtoll(v.c_str(), &end, 10);
      return errno == ERANGE ? "\"" + v + "\" is outside the 64-bit integer range" : std::string();
    },
    "INT");

void AddForceFlag(CLI::App* cmd, bool& force) {
  cmd->add_flag("--force", force,
                "replace a non-empty --out whole (and discard a DIR.partial left by a killed run)");
}

void AddLanesOption(CLI::App* cmd, std::string& lanes) {
  cmd->add_option("--lanes", lanes,
                  "simulate consecutive runs of one controller structure together on SIMD lanes "
                  "(on) or one by one (off); results are bit-identical either way")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
}

int LaneCount(const std::string& lanes) { return lanes == "on" ? LaneWidth() : 1; }

void AddProblemOptions(CLI::App* cmd, TuneArgs& t) {
  cmd->add_option("--scenario", t.scenarios,
                  "scenario(s): paper-4.1, paper-4.2 or FILE (default both; none with --ensemble)");
  cmd->add_option("--ensemble", t.ensemble,
                  "robust tuning over the training samples of this ensemble file");
  cmd->add_option("--train", t.train, "training samples of --ensemble")
      ->check(kInteger64)
      ->capture_default_str();
  cmd->add_option("--train-first", t.train_first, "index of the first training sample")
      ->check(kInteger64)
      ->capture_default_str();
  cmd->add_option(
         "--aggregate", t.aggregate,
         std::string("aggregate of each metric over the training samples: ") + kAggregationForms)
      ->capture_default_str();
  cmd->add_option("--max-failure-rate", t.max_failure_rate,
                  "fraction of training samples a candidate may fail on (0: none)")
      ->capture_default_str();
  AddRunOptions(cmd, t.run);
  cmd->get_option("--reference-filter")
      ->description("none | fd | atd (default " + ToString(kTuneReferenceFilter) +
                    " for a preset; a --gains file keeps its own)");
  cmd->add_option("--free", t.free,
                  "comma-separated free parameters (default per controller; e.g. "
                  "alpha1,alpha2,k3,k4,c2,c3,k,observer.R,...; gamma is searched as "
                  "q_over_p + delta; every name: smctune params)");
  cmd->add_option("--bounds", t.bounds,
                  "NAME=LO:HI[:log|:linear] (repeatable; for gamma the bounds apply to "
                  "gamma - q_over_p)");
}

void CheckEnsembleOnlyOptions(const CLI::App& cmd, const TuneArgs& t) {
  if (t.ensemble) return;
  for (const char* name : {"--aggregate", "--train", "--train-first", "--max-failure-rate"})
    if (cmd.count(name) > 0)
      throw InputError(std::string(name) +
                       " has no effect without --ensemble (it applies to the training samples of "
                       "a robust tune); give --ensemble FILE or drop " +
                       name);
}

void AddTuneOptions(CLI::App* cmd, TuneArgs& t) {
  AddProblemOptions(cmd, t);
  cmd->add_option("--objective", t.objective,
                  "weighted metrics, each normalised by the paper's value")
      ->capture_default_str();
  cmd->add_option(
      "--constraint", t.constraints,
      "METRIC<=LIMIT, METRIC>=LIMIT, or the same with FACTORx (x: times the "
      "paper's value); METRIC is a run metric (METRIC@AGG: its own aggregate over the "
      "training samples) or a design metric (" +
          DesignMetricNameList() +
          "); repeatable, replaces the defaults tv_u<=1x, effort<=1x and the input bound "
          "(u_max<=50 for the pendulum, u_max<=U for an actuator limit U, else "
          "none)");
  cmd->add_flag("--no-constraints", t.no_constraints, "drop the metric constraints");
  cmd->add_option("--algorithm", t.algorithm,
                  "pipeline of stages, e.g. GN_CRS2_LM,LN_BOBYQA, GN_ISRES@2000,ceres or "
                  "pagmo:cmaes,AUGLAG:LN_BOBYQA")
      ->capture_default_str();
  cmd->add_option("--budget", t.budget, "evaluations over all starts")
      ->check(kInteger64)
      ->capture_default_str();
  cmd->add_option("--max-seconds", t.max_seconds, "wall-time limit (0: none)");
  cmd->add_option("--seed", t.seed, "seed of starts and stochastic algorithms")
      ->check(kNonNegativeInteger)
      ->capture_default_str();
  cmd->add_option("--starts", t.starts, "independent starts")->capture_default_str();
  cmd->add_option("--threads", t.threads, "worker threads")->capture_default_str();
  cmd->add_option("--batch-threads", t.batch_threads,
                  "threads per start for the simulations of each evaluation and batch (0: the "
                  "threads left over by the starts); results do not depend on it")
      ->capture_default_str();
  AddLanesOption(cmd, t.lanes);
  cmd->add_option("--validity-tol", t.validity_tol, "integrator-validity tolerance (relative)")
      ->capture_default_str();
  cmd->add_option("--stiffness-margin", t.stiffness_margin,
                  "fraction of RK4's stability limit allowed for |lambda h|")
      ->capture_default_str();
  cmd->add_option("--out", t.out_dir, "output directory (must be empty, see --force)")
      ->capture_default_str();
  AddForceFlag(cmd, t.force);
}

void PrintParameters(bool markdown, std::ostream& out) {
  if (markdown) {
    out << ParametersMarkdown();
    return;
  }
  for (const ParameterInfo& p : GainParameters())
    out << p.path << "  (" << p.name << ", " << p.unit << "): " << p.RuleText() << "; used by "
        << UsedByText(p.used_by) << "\n";
}

}  // namespace smctune
