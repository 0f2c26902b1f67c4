#pragma once
// `smctune pareto`: a Pareto front of gain sets (tuner/pareto.hpp), and picking one point of it.
//
//   smctune pareto [--scenario S ... | --ensemble E.json --train N ...] [--controller C | --gains
//   F]
//                  [--free ...] [--bounds ...] --objectives iae,effort,tv_u
//                  [--constraint METRIC<=LIMIT[x] ...] [--no-constraints]
//                  [--algorithm pagmo:nsga2|pagmo:moead|pagmo:nspso] [--budget N]
//                  [--population P] [--seed S] [--threads N] [--out DIR] [--force]
//   smctune pareto --pick knee|index:I --from DIR --out DIR2 [--force]
//
// The problem options are tune's (AddProblemOptions, MakeTuningProblem): one setup function for
// both commands. The objectives become the tuning problem's cost terms (weight 1 each, so the
// problem checks that each one is normalisable); default constraints: the input constraint only
// (DefaultInputConstraint; effort and tv_u are objectives by default; --constraint replaces the
// default, --no-constraints drops it). A run writes DIR/front.json, front.csv, report.md and plots/
// (results/pareto.hpp) through DIR.partial renamed to DIR at the end (cli/study_dir.hpp); --pick
// writes DIR2/gains.json the same way. Bad input (unknown objective, fewer than 2 objectives, a bad
// --pick, ...) throws InputError before anything is created (exit code 2).

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "cli/cli.hpp"
#include "results/json_io.hpp"

namespace CLI {
class App;
}

namespace smctune {

struct ParetoOptions;

struct ParetoArgs {
  TuneArgs problem;  ///< the problem options shared with tune (AddProblemOptions)
  std::string objectives = "iae,effort,tv_u";
  std::vector<std::string> constraints;  ///< empty: DefaultConstraints()
  bool no_constraints = false;
  std::string algorithm = "pagmo:nsga2";
  long budget = 3000;
  long population = 0;  ///< 0: automatic (ParetoOptions::Population)
  long long seed = 1;
  int threads = 2;
  std::optional<std::string> out_dir;  ///< default out/pareto; required with --pick
  std::string OutDir() const { return out_dir.value_or("out/pareto"); }
  bool force = false;
  std::optional<std::string> pick;  ///< "knee" or "index:I"
  std::optional<std::string> from;  ///< the front's folder, with --pick
};

/// Registers the `pareto` subcommand on app.
void AddParetoOptions(CLI::App* cmd, ParetoArgs& a);
/// The metric names of --objectives (comma-separated, no weights, no repeats, at least 2).
/// Throws InputError naming the bad entry.
std::vector<std::string> ParseParetoObjectives(const std::string& text);
/// The tuning problem a pareto command describes (validated; throws InputError).
SimulationTuningProblem MakeParetoProblem(const ParetoArgs& a);
ParetoOptions MakeParetoOptions(const ParetoArgs& a);
/// The index of the front point --pick names in front.json; throws InputError.
std::size_t ResolvePick(const std::string& pick, const Json& front, const std::string& from);
/// Runs `pareto` (or `pareto --pick`). Returns 0, or 1 if gnuplot failed on a figure. Throws
/// InputError for bad input, before anything is created.
int RunParetoCommand(const ParetoArgs& a, std::ostream& out, std::ostream& err);

}  // namespace smctune
