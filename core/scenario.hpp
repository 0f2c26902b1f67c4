#pragma once
// A simulation scenario (docs/spec.md section 9): plant, disturbance, initial state, reference,
// noise, duration and the controller's sample period Ts.
//
//   paper-4.1: x(0) = [pi/60, 0], x_d = 0, d = sin x1 + 5 sin(pi t), T = 8 s, Ts = 1e-3 s.
//   paper-4.2: the same with x_d = eq. 58 + eta n(t), eta = 1e-4, n uniform in [-1, 1].
//
// Ts belongs to the controller being simulated (it is a digital controller's sample time);
// halving it gives a different controller, not a more accurate simulation.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/disturbance.hpp"
#include "core/plant.hpp"
#include "core/reference.hpp"

namespace smctune {

/// Metric settings that travel with a scenario (objectives/metrics.hpp uses them).
struct MetricWindow {
  double t0 = 0.0;             ///< metrics sum over control instants t_k >= t0, s
  double arrival_band = 1e-3;  ///< |e1| band for the arrival time, rad, > 0
};

struct Scenario {
  std::string name = "custom";
  InvertedPendulum::Params plant;  ///< the only built-in plant type
  Disturbance disturbance;
  std::array<double, 2> x0 = {0.0, 0.0};  ///< [rad, rad/s]
  double duration = 8.0;                  ///< T, s
  double sample_time = 1e-3;              ///< Ts, s
  ReferenceSpec reference;
  double noise_eta = 0.0;        ///< noise amplitude on the reference, rad, >= 0
  std::uint64_t noise_seed = 1;  ///< seed of the noise stream
  MetricWindow metrics;

  /// Number of control periods: round(T / Ts).
  long Steps() const;
  bool IsValid(std::string* error) const;
  /// Builds the plant object this scenario describes.
  std::shared_ptr<const Plant> MakePlant() const;
};

/// "paper-4.1" or "paper-4.2"; throws InputError listing the built-ins otherwise.
Scenario BuiltinScenario(const std::string& name);
const std::vector<std::string>& BuiltinScenarioNames();

}  // namespace smctune
