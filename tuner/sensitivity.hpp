#pragma once
// Sensitivity of a gain set's metrics to its free parameters, by simulation (issue 12):
//   local   normalised sensitivities d ln m / d ln theta at the gain set (the math, stencils,
//           error estimate and the treatment of theta <= 0: objectives/sensitivity_math.hpp);
//   morris  elementary-effects screening over the tuning bounds (the unit cube of the
//           problem's ParameterSpace, u -> gains by ParameterSpace::Decode), of m and of ln m.
//           Over the bounds a metric spans decades (on paper-4.1 the effort of the worst corner
//           is ~1e4 times the tuned set's), so mu* of m is dominated by the few worst points;
//           an effect on ln m is a relative change, and mu* of ln m ranks the gains (reports).
// Every point is evaluated through SimulationTuningProblem::EvaluateConfig, so a point is what
// the tuner would see: the a-priori stiffness check first (failure "step_size_check"), then a
// run per scenario, metrics aggregated per scenario group (an ensemble's training samples).
// The outputs are the pairs (group, metric), group-major. The space's base is the gain set
// under study; the problem's cost plays no part.
//
// Parameters: theta is the searched value of each free parameter (for gamma: gamma - q_over_p,
// as the tuner searches it, so that every stencil point keeps gamma > q_over_p); local steps
// leave the other parameters at the base and may leave the tuning bounds, but never the
// parameter's domain (core/parameters.hpp; a one-sided stencil is used next to its edge).
//
// All points (local and Morris) are independent work items of one BatchEvaluator run, results
// collected by index: the result does not depend on the thread count.

#include <vector>

#include "objectives/sensitivity_study.hpp"
#include "tuner/batch_evaluator.hpp"
#include "tuner/tuning_problem.hpp"

namespace smctune {

/// Runs the study. Throws InputError for invalid options, an objective that does not exist for
/// the controller (observer_ise without observer), or a base gain set that fails.
SensitivityStudy RunSensitivity(const SimulationTuningProblem& problem,
                                const SensitivityOptions& options, const BatchEvaluator& evaluator);

/// The group-metric outputs of one evaluated candidate (ok false with the failure label if the
/// candidate failed).
PointValue SensitivityPointValue(const SimulationTuningProblem& problem,
                                 const std::vector<SensitivityOutput>& outputs,
                                 const ControllerConfig& c);

}  // namespace smctune
