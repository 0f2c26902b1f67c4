#pragma once
// `smctune compare --validation DIR`: the held-out verdict of a `validate` run (DIR holds its
// validation.json, results/validation.hpp) for the compared sets, as one section of compare's
// report and a "validation" block of comparison.json.
//
// Matching: every compared set but the paper's must be a set of the validation with the same
// gain_set_fnv1a64 (GainSetHash: the same gains, whatever the file's name, path or annotation);
// the validation may hold more sets (they are not shown). Block layout:
//   {"directory": DIR (as given), "report": DIR/report.md relative to compare's output folder,
//    "ensemble": {"file", "seed", "first", "samples"} (as recorded), "win_rule",
//    "cdf_png": the IAE CDF figure relative to compare's output folder | null (not rendered),
//    "sets": [{"set": compare's id, "label": compare's label, "validation_set": its id there,
//              "validation_label", "against": the id of its paper set there, "samples", "ok",
//              "failures": {kind: count}, "failures_where_paper_succeeds",
//              "iae_win_rate": {"wins", "n", "rate", "ci95"},
//              "p90_ratio_vs_paper": {"iae", "effort", "tv_u"} (null where n/a),
//              "verdict": validate's (ValidationVerdictJson; recomputed by the same function
//              for a validation.json without one)}]}
// Bad input throws InputError with one line, before compare writes anything: DIR missing or not
// a folder, no DIR/validation.json, a file that is not validate's (report != "smctune validate",
// a set without gain_set_fnv1a64, a field the section reads missing or of the wrong type), a
// compared set it does not hold.

#include <string>
#include <vector>

#include "results/compare_report.hpp"
#include "results/json_io.hpp"

namespace smctune {

/// Reads DIR/validation.json and matches it to sets (sets[0], the paper's, is skipped).
/// out_dir is compare's output folder (for the relative links).
Json CompareValidationJson(const std::string& dir, const std::vector<CompareSet>& sets,
                           const std::string& out_dir);
/// "## Held-out validation": the verdict table of the block above ("" for a null block).
std::string CompareValidationMarkdown(const Json& block);

}  // namespace smctune
