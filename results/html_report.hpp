#pragma once
// `smctune report`: one HTML page over the folders of a study (tune, validate, compare, pareto,
// sensitivity), to browse offline.
//
// The page folder R holds
//   index.html         the page: the verdicts first, then one section per folder, and the data
//                      of every figure as one JSON block (#smctune-data)
//   smctune-report.js  the project's figure set-up (results/html/report_core.js and
//                      report_svg.js, built into smctune)
//   smctune-report.css its style (results/html/report.css)
//   lib/               the libraries, copied from their Debian packages when the page is
//                      written (kReportLibraries): dygraphs for time series, d3 for the rest,
//                      with their licences
// Nothing is fetched at view time: index.html opens from file:// with every script beside it.
//
// What each folder contributes (DetectStudyFolder tells them apart by their files):
//   tune (gains.json + history.csv): the verdict from the gains' tuning annotation; convergence
//     (best feasible cost so far, BestSoFar, and every evaluation, per start); the free gains
//     against their bounds (paper and tuned); parallel coordinates of every evaluation.
//   compare (comparison.json + plots/*.dat): the verdict (VerdictMarkdown); per scenario variant
//     the trajectories x1 with r, x1 - r, u, s and d_hat with d of every set, the paper's gains
//     drawn first, zoom synchronised across the variant's figures.
//   validate (validation.json + samples.csv): the verdict table; the CDF of IAE per set, the
//     paired scatter with y = x, box plots of effort and tv_u (BoxStatistics), the IAE ratio
//     against each drawn parameter (the most influential first, InfluenceOf).
//   pareto (front.json + report.md): the verdict of report.md; the front in every pair of
//     objectives with the paper and the knee marked, gains on hover; the free gains along the
//     front (parallel coordinates); the hypervolume in the caption.
//   sensitivity (sensitivity.json): the verdict; per metric the local elasticities ranked with
//     their error estimate, and Morris mu* against sigma.
// Axes are fitted to the data (FitAxis, results/plot_axes.hpp); text numbers have at most 4
// significant digits (RoundDigits: the reports' longer decimals are rounded for display, the JSON
// keeps every digit); each figure has a one-line caption. Signal names and units come from
// SignalLabelsOf, the one place that knows them.
//
// Figure specs (#smctune-data "figures", drawn by smctune-report.js):
//   {"kind": "series", "x_label", "y_label", "log_x", "log_y", "y_axis" (optional {lo, hi}),
//    "group" (figures that zoom together, or null), "height", "lines": [{"table", "x", "y", "name",
//    "color", "width", "dash", "points" (markers only), "step"}]}; a line reads columns x and y of
//    "tables"[table] ({COLUMN: [number or null]}).
//   {"kind": "scatter" | "bars", "initial", "views": [{"label", ...}]}: a selector switches
//    views. scatter view: {"x_label", "y_label", "x_axis", "y_axis" ({lo, hi, log}), "note",
//    "series": [{"name", "color", "marker" (dot|square|ring|diamond), "size", "points":
//    [[x, y]], "tips": [text] | absent, "labels": [text] | absent}], "lines": [{"kind":
//    "diagonal" | "h" | "v", "value"}]}. bars view: {"x_label", "x_axis", "note", "bars":
//    [{"name", "value" | null, "err", "color", "tip", "missing"}]}.
//   {"kind": "box", "panels": [{"title", "y_label", "y_axis", "boxes": [{"name", "color", "n",
//    "q1", "median", "q3", "whisker_low", "whisker_high", "outliers"}]}]}
//   {"kind": "parallel", "axes": [{"name", "lo", "hi", "log"}], "lines_label", "lines": [{"v":
//    [value per axis], "c": colour position 0..1}], "highlights": [{"name", "v", "color",
//    "width", "dash", "tip"}]}
//   {"kind": "bounds", "marks": [{"name", "color", "marker"}], "rows": [{"name", "lo", "hi",
//    "log", "values": [one per mark, or null]}]}

#include <string>
#include <string_view>
#include <vector>

#include "results/json_io.hpp"
#include "results/plot_axes.hpp"

