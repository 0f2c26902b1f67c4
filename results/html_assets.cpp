// The files of a report folder beside index.html (results/html_report.hpp): the project's script
// and style, and the libraries copied from their Debian packages.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "results/html_report.hpp"

namespace smctune {

const std::vector<ReportLibrary> kReportLibraries = {
    {"dygraph.min.js", "libjs-dygraphs", "dygraphs/dygraph.min.js"},
    {"dygraph.min.js.map", "libjs-dygraphs", "dygraphs/dygraph.min.js.map"},
    {"dygraph.min.css", "libjs-dygraphs", "dygraphs/dygraph.min.css"},
    {"dygraph.min.css.map", "libjs-dygraphs", "dygraphs/dygraph.min.css.map"},
    {"d3.min.js", "libjs-d3", "d3/d3.min.js"},
};

std::string ReportLibraryRoot() {
  const char* env = std::getenv("SMCTUNE_JAVASCRIPT_DIR");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string("/usr/share/javascript");
}

namespace {

bool Readable(const std::string& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec) && std::ifstream(p, std::ios::binary).good();
}

std::string Slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (!in.good() && !in.eof()) throw InputError("report: cannot read " + p);
  return ss.str();
}

}  // namespace

std::string ReadReportInput(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError("report: cannot read " + path + ": not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError("report: cannot read " + path + ": " + ec.message());
  if (static_cast<long long>(size) > kMaxReportInputBytes)
    throw InputError("report: cannot read " + path + ": " + std::to_string(size) +
                     " bytes exceeds the " + std::to_string(kMaxReportInputBytes) + "-byte limit");
  return Slurp(path);
}

void CheckReportLibraries() {
  const std::string root = ReportLibraryRoot();
  for (const ReportLibrary& l : kReportLibraries) {
    const std::string p = root + "/" + l.path;
    if (!Readable(p))
      throw InputError(std::string("report: ") + p + " not found: install the Debian package " +
                       l.package + " (apt-get install " + l.package + ")");
  }
}

void WriteReportFiles(const ReportPage& page, const std::string& dir) {
  CheckReportLibraries();
  const std::string root = ReportLibraryRoot();
  EnsureOutputDir(dir + "/lib");
  for (const ReportLibrary& l : kReportLibraries)
    WriteFileAtomic(dir + "/lib/" + l.file, Slurp(root + "/" + l.path));
  // The libraries' licences, from their packages' copyright files when installed.
  for (const char* pkg : {"libjs-dygraphs", "libjs-d3"}) {
    const std::string c = std::string("/usr/share/doc/") + pkg + "/copyright";
    if (Readable(c)) WriteFileAtomic(dir + "/lib/" + pkg + ".copyright", Slurp(c));
  }
  WriteFileAtomic(dir + "/smctune-report.js", std::string(ReportScriptText()));
  WriteFileAtomic(dir + "/smctune-report.css", std::string(ReportStyleText()));
  WriteFileAtomic(dir + "/index.html", ReportHtml(page));
}

}  // namespace smctune
