#pragma once
// One closed-loop run with its metrics: the unit of work of `simulate`, `paper`, the tuner's
// cost and `compare`. Pure function of its arguments (no global state), so runs can execute in
// parallel and give the same result for the same inputs.

#include <optional>
#include <span>
#include <vector>

#include "core/batch_simulator.hpp"
#include "core/simulator.hpp"
#include "objectives/metrics.hpp"

namespace smctune {

struct Evaluation {
  SimResult sim;
  Metrics metrics;
  std::vector<Sample> trajectory;  ///< empty unless asked for
};

/// Simulates and accumulates the scenario's metrics; records the trajectory if record is set.
/// Throws InputError for an invalid configuration; numerical failures are in sim.outcome.
Evaluation Evaluate(const ControllerConfig& c, const Scenario& sc, const SimOptions& opt,
                    bool record = false);

/// Evaluate() of every run: result i belongs to runs[i] and is bit-identical
/// to Evaluate(runs[i].controller, runs[i].scenario, opt) whatever `lanes` is. lanes <= 1
/// simulates the runs one by one; lanes > 1 simulates each stretch of 2 to `lanes`
/// consecutive runs that share a structure (LaneStructureError) together on the kernel
/// LaneIsaFor(stretch) picks, and every other run one by one (a stretch of one, a run the
/// kernel does not support, or a group the kernel refuses, e.g. an invalid run: then
/// Evaluate() gives the same exception). LaneWidth() is the useful `lanes`. laned (if given)
/// receives the number of runs the lane kernel simulated.
/// record: every run's trajectory too (Evaluate(..., true)).
std::vector<Evaluation> EvaluateRuns(std::span<const LaneRun> runs, const SimOptions& opt,
                                     int lanes, long* laned = nullptr, bool record = false);

}  // namespace smctune
