#pragma once
// `smctune sensitivity` as data and text: the JSON of a study (every number at full precision),
// report.md rendered FROM that JSON only (verdict first), the local table that `compare
// --sensitivity` embeds, and the bar/tornado figures (results/plots.hpp).
//
// sensitivity.json layout:
//   {"report": "smctune sensitivity", "controller", "objectives": [...],
//    "outputs": [{"label", "group", "metric", "base"}],
//    "parameters": [{"name", "value", "theta", "offset", "lo", "hi", "scale",
//                    "kind": "elasticity"|"semi_elasticity", "range", "stencil"}],
//    "local": {"step", "half_step",
//              "entries": [{"parameter", "output", "outcome": "ok"|"failed"|"non_positive",
//                           "failure" (null when ok), "s_h", "s_h2", "value" (= s_h2),
//                           "error" (= |s_h - s_h2|)}]}        (null numbers when not ok),
//    "morris": null | {"trajectories", "levels", "delta", "seed", "points", "failed_points",
//              "failures": [labels], "failure_counts": [points per label], "entries":
//              [{"parameter", "output", "effects", "mu", "mu_star", "sigma", "mu_star_rel" (mu* /
//              base), "sigma_rel", and of ln m: "effects_log", "mu_log", "mu_star_log",
//              "sigma_log"}]},
//    "ranking": [{"output", "local": [names by |value|], "morris": [names by mu* of ln m]}],
//    "simulations", "scenario_runs"}
// The command adds "provenance" (version, commit, command, wall_seconds): the only entries that
// differ between two runs of the same command.
// Entries are parameter-major (parameters x outputs, in the order of the two lists).

#include <string>
#include <utility>
#include <vector>

#include "objectives/sensitivity_study.hpp"
#include "results/json_io.hpp"
#include "results/plots.hpp"

namespace smctune {

Json SensitivityJson(const SensitivityStudy& s);

/// The local table: one row per parameter, one column per output, cells "S ± error" (S the
/// h/2 value), a marker for semi-elasticities and one-sided stencils, failures by label.
std::string SensitivityLocalTableMarkdown(const Json& sensitivity);
/// report.md: verdict (top 3 parameters per output, local and Morris), the local table, the
/// Morris table, definitions and the figures.
std::string SensitivityReportMarkdown(const Json& sensitivity);
/// One line per parameter whose Morris ranking rests on fewer than half the requested
/// elementary effects (r, one per trajectory): "the Morris ranking of k3 rests on 2 of 10
/// elementary effects (fewer than half: failed points drop the effects they end or start)",
/// with the fewest effects of ln m over its outputs. Empty without Morris. The report's verdict
/// and sensitivity's stderr print them.
std::vector<std::string> MorrisThinWarnings(const Json& sensitivity);

/// File stem of an output's figures: the label with every character outside [A-Za-z0-9_.-]
/// replaced by '_'.
std::string SensitivitySlug(const std::string& label);
/// Data files and figures, per output: local_SLUG (tornado of the local values, largest on
/// top) and, with Morris, morris_SLUG (mu* and sigma of ln m).
std::vector<std::pair<std::string, std::string>> SensitivityDataFiles(const Json& sensitivity);
std::vector<PlotFigure> SensitivityFigures(const Json& sensitivity);

/// The section `compare --sensitivity` appends: per set {"set": label, "sensitivity": JSON}
/// its local table on the variant named ({"set", "error": message} when the study could not
/// run, e.g. the set fails there).
std::string CompareSensitivityMarkdown(const Json& sets, const std::string& variant);

}  // namespace smctune
