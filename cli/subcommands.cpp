#include "cli/subcommands.hpp"

#include <CLI/CLI.hpp>
#include <iostream>
#include <sstream>

#include "cli/cli.hpp"
#include "cli/cli_compare.hpp"
#include "cli/cli_export.hpp"
#include "cli/cli_pareto.hpp"
#include "cli/cli_report.hpp"
#include "cli/cli_sample.hpp"
#include "cli/cli_sensitivity.hpp"
#include "cli/cli_suggest.hpp"
#include "cli/cli_validate.hpp"
#include "cli/mpi.hpp"
#include "core/math.hpp"
#include "results/run_io.hpp"

namespace smctune {
namespace {

// The arguments after the subcommand's own name (what tune and sensitivity record).
std::vector<std::string> ArgsAfter(const CommandContext& c, const char* name) {
  for (int i = 1; i < c.argc; ++i)
    if (std::string(c.argv[i]) == name) return {c.argv + i + 1, c.argv + c.argc};
  return {};
}

// A runner over arguments of type A owned by the runner itself.
template <class A, class Add, class Run>
CommandRunner Bind(CLI::App* cmd, Add add, Run run) {
  auto a = std::make_shared<A>();
  add(cmd, *a);
  return [a, run](const CommandContext& c) { return run(*a, c); };
}

// Runs a command whose --out folder --report turns into a page afterwards.
template <class F>
int WithReport(const CommandContext& c, const std::string& out_dir, bool force, F run) {
  CheckReportRequest(*c.report, out_dir, force);
  return FinishWithReport(run(), *c.report, out_dir, force, *c.out);
}

void AddSimulateOptions(CLI::App* cmd, SimulateArgs& a) {
  cmd->add_option("--scenario", a.scenario,
                  "paper-4.1 | paper-4.2 | scenario JSON file (default paper-4.1)");
  cmd->add_option("--ensemble", a.ensemble, "ensemble JSON file (with --sample)");
  cmd->add_option("--sample", a.sample, "index of the ensemble sample to simulate")
      ->check(kInteger64);
  AddRunOptions(cmd, a.run);
  cmd->add_option("--out", a.out_dir, "write DIR/summary.json and DIR/trajectory.csv");
  AddForceFlag(cmd, a.force);
  cmd->add_flag("--plots", a.plots,
                "also draw the run (x1 with r, x2, s, u, phase, d_hat) with gnuplot into "
                "DIR/plots (needs --out)");
}

void AddPaperOptions(CLI::App* cmd, PaperArgs& a) {
  cmd->add_option("--out", a.out_dir, "write DIR/table3.json and DIR/table3.md");
  AddForceFlag(cmd, a.force);
  cmd->add_option("--integrator", a.run.integrator, "rk4 | dopri5")->capture_default_str();
  cmd->add_option("--substeps", a.run.substeps, "RK4 steps per control period")
      ->capture_default_str();
  cmd->add_flag("--plots", a.plots,
                "also regenerate figures 3-15 with gnuplot into DIR/plots (needs --out)");
}

void AddTuneCommandOptions(CLI::App* cmd, TuneArgs& a) {
  AddTuneOptions(cmd, a);
  cmd->add_option("--resume", a.resume,
                  "continue the interrupted study in DIR (its own inputs, seed and budget)");
}

void AddCompareOptions(CLI::App* cmd, CompareArgs& a) {
  cmd->add_option("--gains", a.gains_files, "gain-set JSON file (repeatable)")->required();
  cmd->add_option("--scenario", a.scenarios,
                  "variant NAME[:none|fd|atd] (repeatable; default paper-4.1, paper-4.2:atd, "
                  "paper-4.2:fd)");
  cmd->add_option("--out", a.out_dir, "output directory")->capture_default_str();
  cmd->add_option("--validation", a.validation_dir,
                  "a validate output folder: add its held-out verdict of the same sets");
  AddForceFlag(cmd, a.force);
  cmd->add_flag("--sensitivity", a.sensitivity,
                "also the local sensitivities of each set on the first variant");
  cmd->add_flag("--realisation", a.realisation,
                "also every set in the other realisation (continuous | discrete), side by side");
}

void AddSampleOptions(CLI::App* cmd, SampleArgs& a) {
  cmd->add_option("--ensemble", a.ensemble, "ensemble JSON file")->required();
  cmd->add_option("--first", a.first, "index of the first sample")
      ->check(kInteger64)
      ->capture_default_str();
  cmd->add_option("--samples", a.samples, "number of samples")->check(kInteger64)->required();
  cmd->add_option("--out", a.out_dir, "output directory")->required();
  AddForceFlag(cmd, a.force);
}

void AddValidateOptions(CLI::App* cmd, ValidateArgs& a) {
  cmd->add_option("--gains", a.gains_files, "gain-set JSON file (repeatable)")->required();
  cmd->add_option("--ensemble", a.ensemble, "ensemble JSON file")->required();
  cmd->add_option("--first", a.first, "index of the first sample")
      ->check(kInteger64)
      ->capture_default_str();
  cmd->add_option("--samples", a.samples, "number of samples")->check(kInteger64)->required();
  cmd->add_option("--threads", a.threads, "worker threads")->capture_default_str();
  AddLanesOption(cmd, a.lanes);
  cmd->add_flag("--allow-overlap", a.allow_overlap,
                "accept samples inside a set's training range (tuning.ensemble.train)");
  cmd->add_option("--constraint", a.constraints,
                  "METRIC<=LIMIT or METRIC<=FACTORx (repeatable): a limit on the held-out p90 "
                  "every set's verdict judges, besides the constraints it was tuned under");
  cmd->add_option("--out", a.out_dir, "output directory")->capture_default_str();
  AddForceFlag(cmd, a.force);
}

struct ParamsArgs {
  bool markdown = false;
};

void AddParamsOptions(CLI::App* cmd, ParamsArgs& a) {
  cmd->add_flag("--markdown", a.markdown,
                "print docs/parameters.md (the generated parameter reference)");
}

}  // namespace

// Longer than 80 lines: it is the one table of subcommands, one entry each.
const std::vector<Subcommand>& Subcommands() {
  static const std::vector<Subcommand> table = {
      {"simulate", "simulate one controller on one scenario", false, false,
       [](CLI::App* cmd) {
         return Bind<SimulateArgs>(cmd, AddSimulateOptions,
                                   [](const SimulateArgs& a, const CommandContext& c) {
                                     RunSimulate(a, *c.out);
                                     return 0;
                                   });
       }},
      {"paper", "regenerate the paper's Table 3 and the paper-4.2 comparison", false, false,
       [](CLI::App* cmd) {
         return Bind<PaperArgs>(cmd, AddPaperOptions,
                                [](const PaperArgs& a, const CommandContext& c) {
                                  return RunPaperCommand(a, *c.out);
                                });
       }},
      {"tune", "tune the gains with NLopt/Ceres under constraint and stiffness checks", true, true,
       [](CLI::App* cmd) {
         return Bind<TuneArgs>(
             cmd, AddTuneCommandOptions, [cmd](TuneArgs& a, const CommandContext& c) {
               CheckEnsembleOnlyOptions(*cmd, a);
               a.command = ArgsAfter(c, "tune");
               if (a.resume && a.command.size() != 2)
                 throw InputError(
                     "--resume DIR takes no other option: a study continues with its own");
               return WithReport(c, a.out_dir, a.force,
                                 [&] { return RunTuneCommand(a, *c.out, *c.err); });
             });
       }},
      {"compare", "compare tuned gain sets with the paper's gains: report, JSON and plots", false,
       true,
       [](CLI::App* cmd) {
         return Bind<CompareArgs>(
             cmd, AddCompareOptions, [](const CompareArgs& a, const CommandContext& c) {
               return WithReport(c, a.out_dir, a.force,
                                 [&] { return RunCompareCommand(a, *c.out, *c.err); });
             });
       }},
      {"sample", "draw scenarios of an uncertainty ensemble into DIR/samples.jsonl", false, false,
       [](CLI::App* cmd) {
         return Bind<SampleArgs>(cmd, AddSampleOptions,
                                 [](const SampleArgs& a, const CommandContext& c) {
                                   RunSampleCommand(a, *c.out);
                                   return 0;
                                 });
       }},
      {"validate", "gain sets against the paper's gains on held-out ensemble samples", true, true,
       [](CLI::App* cmd) {
         return Bind<ValidateArgs>(
             cmd, AddValidateOptions, [](const ValidateArgs& a, const CommandContext& c) {
               return WithReport(c, a.out_dir, a.force,
                                 [&] { return RunValidateCommand(a, *c.out, *c.err); });
             });
       }},
      {"sensitivity", "local sensitivities and Morris screening of a gain set's metrics", false,
       true,
       [](CLI::App* cmd) {
         return Bind<SensitivityArgs>(
             cmd, AddSensitivityOptions, [](SensitivityArgs& a, const CommandContext& c) {
               a.command = ArgsAfter(c, "sensitivity");
               return WithReport(c, a.out_dir, a.force,
                                 [&] { return RunSensitivityCommand(a, *c.out, *c.err); });
             });
       }},
      {"pareto", "Pareto front of gain sets over several metrics (pagmo nsga2, moead, nspso)",
       false, true,
       [](CLI::App* cmd) {
         return Bind<ParetoArgs>(
             cmd, AddParetoOptions, [cmd](const ParetoArgs& a, const CommandContext& c) {
               CheckEnsembleOnlyOptions(*cmd, a.problem);
               if (*c.report && a.pick)
                 throw InputError(
                     "--report needs a front (pareto without --pick; then smctune report)");
               return WithReport(c, a.OutDir(), a.force,
                                 [&] { return RunParetoCommand(a, *c.out, *c.err); });
             });
       }},
      {"export", "write a gain set as a C99 controller (discrete realisation) with a replay tool",
       false, false,
       [](CLI::App* cmd) {
         return Bind<ExportArgs>(cmd, AddExportOptions,
                                 [](const ExportArgs& a, const CommandContext& c) {
                                   return RunExportCommand(a, *c.out);
                                 });
       }},
      {"report",
       "one HTML page over the --out folders of tune, validate, compare, pareto and sensitivity",
       false, false,
       [](CLI::App* cmd) {
         return Bind<ReportArgs>(cmd, AddReportOptions,
                                 [](const ReportArgs& a, const CommandContext& c) {
                                   return RunReportCommand(a, *c.out);
                                 });
       }},
      {"params", "list the gain-set parameters (names, JSON paths, rules, bounds)", false, false,
       [](CLI::App* cmd) {
         return Bind<ParamsArgs>(cmd, AddParamsOptions,
                                 [](const ParamsArgs& a, const CommandContext& c) {
                                   PrintParameters(a.markdown, *c.out);
                                   return 0;
                                 });
       }},
  };
  return table;
}

std::unique_ptr<CommandLine> MakeCommandLine() {
  auto cl = std::make_unique<CommandLine>();
  cl->app = std::make_unique<CLI::App>(
      "smctune: simulate, evaluate and tune nonsingular fast terminal sliding-mode "
      "controllers (NFTSM + RBF + disturbance observer + tracking differentiator)");
  cl->app->require_subcommand(1);
  cl->app->set_version_flag("--version", SmctuneVersion() + " (" + SmctuneGitCommit() + ")");
  for (const Subcommand& s : Subcommands()) {
    CLI::App* cmd = cl->app->add_subcommand(s.name, s.help);
    cl->runners.push_back(s.add(cmd));
    if (s.report) AddReportOption(cmd, cl->report);
    cl->commands.push_back(cmd);
  }
  return cl;
}

namespace {

std::string Cell(std::string s) {
  std::string out;
  for (char ch : s) {
    if (ch == '|')
      out += "\\|";
    else if (ch == '\n')
      out += ' ';
    else
      out += ch;
  }
  return out;
}

}  // namespace

std::string CliMarkdown() {
  const std::unique_ptr<CommandLine> cl = MakeCommandLine();
  std::ostringstream md;
  md << "# Command line reference\n\n"
     << "Generated from the command line's own registration (`smctune --cli-markdown`); a test "
        "fails when this file and the code differ. `smctune SUBCOMMAND --help` prints the same.\n"
        "Every subcommand answers bad input with one line naming what is wrong and exit code "
        "2.\n\n";
  for (std::size_t i = 0; i < Subcommands().size(); ++i)
    md << "- [`" << Subcommands()[i].name << "`](#" << Subcommands()[i].name
       << "): " << Subcommands()[i].help << "\n";
  for (std::size_t i = 0; i < Subcommands().size(); ++i) {
    const Subcommand& s = Subcommands()[i];
    md << "\n## " << s.name << "\n\n" << s.help << ".";
    if (s.distributed) md << " Under `mpirun` every rank takes part.";
    md << "\n\n| option | value | default | description |\n|---|---|---|---|\n";
    for (const CLI::Option* o : cl->commands[i]->get_options()) {
      const std::string name = o->get_name(false, true);
      if (name == "-h,--help") continue;
      std::string value = o->get_type_name();
      if (o->get_expected_max() == 0) value = "flag";
      std::string def = o->get_default_str();
      std::string desc = o->get_description();
      if (o->get_required()) desc += " (required)";
      md << "| `" << Cell(name) << "` | " << Cell(value) << " | "
         << (def.empty() ? "" : "`" + Cell(def) + "`") << " | " << Cell(desc) << " |\n";
    }
  }
  return md.str();
}

int SmctuneMain(int argc, char** argv) {
  // Under mpirun / srun every rank runs this same function (cli/mpi.hpp); rank 0 alone prints
  // and writes, the others serve the work items of the distributed subcommands.
  const MpiSession mpi(&argc, &argv);
  if (!mpi.error().empty()) {
    std::cerr << "smctune: error: " << mpi.error() << "\n";
    return 2;
  }
  if (MpiRank() != 0) {
    std::cout.setstate(std::ios::badbit);
    std::cerr.setstate(std::ios::badbit);
  }
  if (argc == 2 && std::string(argv[1]) == "--cli-markdown") {
    std::cout << CliMarkdown();
    return 0;
  }
  const std::unique_ptr<CommandLine> cl = MakeCommandLine();
  CLI::App& app = *cl->app;
  // A first word that is no subcommand is named (CLI11 would only say one is required).
  if (argc > 1 && argv[1][0] != '-') {
    std::string names;
    bool known = false;
    for (const Subcommand& s : Subcommands()) {
      names += (names.empty() ? "" : ", ") + std::string(s.name);
      known = known || s.name == std::string(argv[1]);
    }
    if (!known) {
      std::cerr << "smctune: error: unknown subcommand \"" << argv[1] << "\" (valid: " << names
                << ")\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // An option the subcommand does not have is named with its nearest registered one.
    for (std::size_t i = 0; i < Subcommands().size(); ++i)
      if (argc > 1 && Subcommands()[i].name == std::string(argv[1])) {
        if (const auto m = UnknownOptionMessage(*cl->commands[i], {argv + 2, argv + argc})) {
          std::cerr << "smctune: error: " << *m << " (see smctune " << argv[1] << " --help)\n";
          return 2;
        }
      }
    std::cerr << "smctune: error: " << e.what() << " (see --help)\n";
    return 2;
  }
  try {
    for (std::size_t i = 0; i < Subcommands().size(); ++i) {
      if (!*cl->commands[i]) continue;
      // Subcommands without work items to share run on rank 0 only.
      if (MpiRank() != 0 && !Subcommands()[i].distributed) return 0;
      const CommandContext ctx{argc, argv, &cl->report, &std::cout, &std::cerr};
      return cl->runners[i](ctx);
    }
  } catch (const InputError& e) {
    std::cerr << "smctune: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "smctune: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace smctune
