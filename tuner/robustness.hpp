#pragma once
// The robustness check on every tuned set, beside the integrator-validity check: a set tuned on
// one simulation can lean on that simulation's plant being exactly the controller's model.
//
// The built-in mismatch ensemble of a base scenario: the design model stays at the base plant's
// nominal values, and every true plant parameter (mc, mp, l and g of the built-in pendulum; every
// `parameters` entry of an expression plant) is drawn uniformly within +-20% of it,
// independently, by the counter-based sampler of results/ensemble.hpp with seed 1, samples
// 0 .. 15. The tuned set and the paper's gains run on every sample; the tuned set is `fragile`
// when, on these samples,
//   - its p90 IAE (type-7 quantile) is above iae_limit times the paper's p90 IAE, or
//   - its p90 effort is above effort_limit times the paper's p90 effort, or
//   - it fails (any typed outcome) on a sample where the paper's gains succeed.
// The check is reported, not enforced: gains.json records it under tuning.checks.robustness and
// tuning.fragile, and the terminal says FRAGILE. The limits are 1 unless the set was tuned under a
// relative upper limit on the metric (RobustnessLimitsFrom: "effort<=1.1x" allows 1.1), so the
// check judges against what the user allowed, not a stricter rule of its own.

#include <string>
#include <vector>

#include "core/controller.hpp"
#include "core/scenario.hpp"
#include "core/simulator.hpp"
#include "objectives/cost.hpp"
#include "results/json_io.hpp"

namespace smctune {

struct RobustnessOptions {
  double spread = 0.2;  ///< relative half-width of the uniform draws, in (0, 1)
  long samples = 16;    ///< >= 1
  std::uint64_t seed = 1;
  double iae_limit = 1.0;     ///< > 0: the tuned p90 IAE may reach this times the paper's
  double effort_limit = 1.0;  ///< > 0: the same for effort
};

/// o with iae_limit and effort_limit from the tune's constraints: the smallest relative upper
/// limit on iae (effort), with any aggregate ("effort@quantile:0.9<=1.2x" gives 1.2); 1 when
/// none names the metric.
RobustnessOptions RobustnessLimitsFrom(const std::vector<MetricConstraint>& constraints,
                                       RobustnessOptions o = {});

struct RobustnessReport {
  long samples = 0;
  double tuned_p90_iae = 0.0, paper_p90_iae = 0.0;
  double tuned_p90_effort = 0.0, paper_p90_effort = 0.0;
  long tuned_failures = 0, paper_failures = 0;
  long failures_where_paper_succeeds = 0;
  bool fragile = false;
  std::string reason;  ///< why it is fragile; empty otherwise
};

/// The built-in mismatch ensemble of `base` (above), as an ensemble JSON object.
Json MismatchEnsembleJson(const Scenario& base, const RobustnessOptions& o = {});
/// Runs `tuned` and `paper` on the mismatch ensemble of `base`.
RobustnessReport CheckRobustness(const ControllerConfig& tuned, const ControllerConfig& paper,
                                 const Scenario& base, const SimOptions& sim,
                                 const RobustnessOptions& o = {});
Json RobustnessJson(const RobustnessReport& r, const RobustnessOptions& o = {});

}  // namespace smctune
