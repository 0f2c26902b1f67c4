#pragma once
// `smctune compare`: tuned gain sets against the paper's gains on scenario variants.
//
//   smctune compare --gains A.json [--gains B.json ...] [--scenario NAME[:FILTER] ...] [--out DIR]
//                   [--validation VDIR] [--realisation]
//
// Every set (and the paper's Table 2 preset of the first set's controller) is re-simulated on
// each variant (RK4, one step per control period, trajectories recorded); the checks are
// computed fresh (objectives/checks.hpp); DIR/comparison.json, DIR/report.md (rendered from the
// JSON) and DIR/plots/ (data, gnuplot scripts, PNG/SVG) are written. See
// results/compare_report.hpp. With --validation VDIR (a `validate --out` folder) the report adds
// the held-out verdict of the same sets (results/compare_validation.hpp). A gain set whose folder
// holds a history.csv (every tune writes one beside gains.json) gets a convergence figure and
// table (results/compare_history.hpp); a malformed history.csv is bad input. Bad input throws
// InputError before anything is written (exit code 2 in SmctuneMain).

#include <iosfwd>
#include <string>
#include <vector>

#include "results/compare_report.hpp"

namespace smctune {

struct CompareArgs {
  std::vector<std::string> gains_files;  ///< at least one
  std::vector<std::string> scenarios;    ///< variants; empty: DefaultCompareVariants()
  std::string out_dir = "out/compare";
  std::string validation_dir;  ///< a validate output folder; "" for none
  bool force = false;          ///< replace a non-empty out_dir (cli/study_dir.hpp)
  /// Also the local sensitivities of every set on the first variant (~4 x free parameters
  /// evaluations per set; cli/cli_sensitivity.hpp), in comparison.json and report.md.
  bool sensitivity = false;
  /// Also every set (the paper's too) in the other realisation (continuous <-> discrete), each
  /// twin right after its set: the two realisations side by side (docs/export.md).
  bool realisation = false;
};

inline constexpr double kCompareStiffnessMargin = 0.5;
inline constexpr double kCompareValidityTolerance = 0.01;
/// Metrics of the integrator-validity check.
const std::vector<std::string>& CompareValidityMetrics();

/// Loads and validates the sets and variants (no simulation, nothing written). The paper set
/// comes first. Throws InputError naming the offending file or variant.
CompareData PrepareCompare(const CompareArgs& a);
/// Simulates every (variant, set) pair with trajectories, then computes the checks of each set.
void RunCompareSimulations(CompareData& d);

/// The local sensitivities of every set on the first variant (compare --sensitivity).
Json CompareSensitivityJson(const CompareData& d);

/// Runs `compare`. Returns 0, or 1 if gnuplot failed on a figure (everything else is written).
/// Throws InputError for bad input, before writing anything.
int RunCompareCommand(const CompareArgs& a, std::ostream& out, std::ostream& err);

}  // namespace smctune
