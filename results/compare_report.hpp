#pragma once
// `smctune compare`: tuned gain sets against the paper's gains, as data.
//
// The command (cli/cli_compare.cpp) loads the sets, simulates every (variant, set) pair and
// computes the checks; this file turns those results into
//   - the comparison JSON (ComparisonJson): every number the report shows, at full precision;
//   - the Markdown report (CompareReportMarkdown), rendered FROM that JSON object only, with one
//     fixed format per kind of number, so report.md and comparison.json cannot disagree:
//       metric values and check figures  %.4g  (kTableValueFormat, FormatTableNumber)
//       gains and the paper's printed Table 3 values  %.6g  (kValueFormat: every digit given)
//       relative changes  3 significant digits, signed, no exponent (FormatPercent; JSON keys
//                         ending in "_pct", in percent; deviations and tolerances, which are
//                         magnitudes, unsigned)
//       integers          %lld     (evaluations, seeds, counts)
//       null              "never" for arrival_time, "n/a" otherwise
//   - the figures and their data files (CompareFigures), written by WritePlots.
// Nothing here depends on time, wall clock or absolute paths: the same inputs give the same
// bytes.
//
// The code: inputs and figures in compare_report.cpp, the JSON in compare_json.cpp, the
// Markdown in compare_markdown.cpp.
//
// report.md opens with the verdict (VerdictMarkdown, from comparison.json "verdict"): per set
// what was tuned, then one line per variant with the cost under the set's own objective (the
// tuning annotation's; without one, "iae=1,ise=1", tune's default, marked as assumed), each
// objective, effort and tv_u against the paper's, every constraint with its margin, and the list
// of metrics that got worse. A run that did not end "ok" is FAILED with its outcome, never a
// percentage (rel_change_pct is null whenever either run of a pair failed).
//
// comparison.json layout:
//   {"report": "smctune compare", "provenance": {...}, "simulation": {...},
//    "verdict": {"worse_threshold_pct", "sets": [VerdictSetJson, ...]}  (compare_verdict.cpp),
//    "convergence": [HistoryJson, ...]  (results/compare_history.hpp; sets with a history.csv),
//    "paper_controller": NAME,
//    "sets": [{"id": "paper"|"set1"..., "label", "file" (as given, null for paper),
//              "controller", "reference_filter"}],
//    "variants": [{"variant": "paper-4.2:atd", "scenario": "paper-4.2", "filter": "atd"|null,
//                  "slug", "duration", "sample_time",
//                  "runs": [{"set", "reference_filter", "outcome", "message", "metrics": {...}}],
//                  "metrics_table": [{"metric", "paper", "sets": [{"set", "value",
//                                     "rel_change_pct"}]}],
//                  "paper_table3": {"controller", "rows": [{"metric", "table3", "paper_gains",
//                                   "diff_pct", "sets": [{"set", "value", "diff_pct"}]}]}
//                                  (only for the built-in paper-4.1)}],
//    "gains": {"rows": [{"key": "gains.alpha1", "paper": v, "sets": [{"set", "value",
//                        "changed"}]}]},
//    "checks": [{"set", "all_passed", "stiffness_pass", "validity_pass",
//                "validity_max_rel_dev_pct",
//                "variants": [{"variant", "stiffness": {...}, "integrator_validity": {...},
//                              "sample_rate_sensitivity": [...]}]  (results/checks_json.hpp),
//                "tuning": {...}|null}],
//    "plots": {"directory": "plots", "decimation": {"dense_head", "bin", "rule"}, "columns"
//              (NAME[UNIT]), "data_files", "figures": [{"name",
//              "title", "variant", "script", "png", "svg"}], "gnuplot", "rendered",
//              "failures"}}

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/controller.hpp"
#include "core/scenario.hpp"
#include "objectives/checks.hpp"
#include "objectives/evaluate.hpp"
#include "results/compare_history.hpp"
#include "results/json_io.hpp"
#include "results/plots.hpp"

