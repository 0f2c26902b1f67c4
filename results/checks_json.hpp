#pragma once
// The ONE JSON form of each check report of objectives/checks.hpp, written by `tune` (the
// "tuning.checks" annotation of gains.json, tuner/tune_report.cpp) and by `compare`
// (comparison.json, results/compare_json.cpp), and read back by FromJson.
//
// Conventions: relative quantities are written in percent under keys ending in "_pct"
// (tolerance_pct, max_rel_dev_pct, rel_dev_pct, rel_change_pct); a non-finite number is null
// (and reads back as NaN); the refined integrators' settings and RK4's stability limit are
// written beside the figures they explain (derived, ignored by FromJson).
//
//   stiffness:           {"pass", "applies", "rk4_step", "margin", "limit", "rk4_limit",
//                         "observer_max_abs_lambda_h", "differentiator_max_abs_lambda_h"}
//   integrator_validity: {"pass", "tolerance_pct", "max_rel_dev_pct", "failure", "metrics",
//                         "rk4_substeps_factor", "dopri5_rtol", "dopri5_atol",
//                         "entries": [{"scenario", "integrator", "metric", "reference",
//                                      "refined", "rel_dev_pct"}]}
//   jacobian:            {"max_spectral_radius", "at_t", "scenario", "radius_times_h",
//                         "rk4_limit"}
//   sample-rate sensitivity: [{"scenario", "metric", "value", "value_half_ts", "rel_change_pct"}]
//
// FromJson throws InputError naming the path of a missing or mistyped field.

#include <string>
#include <vector>

#include "objectives/checks.hpp"
#include "results/json_io.hpp"

namespace smctune {

Json ToJson(const StiffnessReport& r);
Json ToJson(const ValidityReport& r);
Json ToJson(const JacobianReport& r);
Json SensitivityToJson(const std::vector<SensitivityEntry>& entries);

/// path: where j sits in its document, for messages ("tuning.checks.stiffness").
StiffnessReport StiffnessFromJson(const Json& j, const std::string& path);
ValidityReport ValidityFromJson(const Json& j, const std::string& path);
JacobianReport JacobianFromJson(const Json& j, const std::string& path);
std::vector<SensitivityEntry> SensitivityFromJson(const Json& j, const std::string& path);

}  // namespace smctune
