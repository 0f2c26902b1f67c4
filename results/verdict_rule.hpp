#pragma once
// The one rule that names a gain set better than the paper's, used by every verdict: validate's
// held-out verdict (validation.json "verdict", report.md, the report page), compare's verdict
// per scenario (comparison.json "verdict") and compare --validation's held-out section.
//
//   primary   the set's headline comparison: validate's IAE win rate (WinVerdict: wins, loses,
//             inconclusive, no data), compare's cost under the set's objective (better, worse,
//             equal within kCompareWorseThresholdPct).
//   limits    every run-metric constraint recorded in the set's tuning annotation ("tuned",
//             e.g. effort@quantile:0.9<=1x), every constraint the user named on the command
//             line ("user"), and, for iae and effort when no constraint names them, the default
//             "METRIC<=1x" ("default": no worse than the paper's, within the threshold
//             kVerdictDefaultTolerance). Each is read on the report's reading of the metric
//             (validate: the held-out p90 and its ratio to the paper's p90; compare: the one
//             run and its ratio to the paper's run): a relative limit (Fx) against the ratio,
//             an absolute one against the value.
//   verdict   better   the primary wins and every limit holds;
//             trades   the primary wins and some limit is exceeded (the text names each, e.g.
//                      "trades: p90 effort 18.65x the paper's (limit 1x)");
//             worse    the primary loses, or it is neutral and some limit is exceeded;
//             NEUTRAL  the primary is neutral and every limit holds ("inconclusive" for
//                      validate, "equal" for compare);
//             no data  no primary reading (validate without a comparable sample).
// A limit without a reading (no successful sample, a paper value of 0) is listed, never
// counted as exceeded; a constraint on something the report does not read (a design metric in
// validate) is not listed.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "objectives/cost.hpp"
#include "results/json_io.hpp"

namespace smctune {

/// The slack of a default limit (iae<=1x, effort<=1x): a ratio up to 1 + this still holds.
inline constexpr double kVerdictDefaultTolerance = 1e-3;
/// The metrics held to the default limit "<=1x" when no constraint names them.
const std::vector<std::string>& VerdictDefaultMetrics();

enum class VerdictPrimary { kWins, kLoses, kNeutral, kNoData };

/// What a report reads of one metric: its value and its ratio to the paper's (each nullopt when
/// there is none).
struct VerdictReading {
  std::optional<double> value, ratio;
};
/// nullopt: the report does not read this metric (the limit is not listed).
using VerdictReader = std::function<std::optional<VerdictReading>(const std::string& metric)>;

struct VerdictLimit {
  std::string metric;
  std::string constraint;  ///< its text as given, e.g. "effort@quantile:0.9<=1x"; "iae<=1x"
  std::string source;      ///< "tuned" | "user" | "default"
  bool relative = false;   ///< the limit is a multiple of the paper's (read on the ratio)
  ConstraintSense sense = ConstraintSense::kAtMost;
  double limit = 0.0;
  std::optional<double> reading;  ///< the ratio (relative) or the value (absolute)
  /// nullopt without a reading.
  std::optional<bool> Within() const;
};

/// The limits of a set (above): tuned and user constraint texts (each parsed with
/// ParseConstraint: a bad text throws InputError naming it), then the defaults.
std::vector<VerdictLimit> VerdictLimits(const std::vector<std::string>& tuned,
                                        const std::vector<std::string>& user,
                                        const VerdictReader& read);

struct SetVerdict {
  std::string word;  ///< better | trades | worse | NEUTRAL | no data
  std::string text;  ///< the word and, if any, the limits exceeded with their readings
  std::vector<VerdictLimit> limits;
};

/// The verdict above. reading_prefix names the reading in the text ("p90 " for validate, ""
/// for one run); neutral is the word of a neutral primary with every limit held.
SetVerdict JudgeSet(VerdictPrimary primary, std::vector<VerdictLimit> limits,
                    const std::string& reading_prefix, const std::string& neutral);

/// {"verdict", "text", "limits": [{"metric", "constraint", "source", "relative", "limit",
/// "reading", "within"}]} (null where there is no reading).
Json SetVerdictJson(const SetVerdict& v);

}  // namespace smctune
