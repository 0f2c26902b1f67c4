#pragma once
// `smctune export`: a gain set as a C99 controller (results/c_export.hpp, docs/export.md).
//
//   smctune export --gains G.json [--scenario S] --out DIR [--prefix NAME] [--real double|float]
//                  [--force]
//
// Writes DIR/NAME.h, DIR/NAME.c, DIR/README.md and DIR/replay.c through DIR.partial renamed to
// DIR at the end (cli/study_dir.hpp). The scenario (default paper-4.1) gives Ts, the design
// model, the input limit and x0[1]. Bad input (an unreadable gain set, an invalid prefix, a
// design-model expression the translation does not know) throws InputError before anything is
// created (exit code 2).

#include <iosfwd>
#include <optional>
#include <string>

namespace CLI {
class App;
}

namespace smctune {

struct ExportArgs {
  std::string gains_file;
  std::optional<std::string> scenario;  ///< default paper-4.1
  std::string out_dir;
  std::string prefix = "smc";
  std::string real = "double";
  bool force = false;
};

/// Registers the `export` subcommand on app.
void AddExportOptions(CLI::App* cmd, ExportArgs& a);
/// Runs `export`; prints what it wrote to out. Throws InputError for bad input.
int RunExportCommand(const ExportArgs& a, std::ostream& out);

}  // namespace smctune
