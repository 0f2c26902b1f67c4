#pragma once
// `smctune sensitivity`: local normalised sensitivities and a Morris screening of a gain set's
// metrics to its free parameters (tuner/sensitivity.hpp), written to DIR/sensitivity.json,
// DIR/report.md and DIR/plots/ (results/sensitivity_report.hpp).
//
//   smctune sensitivity --gains A.json [--scenario S ... | --ensemble E.json --train N]
//                       [--objectives iae,effort,tv_u] [--step H] [--morris-trajectories R]
//                       [--morris-levels P] [--no-morris] [--seed S] [--threads N]
//                       --out DIR [--force]
//
// Free parameters: the set's tuning.free_parameters (names, bounds, scales) when it has them,
// else the default free set of its structure with the table's bounds (core/parameters.hpp).
// Scenarios: default paper-4.1; an ensemble's training samples form one group, aggregated with
// --aggregate (default mean). The outputs appear together (DIR.partial, then one rename,
// cli/study_dir.hpp); bad input throws InputError before anything is created.

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "objectives/sensitivity_study.hpp"
#include "results/json_io.hpp"

namespace CLI {
class App;
}

namespace smctune {

class SimulationTuningProblem;

struct SensitivityArgs {
  std::optional<std::string> gains_file;        ///< required by the command
  std::optional<std::string> controller;        ///< instead of a file (compare's paper set)
  std::optional<std::string> reference_filter;  ///< override (compare's variants)
  std::vector<std::string> scenarios;           ///< empty: paper-4.1 (none with --ensemble)
  std::optional<std::string> ensemble;
  long long train = 32;
  long long train_first = 0;
  std::string aggregate = "mean";
  std::string objectives = "iae,effort,tv_u";
  double step = kDefaultLocalStep;
  int morris_trajectories = 10;
  int morris_levels = 4;
  bool no_morris = false;
  unsigned long long seed = 1;
  int threads = 2;
  std::string lanes = "on";  ///< --lanes on|off (AddLanesOption); results do not depend on it
  std::string out_dir;       ///< required by the command
  bool force = false;
  std::vector<std::string> command;  ///< the arguments after "sensitivity", recorded
};

/// Registers the options of `sensitivity`.
void AddSensitivityOptions(CLI::App* cmd, SensitivityArgs& a);
/// The options a command describes (validated; throws InputError).
SensitivityOptions MakeSensitivityOptions(const SensitivityArgs& a);
/// The problem the study evaluates through (the set as the space's base; validated, simulates
/// the base; throws InputError).
SimulationTuningProblem MakeSensitivityProblem(const SensitivityArgs& a);
/// Runs the study without writing anything: the sensitivity JSON of
/// results/sensitivity_report.hpp, without provenance. Throws InputError.
Json RunSensitivityJson(const SensitivityArgs& a);
/// Runs `sensitivity`; prints the verdict to out, progress to err. Returns the exit code.
int RunSensitivityCommand(const SensitivityArgs& a, std::ostream& out, std::ostream& err);

}  // namespace smctune
