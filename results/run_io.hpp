#pragma once
// What one run writes: metrics as JSON, the resolved configuration (so a run replays), the
// typed outcome, and the trajectory as CSV. Also the loaders that accept either a plain gain
// set / scenario file or a file written by smctune that embeds one.

#include <string>
#include <vector>

#include "core/simulator.hpp"
#include "objectives/evaluate.hpp"
#include "results/json_io.hpp"

namespace smctune {

/// Version and commit baked in at build time.
std::string SmctuneVersion();
std::string SmctuneGitCommit();
/// {"version": ..., "git_commit": ...}
Json ProvenanceJson();

/// Metrics as {"ise": ..., ...}; arrival_time is null when the run never settled;
/// observer_ise only when the controller has an observer.
Json MetricsToJson(const Metrics& m);
/// Numerical settings of a run.
Json SimOptionsToJson(const SimOptions& o);
/// Outcome, message, counters and integrator statistics.
Json SimResultToJson(const SimResult& r);
/// The full summary of `simulate`: provenance, scenario, design_model (the resolved design model:
/// scenario.design_model, or the plant when absent), gain_set, simulation, result, metrics.
Json RunSummaryJson(const ControllerConfig& c, const Scenario& sc, const SimOptions& o,
                    const Evaluation& ev);
/// The top-level keys a summary may hold: those RunSummaryJson writes and "ensemble_sample"
/// (`simulate --ensemble`). A file read as a summary (LoadGainSetFile, LoadScenario) with any
/// other key is an error naming it.
const std::vector<std::string>& RunSummaryKeys();

/// CSV with a header row: t, x1, x2, r, v, xd, xd_dot, xd_ddot, e1, e2, u, s, d, d_hat, f_hat,
/// b_hat, x1_meas, x2_meas, u_cmd (SI units: s, rad, rad/s, rad/s^2, input unit), every value
/// in its shortest round-trip form: x1_meas, x2_meas and v are the controller's inputs, u_cmd its
/// command and u the applied input, so the file replays (`smctune export`, replay.c).
std::string TrajectoryCsv(const std::vector<Sample>& samples);

/// Keys a gain-set file may carry besides the gain set itself (written by `tune`); they are
/// ignored when the file is read as a gain set.
inline constexpr const char* kGainSetAnnotationKey = "tuning";

/// Loads a gain set from FILE: a plain gain set (an optional "tuning" annotation is ignored) or
/// a summary written by `simulate --out` (its "gain_set"; a file with "gain_set" and no
/// "controller" is a summary, its keys checked against RunSummaryKeys). Throws InputError naming
/// the file.
ControllerConfig LoadGainSetFile(const std::string& path);
/// A built-in scenario name, or a scenario file (plain, or a summary's "scenario": a file whose
/// "scenario" is an object, its keys checked against RunSummaryKeys).
Scenario LoadScenario(const std::string& name_or_path);

}  // namespace smctune
