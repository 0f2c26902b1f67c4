#pragma once
// Held-out validation of gain sets on ensemble samples, as data: per-set statistics, paired
// win rates against the paper's gains, and the files `smctune validate` writes.
//
// Statistics of one set, per metric, over the samples whose outcome is ok (a failed run's
// metrics are partial and are left out; failures are counted by kind instead):
//   n, mean, p50, p90, p99 (type-7 quantiles, objectives/aggregate.hpp), max.
//   arrival_time of a run that never settles counts as the run's duration (Metrics::Get).
// Against the paper set of its controller (the Table 2 preset), per metric:
//   win rate: over the samples where at least one of the two succeeds, the set wins a sample
//     when it succeeds and the paper fails, or when both succeed and its value is strictly
//     smaller (ties are not wins; a sample where the set fails and the paper succeeds is a loss;
//     samples where both fail are left out). 95% Wilson score interval on wins / n.
//   p90 ratio: p90 of the set / p90 of the paper (each over its own ok samples; null when
//     either has none or the paper's p90 is 0).
//   failures_where_paper_succeeds: samples where the set fails and the paper succeeds.
//
// validation.json:
//   {"report": "smctune validate", "provenance": {...}, "simulation": {...},
//    "ensemble": {"file", "seed", "first", "samples", "fnv1a64" (EnsembleContentHash)},
//    "win_rule": "<the rule above in one sentence>", "confidence": 0.95,
//    "sets": [{"id": "paper"|"paper-NAME"|"set1"..., "label", "file" (null for a paper set),
//              "controller", "reference_filter" (a paper set runs its set's own),
//              "paper": ID of its paper set (null for a paper set),
//              "train": {"first", "samples"} | null  (tuning.ensemble.train of the file),
//              "tuned_on": {"file", "fnv1a64", "same_ensemble": true|false} | null (the
//              ensemble of its tuning annotation; same_ensemble: its identity is this
//              validation's; the training range overlaps only within the same ensemble),
//              "samples", "ok", "failures": {"diverged": 2, ...} (kinds with a count),
//              "failures_where_paper_succeeds" (absent for a paper set),
//              "metrics": {"iae": {"n", "mean", "p50", "p90", "p99", "max",
//                                  "p90_ratio_vs_paper" (absent for a paper set)}, ...},
//              "win_rate": {"iae": {"wins", "n", "rate", "ci95": [low, high]}, ...}}]}
//   (statistics with n = 0 are null).
//   Per set with a paper set also "objective_win_rate" ({"objective", "wins", "n", "rate",
//   "ci95"}, ObjectiveWinRate; only for a set that records tuning.objective), "constraints"
//   (its tuning.constraints) and "verdict"
//   (ValidationVerdictJson: the one rule of results/verdict_rule.hpp on the IAE win rate and
//   the held-out p90 of every constrained metric); top level "user_constraints" (--constraint).
//   Also per set "gain_set_fnv1a64" (GainSetHash: what `compare --validation` matches sets by)
//   and, for a set with a paper set, "influence" (below); top level "influence_rule" (the rule
//   in one sentence) and "plots" (results/validation_plots.hpp; null when none were written).
// Influence of the uncertain parameters on a set's advantage (InfluenceOf): over the paired
//   samples (PairedSamples: the set and its paper set both ok, both IAE > 0), y = ln(IAE of the
//   set / IAE of the paper) and, per drawn path, x = the drawn value. Spearman's rank
//   correlation rho(x, y) (SpearmanRho: ties get their average rank; rho is the Pearson
//   correlation of the ranks), null when fewer than 3 pairs, when either side has no spread, or
//   when a drawn value is not a number (a choice of strings). A parameter whose drawn values
//   take both signs also gets rho(|x|, y): an effect symmetric about 0 (an initial angle of
//   either sign) is monotone in |x| and nearly invisible to rho(x). A parameter's influence is
//   the larger of |rho(x)| and |rho(|x|)|; the most influential parameter has the largest
//   influence, the first in ensemble order on a tie, none when every rho is null:
//     "influence": {"metric": "ln(iae / paper iae)", "n": pairs,
//                   "spearman": {path: rho | null, ...} (ensemble order),
//                   "spearman_abs": {path: rho of |x|, ...} (the parameters of both signs),
//                   "most_influential": path | null, "most_influential_of": "value" | "abs"
//                   | null, "most_influential_spearman": rho of that form | null}
// samples.csv: sample, set (the set's label), outcome, one column per metric named as in
//   summary.json (empty when the outcome is not ok, when the metric does not apply, and for an
//   arrival_time that never came), then one column per drawn path.
// report.md: rendered from validation.json alone; the verdict table comes first.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/controller.hpp"
#include "core/simulator.hpp"
#include "objectives/aggregate.hpp"
#include "objectives/metrics.hpp"
#include "results/json_io.hpp"

