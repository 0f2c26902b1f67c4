// `smctune export` (cli/cli_export.hpp).
#include "cli/cli_export.hpp"

#include <CLI/CLI.hpp>
#include <ostream>

#include "cli/cli.hpp"
#include "cli/study_dir.hpp"
#include "results/c_export.hpp"
#include "results/run_io.hpp"

namespace smctune {

void AddExportOptions(CLI::App* cmd, ExportArgs& a) {
  cmd->add_option("--gains", a.gains_file, "gain-set JSON file")->required();
  cmd->add_option("--scenario", a.scenario,
                  "paper-4.1 | paper-4.2 | scenario JSON file: Ts, design model, input limit "
                  "(default paper-4.1)");
  cmd->add_option("--out", a.out_dir, "output directory (must be empty, see --force)")->required();
  cmd->add_option("--prefix", a.prefix, "C name prefix: NAME.h, NAME_step, ...")
      ->capture_default_str();
  cmd->add_option("--real", a.real, "double | float")->capture_default_str();
  AddForceFlag(cmd, a.force);
}

int RunExportCommand(const ExportArgs& a, std::ostream& out) {
  const ControllerConfig c = LoadGainSetFile(a.gains_file);
  const std::string scenario = a.scenario.value_or("paper-4.1");
  const Scenario sc = ResolveScenario(scenario, RunArgs{});
  CExportOptions o;
  o.prefix = a.prefix;
  o.real = FromString<CReal>(a.real, "--real");
  o.gains_label = a.gains_file;
  o.scenario_label = scenario;
  const CExportFiles files = ExportController(c, sc, o);  // every check before DIR exists
  OutputRun dir(a.out_dir, a.force);
  WriteFileAtomic(dir.work() + "/" + a.prefix + ".h", files.header);
  WriteFileAtomic(dir.work() + "/" + a.prefix + ".c", files.source);
  WriteFileAtomic(dir.work() + "/README.md", files.readme);
  WriteFileAtomic(dir.work() + "/replay.c", files.replay);
  dir.Commit();
  out << "wrote " << dir.final() << "/" << a.prefix << ".h, " << a.prefix
      << ".c, README.md and replay.c (" << c.name << ", " << a.real
      << ", Ts = " << FormatValue(sc.sample_time) << " s)\n";
  if (c.realisation != Realisation::kDiscrete)
    out << "note: the gain set was tuned on the " << ToString(c.realisation)
        << " realisation; the code is its discrete realisation (simulate it with --realisation "
           "discrete; docs/export.md)\n";
  return 0;
}

}  // namespace smctune
