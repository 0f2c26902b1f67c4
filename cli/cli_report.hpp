#pragma once
// `smctune report DIR... --out R`: one HTML page over the folders of a study
// (results/html_report.hpp), and `--report[=R]` on tune, validate, compare, pareto and
// sensitivity, which writes that page over the command's own folder once it has written it.

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace smctune {

struct ReportArgs {
  std::vector<std::string> dirs;  ///< study folders, at least one
  std::string out_dir = "out/report";
  bool force = false;  ///< replace a non-empty out_dir (cli/study_dir.hpp)
};

void AddReportOptions(CLI::App* cmd, ReportArgs& a);
/// Reads every folder, then writes R (as R.partial, renamed at the end) and prints where the
/// page is and each verdict's first line. Throws InputError (nothing written) for a folder that
/// is no study, unreadable inputs, a missing library, or an R that cannot be written.
int RunReportCommand(const ReportArgs& a, std::ostream& out);

/// Registers --report[=R] on a command that writes --out DIR: without a value the page goes to
/// DIR/report.
void AddReportOption(CLI::App* cmd, std::optional<std::string>& report);
/// The page folder of --report for a command writing out_dir ("" when not asked for).
std::string ReportFolderFor(const std::optional<std::string>& report, const std::string& out_dir);
/// Before the command runs: throws InputError for a --report that cannot be honoured (a library
/// missing, R the command's own folder, R not empty without --force).
void CheckReportRequest(const std::optional<std::string>& report, const std::string& out_dir,
                        bool force);
/// After the command returned rc: on success (rc 0, MPI rank 0) with --report, writes the page
/// over out_dir. Returns rc.
int FinishWithReport(int rc, const std::optional<std::string>& report, const std::string& out_dir,
                     bool force, std::ostream& out);

}  // namespace smctune
