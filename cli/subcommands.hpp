// The subcommands of `smctune`, one record each: SmctuneMain registers and runs them from this
// table, and the help, flag and bad-input tests and docs/cli.md (CliMarkdown) iterate it, so a
// new subcommand is one record here and cannot be left out of them.
#pragma once

#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace smctune {

/// What a parsed subcommand runs with: the process arguments (for the commands that record
/// their own command line), the --report request of the commands that take one, the streams.
struct CommandContext {
  int argc = 0;
  char** argv = nullptr;
  const std::optional<std::string>* report = nullptr;
  std::ostream* out = nullptr;
  std::ostream* err = nullptr;
};

/// Runs a parsed subcommand; returns the exit code (InputError: exit 2, printed by main).
using CommandRunner = std::function<int(const CommandContext&)>;

struct Subcommand {
  const char* name;
  const char* help;
  bool distributed;  ///< every MPI rank runs it (rank 0 shares work items); else rank 0 only
  bool report;       ///< takes --report[=R]: the HTML page over its --out once written
  /// Adds the subcommand's options to cmd, bound to arguments it owns; returns its runner.
  std::function<CommandRunner(CLI::App* cmd)> add;
};

/// Every subcommand, in the order of `smctune --help`.
const std::vector<Subcommand>& Subcommands();

/// The command line with every subcommand registered (what SmctuneMain parses).
struct CommandLine {
  std::unique_ptr<CLI::App> app;
  std::vector<CLI::App*> commands;  ///< parallel to Subcommands()
  std::vector<CommandRunner> runners;
  std::optional<std::string> report;  ///< --report[=R] of the command that ran
};
std::unique_ptr<CommandLine> MakeCommandLine();

/// docs/cli.md: every subcommand with its options, types, defaults and help, from the
/// registration itself (`smctune --cli-markdown` prints it; a test keeps the file current).
std::string CliMarkdown();

}  // namespace smctune
