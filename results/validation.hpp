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
//    "ensemble": {"file", "seed", "first", "samples"},
//    "win_rule": "<the rule above in one sentence>", "confidence": 0.95,
//    "sets": [{"id": "paper"|"paper-NAME"|"set1"..., "label", "file" (null for a paper set),
//              "controller", "paper": ID of its paper set (null for a paper set),
//              "train": {"first", "samples"} | null  (tuning.ensemble.train of the file),
//              "samples", "ok", "failures": {"diverged": 2, ...} (kinds with a count),
//              "failures_where_paper_succeeds" (absent for a paper set),
//              "metrics": {"iae": {"n", "mean", "p50", "p90", "p99", "max",
//                                  "p90_ratio_vs_paper" (absent for a paper set)}, ...},
//              "win_rate": {"iae": {"wins", "n", "rate", "ci95": [low, high]}, ...}}]}
//   (statistics with n = 0 are null).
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

/// Statistics of runs (one per sample) for the given metrics; paired with paper (same samples,
/// same order) unless paper is empty. Throws InputError if the sizes differ.
SetSummary SummariseSet(std::span<const ValidationRun> runs, std::span<const ValidationRun> paper,
                        const std::vector<std::string>& metrics);

/// A set in a validation. Paper sets have no file and paper_index = -1.
struct ValidationSet {
  std::string id, label, file;
  ControllerConfig config;
  int paper_index = -1;  ///< index of its paper set in ValidationData::sets
  std::optional<long long> train_first, train_samples;  ///< tuning.ensemble.train
};

/// Everything a validation computed. runs[k][s] is set s on sample first + k.
struct ValidationData {
  SimOptions options;
  std::string ensemble_file;
  std::uint64_t seed = 1;
  long long first = 0, samples = 0;
  std::vector<ValidationSet> sets;  ///< paper sets first
  std::vector<Json> drawn;          ///< per sample: {path: value}
  std::vector<std::vector<ValidationRun>> runs;
};

/// Metric names of the validation (MetricNames(), observer_ise only if some set has it).
std::vector<std::string> ValidationMetrics(const ValidationData& d);
/// The annotation key path of a gain set's training range: tuning.ensemble.train.
inline constexpr const char* kTrainAnnotation = "tuning.ensemble.train";
/// Reads ensemble.train = {"first": K >= 0, "samples": M >= 1} from a gain set's "tuning"
/// annotation (the object under kGainSetAnnotationKey), if present. The robust tuner records
/// there the sample range it tuned on: "tuning": {"ensemble": {"file", "seed",
/// "train": {"first", "samples"}}}. Throws InputError naming the file and the key.
void ReadTrainRange(const Json& tuning, const std::string& file, ValidationSet& set);

Json ValidationJson(const ValidationData& d);
std::string ValidationSamplesCsv(const ValidationData& d);
std::string ValidationReportMarkdown(const Json& validation);

}  // namespace smctune