namespace smctune {

inline constexpr const char* kValueFormat = "%.6g";
inline constexpr const char* kTableValueFormat = "%.4g";
/// A metric is "worse" in the verdict when it is more than this many percent above the paper's
/// (every metric of the table is better when lower).
inline constexpr double kCompareWorseThresholdPct = 0.1;
/// The objective the verdict assumes for a set without a tuning annotation (tune's default).
inline constexpr const char* kCompareAssumedObjective = "iae=1,ise=1";

/// A percentage with 3 significant digits and no exponent ("-0.591%", "+103%", "+0.000123%"),
/// signed or as a magnitude.
std::string FormatPercent(double pct, bool sign = true);

/// A gain set in the comparison. The paper's set has id "paper" and no file.
struct CompareSet {
  std::string id;     ///< "paper", "set1", "set2", ...
  std::string label;  ///< legend and report label
  std::string file;   ///< path as given ("" for the paper set)
  ControllerConfig config;
  std::optional<Json> tuning;          ///< the file's "tuning" annotation, if any
  std::optional<TuneHistory> history;  ///< the tune's history.csv beside the file, if any
};

/// One scenario variant "NAME[:FILTER]".
struct CompareVariant {
  std::string spec;          ///< as given
  std::string scenario_arg;  ///< NAME
  std::optional<ReferenceFilter> filter;
  Scenario scenario;
  std::string slug;   ///< file-name stem, unique among the variants
  std::string title;  ///< for figure titles: the spec, with a scenario file's directory dropped
};

/// Parses "NAME[:FILTER]" (FILTER none|fd|atd) and loads the scenario (built-in or file).
/// Throws InputError for an unknown scenario or filter.
CompareVariant ParseCompareVariant(const std::string& spec);
/// paper-4.1, paper-4.2:atd, paper-4.2:fd.
const std::vector<std::string>& DefaultCompareVariants();
/// The paper set a comparison uses: the Table 2 preset of the first set's controller name
/// (RBFDOSPNFTSM when it is "custom") with the first set's own reference filter, so that both
/// sides of every comparison (tune's robustness check, validate, compare) run the same filter.
ControllerConfig PaperSetFor(const ControllerConfig& first);
/// The configuration a set runs with in a variant (its filter overridden by the variant's).
ControllerConfig ConfigFor(const CompareSet& set, const CompareVariant& v);

/// The checks of one set on one variant, computed by the command (objectives/checks.hpp),
/// written with the one JSON form of results/checks_json.hpp.
struct CompareVariantChecks {
  std::string variant;  ///< the variant's spec
  StiffnessReport stiffness;
  ValidityReport validity;
  std::vector<SensitivityEntry> sensitivity;
};

/// Everything a comparison computed. runs[v][i] is set i (0: paper) on variant v.
struct CompareData {
  SimOptions options;
  std::vector<CompareSet> sets;  ///< sets[0] is the paper set
  std::vector<CompareVariant> variants;
  std::vector<std::vector<Evaluation>> runs;              ///< trajectories recorded
  std::vector<std::vector<CompareVariantChecks>> checks;  ///< checks[i][v]: set i, variant v
};

/// Data file name of a run inside the plots directory: SLUG__ID.dat.
std::string CompareRunFileName(const std::string& variant_slug, const std::string& set_id);
/// CompareRunFileName of run (v, i).
std::string CompareDataFileName(const CompareData& d, std::size_t v, std::size_t i);
/// Data file of set i (>= 1) minus the paper on variant v: SLUG__ID-minus-paper.dat.
std::string CompareDiffFileName(const CompareData& d, std::size_t v, std::size_t i);
/// Convergence data file and figure stem of set i (with a history): ID_convergence.
std::string CompareHistoryFileName(const CompareData& d, std::size_t i);
/// The data files (name, text) and figures of a comparison: per variant the standard figures
/// (angle, rate, s, u, phase, dhat) of every set, SLUG_abs_e (|e| on a log axis),
/// SLUG_transient (zoom on [0, TransientEnd]) and, with at least one set, SLUG_diff (each set
/// minus the paper); per scenario that has both an :atd and an :fd variant the tracking figure
/// SLUG_tracking_atd_vs_fd; per set with a history ID_convergence.
std::vector<std::pair<std::string, std::string>> CompareDataFiles(const CompareData& d);
std::vector<PlotFigure> CompareFigures(const CompareData& d);
/// The same figures with the variant each shows ("A vs B" for a tracking figure).
struct CompareFigure {
  std::string variant;
  PlotFigure figure;
};
std::vector<CompareFigure> CompareVariantFigures(const CompareData& d);

/// The verdict of every set (comparison.json "verdict"; compare_verdict.cpp).
Json VerdictJson(const CompareData& d);
/// The verdict lines that open report.md, from the comparison JSON alone.
std::string VerdictMarkdown(const Json& comparison);
/// What a gain set's "tuning" annotation says about its tuning, as the verdict's "tuning" object
/// (compare_verdict.cpp; every entry null when the set has no annotation).
Json TuningSummaryJson(const std::optional<Json>& tuning);
/// The verdict's "- Tuned: ..." line of that object (free gains, objective, constraints,
/// pipeline, evaluations, starts, seed, training data, robustness).
std::string TunedLineMarkdown(const Json& tuning_summary);
/// The one escaper of a name or label in Markdown (every report.md, and through it the report
/// page): the text stays one line (control characters as "\n", "\xHH"), a table cell ("|"
/// escaped) and text: a backslash, a backquote, "<" opening a tag, comment or declaration, "&"
/// opening an entity, and "#" or ">" starting the text are backslash-escaped, so no label makes
/// a heading, a quote, code or HTML. Kept readable otherwise ("u_max<=50" stays).
std::string MarkdownText(const std::string& s);
/// The end of the transient window of a variant's zoom figure: 1.5 times the latest arrival
/// time of its runs, at least 0.1 s, at most 1 s (1 s when none arrived), within the duration.
double TransientEnd(const CompareData& d, std::size_t v);

/// The comparison JSON described above. plots: the result of rendering CompareFigures.
Json ComparisonJson(const CompareData& d, const PlotOutput& plots);
/// report.md, from the comparison JSON alone.
std::string CompareReportMarkdown(const Json& comparison);

/// Flattens a JSON value into ("a.b.0", leaf) pairs, in document order.
std::vector<std::pair<std::string, Json>> FlattenJson(const Json& j);
/// How the report prints a JSON number: integers with %lld, others with kValueFormat.
std::string FormatJsonNumber(const Json& v);
/// The same with kTableValueFormat for non-integers.
std::string FormatTableNumber(const Json& v);

}  // namespace smctune