namespace smctune {

enum class StudyKind { kTune, kValidate, kCompare, kPareto, kSensitivity };

struct StudyFolder {
  StudyKind kind = StudyKind::kTune;
  std::string dir;
};

/// What `dir` holds: comparison.json (compare), validation.json (validate), front.json (pareto),
/// sensitivity.json (sensitivity), or gains.json with history.csv (tune). Throws InputError
/// naming the folder and the files looked for when it is none of them or cannot be read.
StudyFolder DetectStudyFolder(const std::string& dir);
/// "tune", "validate", ...
std::string StudyKindName(StudyKind k);

struct ReportFigure {
  std::string id;       ///< HTML id, unique in the page
  std::string caption;  ///< one line saying what the figure shows (plain text)
  Json spec;            ///< the figure spec above
  std::string heading;  ///< a sub-heading shown before the figure ("" for none)
};

struct ReportSection {
  std::string id;          ///< HTML id
  std::string title;       ///< heading
  std::string dir;         ///< the folder it comes from
  std::string verdict_md;  ///< the verdict in the report's own words (Markdown)
  std::string summary;     ///< the verdict in one line for the terminal (plain text)
  std::string body_md;     ///< text after the verdict in the section (Markdown), may be empty
  std::vector<ReportFigure> figures;
};

struct ReportPage {
  std::vector<ReportSection> sections;  ///< in the order the page shows them
  Json tables = Json::object();         ///< the shared data tables of "series" lines
};

/// Names and units of the signals a figure labels: the scenario's (core/units.hpp).
using SignalLabels = SignalUnits;
/// The labels of a scenario (its JSON as ScenarioToJson writes it; null: the built-in pendulum):
/// SignalUnitsOf (results/json_io.hpp).
inline SignalLabels SignalLabelsOf(const Json& scenario) { return SignalUnitsOf(scenario); }

/// The sections of each folder. Each throws InputError naming the file for unreadable or
/// malformed inputs. `n` numbers the folder in the page (ids and table names stay unique);
/// the data of "series" lines go into `tables`.
ReportSection TuneSection(const std::string& dir, int n, Json& tables);
ReportSection CompareSection(const std::string& dir, int n, Json& tables);
ReportSection ValidateSection(const std::string& dir, int n, Json& tables);
ReportSection ParetoSection(const std::string& dir, int n, Json& tables);
ReportSection SensitivitySection(const std::string& dir, int n, Json& tables);

/// Every folder's section, validate first, then compare, tune, pareto and sensitivity (the
/// order the verdicts carry weight in), each kind in the order given.
ReportPage BuildReportPage(const std::vector<std::string>& dirs);

/// index.html of a page.
std::string ReportHtml(const ReportPage& page);

// ---- text ----------------------------------------------------------------------------------

/// & < > " ' as entities.
std::string HtmlEscape(const std::string& s);
/// Every decimal number of the text with more than 4 significant digits rounded to 4 (%.4g);
/// integers, numbers inside words or paths ("4.12345.json", "v0.1.0") and code spans are kept.
std::string RoundDigits(const std::string& text);
/// The Markdown the reports write, as HTML: headings, paragraphs, "- " lists (two levels),
/// tables, **bold**, *emphasis*, `code`; links keep their text only (the page has no targets for
/// them) and images are dropped (the page draws its own figures). Numbers go through
/// RoundDigits.
std::string MarkdownToHtml(const std::string& md);
/// The section of md under the heading "## TITLE" (without the heading), up to the next "## "
/// heading; "" when there is none.
std::string MarkdownSection(const std::string& md, const std::string& title);
/// j[key] when j is an object that holds key, else null: how the sections read study files,
/// so a file that lacks a key gives a null (and at worst a type error, reported as bad input)
/// instead of indexing what is not there.
const Json& Field(const Json& j, const std::string& key);
/// %.4g, "n/a" for a non-finite value.
std::string Sig4(double v);
/// v rounded to 6 significant digits (what figure data keep; NaN and infinities give null).
Json PlotValue(double v);

// ---- files ---------------------------------------------------------------------------------

/// Largest data file a section reads (samples.csv of a large validation, plots/*.dat).
inline constexpr long long kMaxReportInputBytes = 1LL << 30;
/// The text of a regular file of at most kMaxReportInputBytes. Throws InputError naming the file
/// and the reason.
std::string ReadReportInput(const std::string& path);

struct ReportLibrary {
  const char* file;     ///< name inside R/lib/
  const char* package;  ///< the Debian package that ships it
  const char* path;     ///< its path under the JavaScript root
};
/// The libraries copied into R/lib/: dygraphs 2 and d3 3, minified, with source maps and
/// licences.
extern const std::vector<ReportLibrary> kReportLibraries;
/// The root the libraries are read from: $SMCTUNE_JAVASCRIPT_DIR, else /usr/share/javascript
/// (licences: /usr/share/doc/PACKAGE/copyright).
std::string ReportLibraryRoot();
/// Throws InputError naming the first missing library and the package to install.
void CheckReportLibraries();
/// The project's figure script (results/html/report_core.js and report_svg.js, concatenated) and
/// style (report.css), built in.
std::string_view ReportScriptText();
std::string_view ReportStyleText();
/// Writes index.html, the project's script and style and lib/ into dir (which must exist).
void WriteReportFiles(const ReportPage& page, const std::string& dir);

}  // namespace smctune
