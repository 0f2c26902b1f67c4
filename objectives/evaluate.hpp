#pragma once
// One closed-loop run with its metrics: the unit of work of `simulate`, `paper`, the tuner's
// cost and `compare`. Pure function of its arguments (no global state), so runs can execute in
// parallel and give the same result for the same inputs.

#include <optional>
#include <vector>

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

}  // namespace smctune
