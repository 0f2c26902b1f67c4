#include "cli/cli_report.hpp"

#include <CLI/CLI.hpp>
#include <filesystem>
#include <ostream>

#include "cli/cli.hpp"
#include "cli/mpi.hpp"
#include "cli/study_dir.hpp"
#include "core/math.hpp"
#include "results/html_report.hpp"

namespace smctune {

namespace {

bool SamePath(const std::string& a, const std::string& b) {
  std::error_code ea, eb;
  const auto pa = std::filesystem::weakly_canonical(a, ea);
  const auto pb = std::filesystem::weakly_canonical(b, eb);
  return !ea && !eb && pa == pb;
}

int WritePage(const std::vector<std::string>& dirs, const std::string& out_dir, bool force,
              std::ostream& out) {
  CheckReportLibraries();
  for (const std::string& d : dirs)
    if (SamePath(d, out_dir))
      throw InputError("report: --out " + out_dir + " is one of the study folders it reads");
  const ReportPage page = BuildReportPage(dirs);  // every input read before anything is written
  OutputRun run(out_dir, force);
  WriteReportFiles(page, run.work());
  run.Commit();
  std::size_t figures = 0;
  for (const ReportSection& s : page.sections) figures += s.figures.size();
  out << "wrote " << run.final() << "/index.html: " << page.sections.size() << " section(s), "
      << figures << " figure(s); open file://"
      << std::filesystem::absolute(run.final() + "/index.html").lexically_normal().string() << "\n";
  for (const ReportSection& s : page.sections)
    out << "  " << s.title << ": " << RoundDigits(s.summary) << "\n";
  return 0;
}

}  // namespace

void AddReportOptions(CLI::App* cmd, ReportArgs& a) {
  cmd->add_option("dirs", a.dirs, "study folders")->required();
  cmd->add_option("--out", a.out_dir, "page folder: R/index.html and its scripts")
      ->capture_default_str();
  AddForceFlag(cmd, a.force);
}

int RunReportCommand(const ReportArgs& a, std::ostream& out) {
  return WritePage(a.dirs, a.out_dir, a.force, out);
}

void AddReportOption(CLI::App* cmd, std::optional<std::string>& report) {
  cmd->add_option("--report", report,
                  "also write the HTML page over --out DIR (smctune report): into R, or "
                  "DIR/report when given without a value")
      ->expected(0, 1);
}

std::string ReportFolderFor(const std::optional<std::string>& report, const std::string& out_dir) {
  if (!report) return "";
  return report->empty() ? out_dir + "/report" : *report;
}

void CheckReportRequest(const std::optional<std::string>& report, const std::string& out_dir,
                        bool force) {
  if (!report) return;
  CheckReportLibraries();
  const std::string r = ReportFolderFor(report, out_dir);
  if (SamePath(r, out_dir))
    throw InputError("--report " + r + " is the command's own --out folder; give another one");
  std::error_code ec;
  if (!report->empty() && !force && std::filesystem::exists(r, ec) &&
      !(std::filesystem::is_directory(r, ec) && std::filesystem::is_empty(r, ec)))
    throw InputError("--report " + r + " exists and is not empty (--force replaces it)");
}

int FinishWithReport(int rc, const std::optional<std::string>& report, const std::string& out_dir,
                     bool force, std::ostream& out) {
  if (rc != 0 || !report || MpiRank() != 0) return rc;
  return WritePage({out_dir}, ReportFolderFor(report, out_dir), force, out);
}

}  // namespace smctune
