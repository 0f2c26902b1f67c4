// The report page (results/html_report.hpp): which folder is which, the order of the sections,
// the signal labels, and index.html itself.
#include <algorithm>
#include <filesystem>

#include "results/html_report.hpp"
#include "results/run_io.hpp"

namespace smctune {

namespace {

bool IsFile(const std::string& p) {
  std::error_code ec;
  return std::filesystem::is_regular_file(p, ec);
}

// The page's order of the verdicts and of the sections.
constexpr StudyKind kVerdictOrder[] = {StudyKind::kValidate, StudyKind::kCompare, StudyKind::kTune,
                                       StudyKind::kPareto, StudyKind::kSensitivity};
constexpr StudyKind kSectionOrder[] = {StudyKind::kTune, StudyKind::kCompare, StudyKind::kValidate,
                                       StudyKind::kPareto, StudyKind::kSensitivity};

}  // namespace

std::string StudyKindName(StudyKind k) {
  switch (k) {
    case StudyKind::kTune:
      return "tune";
    case StudyKind::kValidate:
      return "validate";
    case StudyKind::kCompare:
      return "compare";
    case StudyKind::kPareto:
      return "pareto";
    case StudyKind::kSensitivity:
      return "sensitivity";
  }
  return "?";
}

StudyFolder DetectStudyFolder(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError("report: " + dir + " is not a folder (give the --out folder of tune, " +
                     "validate, compare, pareto or sensitivity)");
  const std::pair<const char*, StudyKind> marks[] = {{"comparison.json", StudyKind::kCompare},
                                                     {"validation.json", StudyKind::kValidate},
                                                     {"front.json", StudyKind::kPareto},
                                                     {"sensitivity.json", StudyKind::kSensitivity}};
  for (const auto& [file, kind] : marks)
    if (IsFile(dir + "/" + file)) return {kind, dir};
  if (IsFile(dir + "/gains.json") && IsFile(dir + "/history.csv")) return {StudyKind::kTune, dir};
  throw InputError("report: " + dir +
                   " holds none of comparison.json, validation.json, front.json, "
                   "sensitivity.json, or gains.json with history.csv");
}

ReportPage BuildReportPage(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw InputError("report: give at least one study folder");
  std::vector<StudyFolder> folders;
  std::vector<std::filesystem::path> seen;
  for (const std::string& d : dirs) {
    folders.push_back(DetectStudyFolder(d));  // a folder, so it has a canonical path
    std::error_code ec;
    const std::filesystem::path canon = std::filesystem::weakly_canonical(d, ec);
    if (std::find(seen.begin(), seen.end(), canon) != seen.end())
      throw InputError("report: " + d + " is given twice");
    seen.push_back(canon);
  }
  ReportPage page;
  int n = 0;
  for (StudyKind kind : kSectionOrder)
    for (const StudyFolder& f : folders) {
      if (f.kind != kind) continue;
      ++n;
      ReportSection (*build)(const std::string&, int, Json&) = nullptr;
      switch (kind) {
        case StudyKind::kTune:
          build = TuneSection;
          break;
        case StudyKind::kCompare:
          build = CompareSection;
          break;
        case StudyKind::kValidate:
          build = ValidateSection;
          break;
        case StudyKind::kPareto:
          build = ParetoSection;
          break;
        case StudyKind::kSensitivity:
          build = SensitivitySection;
          break;
      }
      try {
        page.sections.push_back(build(f.dir, n, page.tables));
      } catch (const Json::exception& e) {  // a value of the wrong type in a study file
        throw InputError("report: " + f.dir + " holds a malformed " + StudyKindName(kind) +
                         " output: " + e.what());
      }
      page.sections.back().dir = f.dir;
    }
  return page;
}

namespace {

// The sections' kinds, recovered from their ids ("tune-1", ...), for the verdict order.
StudyKind KindOf(const ReportSection& s) {
  for (StudyKind k : kSectionOrder)
    if (s.id.rfind(StudyKindName(k) + "-", 0) == 0) return k;
  return StudyKind::kTune;
}

std::string FigureHtml(const ReportFigure& f) {
  const std::string h = f.heading.empty() ? "" : "<h3>" + HtmlEscape(f.heading) + "</h3>\n";
  return h + "<figure class=\"smc-figure\" id=\"" + HtmlEscape(f.id) + "\">\n<figcaption>" +
         HtmlEscape(RoundDigits(f.caption)) +
         "</figcaption>\n<div class=\"smc-controls\"></div>\n<div class=\"smc-plot\"></div>\n"
         "<div class=\"smc-plot-notes\"></div>\n</figure>\n";
}

// JSON inside <script>: "</" would end the element and "<!--" change how it is parsed; every
// "<" (only ever inside a JSON string) becomes its escape \u003c, the same string to JSON.parse.
std::string ScriptJson(const Json& j) {
  std::string s = j.dump(-1, ' ', false, Json::error_handler_t::replace);
  std::string out;
  out.reserve(s.size());
  for (char ch : s) {  // no markup in the script element: every < as its JSON escape
    if (ch == '<')
      out += "\\u003c";
    else
      out += ch;
  }
  return out;
}

}  // namespace

std::string ReportHtml(const ReportPage& page) {
  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      "<title>smctune report</title>\n"
      "<link rel=\"stylesheet\" href=\"lib/dygraph.min.css\">\n"
      "<link rel=\"stylesheet\" href=\"smctune-report.css\">\n"
      "<script src=\"lib/dygraph.min.js\"></script>\n<script src=\"lib/d3.min.js\"></script>\n"
      "</head>\n<body>\n<h1>smctune report</h1>\n";
  h += "<p class=\"smc-meta\">smctune " + HtmlEscape(SmctuneVersion()) + " (commit " +
       HtmlEscape(SmctuneGitCommit()) + ") over ";
  for (std::size_t i = 0; i < page.sections.size(); ++i)
    h += std::string(i ? ", " : "") + "<code>" + HtmlEscape(page.sections[i].dir) + "</code> (" +
         HtmlEscape(StudyKindName(KindOf(page.sections[i]))) + ")";
  h += ". Drag across a time series or a rectangle on a scatter to zoom, double-click to reset; "
       "hover a point for its values; a legend entry shows or hides its series.</p>\n";
  h += "<nav class=\"smc-toc\"><a href=\"#verdict\">Verdict</a>";
  for (const ReportSection& s : page.sections)
    h += "<a href=\"#" + HtmlEscape(s.id) + "\">" + HtmlEscape(s.title) + "</a>";
  h += "</nav>\n<section id=\"verdict\">\n<h2>Verdict</h2>\n";
  for (StudyKind k : kVerdictOrder)
    for (const ReportSection& s : page.sections) {
      if (KindOf(s) != k) continue;
      h += "<div class=\"smc-verdict\">\n<h3>" + HtmlEscape(s.title) +
           " <span class=\"smc-meta\">" + HtmlEscape(s.dir) + "</span></h3>\n" +
           MarkdownToHtml(s.verdict_md) + "</div>\n";
    }
  h += "</section>\n";
  Json figures = Json::object();
  for (const ReportSection& s : page.sections) {
    h += "<section class=\"smc-section\" id=\"" + HtmlEscape(s.id) + "\">\n<h2>" +
         HtmlEscape(s.title) + "</h2>\n";
    if (!s.body_md.empty()) h += MarkdownToHtml(s.body_md);
    for (const ReportFigure& f : s.figures) {
      h += FigureHtml(f);
      figures[f.id] = f.spec;
    }
    h += "</section>\n";
  }
  const Json data = {{"tables", page.tables}, {"figures", figures}};
  h += "<script type=\"application/json\" id=\"smctune-data\">" + ScriptJson(data) +
       "</script>\n<script src=\"smctune-report.js\"></script>\n</body>\n</html>\n";
  return h;
}

}  // namespace smctune