namespace smctune {

/// One simulated (sample, set) pair (no trajectory).
struct ValidationRun {
  Outcome outcome = Outcome::kOk;
  Metrics metrics;
  double window_end = 0.0;  ///< the sample's duration, s
};

struct MetricSummary {
  std::string metric;
  long n = 0;  ///< ok samples where the metric applies
  double mean = 0.0, p50 = 0.0, p90 = 0.0, p99 = 0.0, max = 0.0;
};

struct WinRate {
  std::string metric;
  long wins = 0, n = 0;
  Interval ci95;
};

struct SetSummary {
  long samples = 0, ok = 0;
  std::vector<std::pair<std::string, long>> failures;  ///< (outcome, count), count > 0
  std::vector<MetricSummary> metrics;
  std::vector<WinRate> win_rates;          ///< empty when there is no paper to compare with
  long failures_where_paper_succeeds = 0;  ///< 0 when there is no paper
};

/// The metric's values over the ok runs where it applies, in run order (what the statistics
/// and the plots use; arrival_time of a run that never settles is its window end).
std::vector<double> OkMetricValues(std::span<const ValidationRun> runs, const std::string& metric);

/// Statistics of runs (one per sample) for the given metrics; paired with paper (same samples,
/// same order) unless paper is empty. Throws InputError if the sizes differ.
SetSummary SummariseSet(std::span<const ValidationRun> runs, std::span<const ValidationRun> paper,
                        const std::vector<std::string>& metrics);

/// The paired win rate of runs against other (same samples, same order) on metric: a sample
/// is won when runs succeeds and other fails, or both succeed and the metric is strictly
/// smaller; lost when runs fails and other succeeds; left out when both fail. nullopt when the
/// metric does not exist for one of them (observer_ise without an observer). Throws InputError
/// if the sizes differ.
std::optional<WinRate> PairedWinRate(std::span<const ValidationRun> runs,
                                     std::span<const ValidationRun> other,
                                     const std::string& metric);

/// A set in a validation. Paper sets have no file and paper_index = -1.
struct ValidationSet {
  std::string id, label, file;
  ControllerConfig config;
  int paper_index = -1;  ///< index of its paper set in ValidationData::sets
  std::optional<long long> train_first, train_samples;  ///< tuning.ensemble.train
  /// The constraints of its tuning annotation (tuning.constraints), judged by the verdict.
  std::vector<std::string> constraints;
  /// The ensemble it was tuned on (tuning.ensemble): its file as recorded and its identity,
  /// EnsembleContentHash of the recorded contents (else the recorded fnv1a64); empty when the
  /// set records no ensemble or no identity.
  std::string tuned_ensemble_file, tuned_ensemble_hash;
  /// The objective it was tuned for (tuning.objective); empty when none is recorded.
  std::string objective;
};

/// Everything a validation computed. runs[k][s] is set s on sample first + k.
struct ValidationData {
  SimOptions options;
  std::string ensemble_file;
  std::string ensemble_hash;  ///< EnsembleContentHash of ensemble_file
  SignalUnits units;          ///< the ensemble's base scenario's, for the figures' labels
  std::uint64_t seed = 1;
  long long first = 0, samples = 0;
  std::vector<ValidationSet> sets;  ///< paper sets first
  /// validate --constraint: limits every set's verdict judges besides its own constraints.
  std::vector<std::string> user_constraints;
  std::vector<Json> drawn;  ///< per sample: {path: value}
  std::vector<std::vector<ValidationRun>> runs;
};

/// The runs of set s, one per sample (column s of d.runs).
std::vector<ValidationRun> SetRuns(const ValidationData& d, std::size_t s);

/// Metric names of the validation (MetricNames(), observer_ise only if some set has it).
std::vector<std::string> ValidationMetrics(const ValidationData& d);
/// The annotation key path of a gain set's training range: tuning.ensemble.train.
inline constexpr const char* kTrainAnnotation = "tuning.ensemble.train";
/// Reads ensemble.train = {"first": K >= 0, "samples": M >= 1} from a gain set's "tuning"
/// annotation (the object under kGainSetAnnotationKey), if present. The robust tuner records
/// there the sample range it tuned on: "tuning": {"ensemble": {"file", "seed",
/// "train": {"first", "samples"}}}. Throws InputError naming the file and the key.
void ReadTrainRange(const Json& tuning, const std::string& file, ValidationSet& set);
/// Reads tuning.ensemble's file and identity into set (tuned_ensemble_file, _hash), if any.
void ReadTunedEnsemble(const Json& tuning, ValidationSet& set);
/// True when set was tuned on a recorded ensemble whose identity differs from hash.
bool TunedOnAnotherEnsemble(const ValidationSet& set, const std::string& hash);

/// FNV-1a 64 (as hex, 16 digits) of the compact text of GainSetToJson(c): equal for two files
/// that load to the same controller, whatever their annotations, names or paths.
std::string GainSetHash(const ControllerConfig& c);

/// Spearman's rank correlation of x and y (same size), ties ranked by their average rank;
/// nullopt when n < 3 or either side is constant. Throws InputError if the sizes differ.
std::optional<double> SpearmanRho(std::span<const double> x, std::span<const double> y);
/// Indices k of d.runs where set s and its paper set both succeed with IAE > 0 (s must have a
/// paper set, else the result is empty).
std::vector<std::size_t> PairedSamples(const ValidationData& d, std::size_t s);

struct ParameterInfluence {
  std::string path;                    ///< the drawn path
  std::optional<double> spearman;      ///< rho(drawn value, ln IAE ratio); see above
  std::optional<double> spearman_abs;  ///< rho(|drawn value|, ...), values of both signs only
  /// max(|rho(x)|, |rho(|x|)|) over the forms that exist; -1 when none does.
  double Influence() const;
  /// True when the |x| form is the larger (the one the influence is read from).
  bool AbsIsLarger() const;
};
struct SetInfluence {
  long n = 0;                                   ///< paired samples
  std::vector<ParameterInfluence> parameters;   ///< in ensemble order
  std::optional<std::size_t> most_influential;  ///< index into parameters
};
/// The influence of each drawn path on set s's ln IAE ratio against its paper set (above).
SetInfluence InfluenceOf(const ValidationData& d, std::size_t s);
/// The rule above, as validation.json's "influence_rule" states it.
inline constexpr const char* kInfluenceRule =
    "over the samples where the set and its paper set both succeed with IAE > 0, Spearman's rank "
    "correlation rho (average ranks for ties) between each drawn value x and ln(IAE of the set / "
    "IAE of the paper), and for a parameter drawn with both signs also between abs(x) and it; "
    "the most influential parameter has the largest abs(rho) of either form, the first in ensemble "
    "order on a tie; rho is null with fewer than 3 samples, no spread, or a non-numeric value";

/// validation.json's "pairwise": every set against every other on metric,
/// {"metric", "sets": [ids], "win_rate": [[row a: a's PairedWinRate against b, null on the
/// diagonal or where the metric does not apply]]}.
Json PairwiseJson(const ValidationData& d, const std::string& metric);
/// plots: the "plots" block (ValidationPlotsJson), null when no plots were written.
Json ValidationJson(const ValidationData& d, const Json& plots = nullptr);
std::string ValidationSamplesCsv(const ValidationData& d);
std::string ValidationReportMarkdown(const Json& validation);
/// Verdict of one win-rate object of validation.json: "wins" when the whole 95% interval lies
/// above one half, "loses" when below, else "inconclusive" ("no data" when n = 0).
std::string WinVerdict(const Json& win_rate);
/// The paired win rate of a set's own objective (cost.hpp's CompositeCost of one sample, the
/// paper's gains costing the weight sum): a sample is won when the set succeeds and the paper
/// fails, or both succeed and its cost is strictly below the weight sum; a sample where the set
/// fails and the paper succeeds is lost; samples where both fail, or where the cost is not
/// finite (a paper metric of 0), are left out. Throws InputError for a bad objective text.
WinRate ObjectiveWinRate(std::span<const ValidationRun> runs, std::span<const ValidationRun> paper,
                         const std::string& objective);
/// The verdict of one set entry of validation.json (with a paper set) under the rule of
/// results/verdict_rule.hpp: primary WinVerdict of its objective's win rate
/// ("objective_win_rate", present when the set records its objective; the IAE win rate
/// otherwise); limits its "constraints"
/// and user_constraints, read on the held-out p90 ("p90_ratio_vs_paper" for a relative limit,
/// "p90" for an absolute one). SetVerdictJson's object.
Json ValidationVerdictJson(const Json& set_entry, const std::vector<std::string>& user_constraints);
/// The verdict's text of one set entry ("trades: p90 effort 18.65x the paper's (limit 1x)"),
/// its IAE WinVerdict for a validation.json without "verdict".
std::string VerdictText(const Json& set_entry);
/// "Limits of each verdict:" and per set the limits its verdict judged ("" when none).
std::string LimitsMarkdown(const Json& validation);
/// The rule in one paragraph, as validate's and compare's held-out sections state it.
extern const char* const kVerdictRuleMarkdown;
/// "74.5% [71.7%, 77.1%] (745/1000)" ("n/a" when n = 0).
std::string WinRateCell(const Json& win_rate);

}  // namespace smctune
