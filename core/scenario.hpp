#pragma once
// A simulation scenario (docs/spec.md section 9): plant, disturbance, initial state, reference,
// noise, duration, the controller's sample period Ts, and the actuator and sensor between
// controller and plant (actuator.hpp, sensor.hpp; both off by default).
//
//   paper-4.1: x(0) = [pi/60, 0], x_d = 0, d = sin x1 + 5 sin(pi t), T = 8 s, Ts = 1e-3 s.
//   paper-4.2: the same with x_d = eq. 58 + eta n(t), eta = 1e-4, n uniform in [-1, 1].
//
// Ts belongs to the controller being simulated (it is a digital controller's sample time);
// halving it gives a different controller, not a more accurate simulation.
//
// Two plants (issue 8): `plant` is the true plant the simulator integrates; `design_model`, when
// given, is what the model-based parts of the controller believe (the exact-model f_hat, b_hat
// and the observer's model). Absent, the design model is the plant itself, which is the paper's
// setting. Both are PlantSpec values of the same schema.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/actuator.hpp"
#include "core/disturbance.hpp"
#include "core/plant.hpp"
#include "core/plant_expression.hpp"
#include "core/reference.hpp"
#include "core/sensor.hpp"
#include "core/units.hpp"

namespace smctune {

/// Metric settings that travel with a scenario (objectives/metrics.hpp uses them).
struct MetricWindow {
  double t0 = 0.0;             ///< metrics sum over control instants t_k >= t0, s
  double arrival_band = 1e-3;  ///< |e1| band for the arrival time, rad, > 0
};

/// Description of a plant as a value (what a scenario's "plant" or "design_model" holds).
/// One alternative per plant type; MakePlant() builds the (const, shareable) Plant object.
using PlantSpec = std::variant<InvertedPendulum::Params, ExpressionPlantSpec>;

/// Builds the plant a spec describes. Throws InputError naming fields under path if invalid.
std::shared_ptr<const Plant> MakePlant(const PlantSpec& spec, const std::string& path = "plant");
/// Checks a spec; messages name fields under path ("scenario.plant", "scenario.design_model").
bool IsValid(const PlantSpec& spec, const std::string& path, std::string* error);
/// Stable identifier of the spec's plant type ("inverted_pendulum", "expression"), as in JSON.
std::string PlantTypeName(const PlantSpec& spec);

struct Scenario {
  std::string name = "custom";
  PlantSpec plant;                        ///< the true plant (simulated)
  std::optional<PlantSpec> design_model;  ///< the controller's model; absent: equals plant
  Disturbance disturbance;
  std::array<double, 2> x0 = {0.0, 0.0};  ///< [rad, rad/s]
  double duration = 8.0;                  ///< T, s
  double sample_time = 1e-3;              ///< Ts, s
  ReferenceSpec reference;
  double noise_eta = 0.0;        ///< noise amplitude on the reference, rad, >= 0
  std::uint64_t noise_seed = 1;  ///< seed of the noise stream
  MetricWindow metrics;
  ActuatorSpec actuator;  ///< saturation, delay, rate limit (actuator.hpp); off by default
  SensorSpec sensor;      ///< measurement noise and angle quantisation (sensor.hpp); off by default
  SignalUnits units;      ///< names and units of the signals, for labels only (units.hpp)

  /// Number of control periods: round(T / Ts).
  long Steps() const;
  /// Checks every field; for the plant (and design model): its parameters, and x0 against it
  /// (the pendulum starts with |x1| < pi/2; an expression plant compiles, has finite f and b
  /// at x0 and, for the true plant, starts inside its valid region).
  bool IsValid(std::string* error) const;
  /// Builds the true plant object this scenario describes.
  std::shared_ptr<const Plant> MakePlant() const;
  /// The design model (what the model-based controller parts use): design_model if given,
  /// else the plant (then an object equal to MakePlant()'s).
  std::shared_ptr<const Plant> MakeDesignPlant() const;
  /// design_model if given, else plant.
  const PlantSpec& DesignModelSpec() const { return design_model ? *design_model : plant; }
};

/// "paper-4.1" or "paper-4.2"; throws InputError listing the built-ins otherwise.
Scenario BuiltinScenario(const std::string& name);
const std::vector<std::string>& BuiltinScenarioNames();

}  // namespace smctune
