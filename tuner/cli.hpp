#pragma once
// The smctune command line (CLI11). Each subcommand parses into a plain struct whose unset
// values are std::optional, is resolved into validated configuration by a function that can be
// tested without a process, and then runs. Exit codes: 0 success, 2 bad input (one-line message
// on stderr, nothing written), 1 an internal error.

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "core/controller.hpp"
#include "core/scenario.hpp"
#include "core/simulator.hpp"

namespace smctune {

/// Options shared by every subcommand that simulates: numerical settings and overrides.
struct RunArgs {
  std::optional<std::string> controller;  ///< preset name (default RBFDOSPNFTSM)
  std::optional<std::string> gains_file;
  std::vector<std::string> set;  ///< dotted-path assignments into the gain set
  std::optional<std::string> reference_filter;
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
  std::string scenario = "paper-4.1";
  std::optional<std::string> out_dir;
};

/// The gain set a run uses: preset or file, then --reference-filter, then --set. Validated.
ControllerConfig ResolveController(const RunArgs& a);
/// Scenario with --sample-time / --duration applied. Validated.
Scenario ResolveScenario(const std::string& name_or_path, const RunArgs& a);
SimOptions ResolveSimOptions(const RunArgs& a);

/// Runs `simulate`; prints the metrics table to out. Throws InputError.
void RunSimulate(const SimulateArgs& a, std::ostream& out);

/// Entry point of the smctune executable.
int SmctuneMain(int argc, char** argv);

}  // namespace smctune
