#pragma once
// The smctune command line (CLI11). Each subcommand parses into a plain struct whose unset
// values are std::optional, is resolved into validated configuration by a function that can be
// tested without a process, and then runs. Exit codes: 0 success, 2 bad input (one-line message
// on stderr, nothing written), 1 an internal error.

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/controller.hpp"
#include "core/scenario.hpp"
#include "core/simulator.hpp"

namespace CLI {
class App;
class Validator;
}  // namespace CLI

namespace smctune {

/// Options shared by every subcommand that simulates: numerical settings and overrides.
struct RunArgs {
  std::optional<std::string> controller;  ///< preset name (default RBFDOSPNFTSM)
  std::optional<std::string> gains_file;
  std::vector<std::string> set;  ///< dotted-path assignments into the gain set
  std::optional<std::string> reference_filter;
  std::optional<std::string>
      realisation;  ///< continuous | discrete (core/discrete_realisation.hpp)
  std::optional<double> sample_time;
  std::optional<double> duration;
  std::string integrator = "rk4";
  int substeps = 1;
  double rtol = 1e-9;
  double atol = 1e-12;
  std::optional<double> u_limit;
};

struct SimulateArgs {
  RunArgs run;
  std::optional<std::string> scenario;  ///< default paper-4.1
  std::optional<std::string> ensemble;  ///< instead of scenario: an ensemble file and
  std::optional<long long> sample;      ///< the index of its sample
  std::optional<std::string> out_dir;
  bool force = false;  ///< replace a non-empty --out (cli/study_dir.hpp)
  bool plots = false;  ///< the run's figures into DIR/plots (needs out_dir)
};

struct PaperArgs {
  RunArgs run;  ///< only integrator and substeps are options of `paper`
  std::optional<std::string> out_dir;
  bool force = false;
  bool plots = false;  ///< figures 3-15 into DIR/plots (needs out_dir)
};

/// The reference filter tune and pareto start a preset from when --reference-filter is not
/// given (simulate and a preset itself use the preset's, fd). Not fd: the paper's RBFDOSPNFTSM
/// gains with fd fail on tune's default scenario paper-4.2 (b_hat_floor at t = 1.008 s), so
/// they could not normalise the cost. The tuned set records its filter, and every comparison
/// (tune's robustness check, validate, compare) runs the paper's gains with the set's own
/// filter (PaperSetFor, results/compare_report.hpp); the headers name it.
inline constexpr ReferenceFilter kTuneReferenceFilter = ReferenceFilter::kAtd;

struct TuneArgs {
  RunArgs run;
  /// Named scenarios; empty: paper-4.1 and paper-4.2, or none when tuning over an ensemble.
  std::vector<std::string> scenarios;
  std::optional<std::string> ensemble;  ///< robust tuning: an ensemble file (results/ensemble.hpp)
  long long train = 32;                 ///< its training samples first .. first + train - 1
  long long train_first = 0;
  std::string aggregate = "mean";   ///< see kAggregationForms (objectives/aggregate.hpp)
  double max_failure_rate = 0.0;    ///< fraction of training samples a candidate may fail on
  std::optional<std::string> free;  ///< comma-separated parameter names
  std::vector<std::string> bounds;  ///< name=lo:hi[:log|:linear]
  std::string objective = "iae=1,ise=1";
  std::vector<std::string> constraints;  ///< empty: the defaults below
  bool no_constraints = false;
  std::string algorithm = kDefaultPipeline;
  long budget = 3000;
  double max_seconds = 0.0;
  unsigned long long seed = 1;
  int starts = 2;
  int threads = 2;
  /// Threads per start for the (candidate, scenario) simulations of each evaluation and batch
  /// (TuningSetup::evaluator); 0: the threads left over by the starts,
  /// max(1, threads / min(threads, starts)). Results do not depend on it.
  int batch_threads = 0;
  std::string lanes = "on";  ///< --lanes on|off (AddLanesOption); results do not depend on it
  double validity_tol = 0.01;
  double stiffness_margin = 0.5;
  std::string out_dir = "out/tune";
  bool force = false;                 ///< replace a non-empty --out (cli/study_dir.hpp)
  std::optional<std::string> resume;  ///< continue the study in this folder
  std::vector<std::string> command;   ///< the arguments after "tune", recorded in the study
  /// batch_threads with 0 resolved; throws InputError outside 0 .. 256.
  int ResolvedBatchThreads() const;
  static constexpr const char* kDefaultPipeline = "GN_CRS2_LM,AUGLAG:LN_BOBYQA";
  /// Constraints when none is given: which set (pareto: the input constraint alone).
  bool input_constraint_only = false;
  /// The default constraints of a problem on these scenarios: DefaultInputConstraint, then
  /// tv_u<=1x and effort<=1x (unless input_constraint_only).
  std::vector<std::string> DefaultConstraints(const std::vector<Scenario>& scenarios) const;
};

/// The default absolute bound on the input: u_max<=50 (the paper's bound on the pendulum's
/// force) when every scenario's plant is the built-in pendulum; otherwise u_max<=U when every
/// scenario's actuator clips at some U (U the largest); otherwise none - no pendulum constant
/// is imposed on a user's plant.
std::optional<std::string> DefaultInputConstraint(const std::vector<Scenario>& scenarios);

/// The gain set a run uses: preset or file, then --reference-filter and --realisation, then
/// --set. Validated.
ControllerConfig ResolveController(const RunArgs& a);
/// Scenario with --sample-time / --duration applied. Validated.
Scenario ResolveScenario(const std::string& name_or_path, const RunArgs& a);
/// s with --sample-time / --duration applied. Validated.
Scenario ApplyScenarioOverrides(Scenario s, const RunArgs& a);
SimOptions ResolveSimOptions(const RunArgs& a);

/// Registers --force ("replace a non-empty --out whole") on a subcommand that writes --out.
void AddForceFlag(CLI::App* cmd, bool& force);

/// The options every command that simulates shares (controller, gains, overrides, integrator).
void AddRunOptions(CLI::App* cmd, RunArgs& a);

/// Validators of integer options: digits only and below 2^64; inside the 64-bit range.
extern const CLI::Validator kNonNegativeInteger;
extern const CLI::Validator kInteger64;
/// The non-empty items of a comma-separated list ("a,,b" -> a, b).
std::vector<std::string> SplitComma(const std::string& s);
/// Registers --lanes on|off (default on): lane-batched simulation of a command's runs.
void AddLanesOption(CLI::App* cmd, std::string& lanes);
/// BatchEvaluator lanes of a --lanes value: LaneWidth() for "on", 1 for "off".
int LaneCount(const std::string& lanes);
/// Registers the options of `tune` (shared by the command line and --resume, which re-parses
/// the command a study recorded).
void AddTuneOptions(CLI::App* cmd, TuneArgs& t);
/// The problem options tune shares with pareto: --scenario, --ensemble, --train, --train-first,
/// --aggregate, --max-failure-rate, the run options (--controller, --gains, --set, ...), --free
/// and --bounds (what MakeTuningProblem reads besides objective and constraints).
void AddProblemOptions(CLI::App* cmd, TuneArgs& t);
/// Throws InputError when cmd (tune, pareto) was given an option of robust tuning (--aggregate,
/// --train, --train-first, --max-failure-rate) without --ensemble: it would have no effect.
void CheckEnsembleOnlyOptions(const CLI::App& cmd, const TuneArgs& t);

/// Runs `simulate`; prints the metrics table to out. Throws InputError.
void RunSimulate(const SimulateArgs& a, std::ostream& out);
/// Runs `paper`: Table 3 on out; with --out, DIR/table3.json, table3.md (and the figures with
/// --plots). Returns 1 if gnuplot failed on a figure (everything else is written), else 0.
int RunPaperCommand(const PaperArgs& a, std::ostream& out);

/// Builds the tuning problem a `tune` command describes (validated; throws InputError).
/// `evaluator` runs its simulations (null: ResolvedBatchThreads() threads).
class SimulationTuningProblem;
class BatchEvaluator;
struct TuneOptions;
SimulationTuningProblem MakeTuningProblem(const TuneArgs& a,
                                          std::shared_ptr<const BatchEvaluator> evaluator = {});
TuneOptions MakeTuneOptions(const TuneArgs& a);
/// Runs `tune`: writes DIR/gains.json and DIR/history.csv; prints the result to out and
/// progress to err. Returns the process exit code.
int RunTuneCommand(const TuneArgs& a, std::ostream& out, std::ostream& err);

/// Runs `params`: the parameter table as docs/parameters.md (markdown) or one line per entry.
void PrintParameters(bool markdown, std::ostream& out);

/// Entry point of the smctune executable.
int SmctuneMain(int argc, char** argv);

}  // namespace smctune
