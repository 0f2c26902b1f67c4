#pragma once
// Closed-loop simulation of a sampled-data sliding-mode controller (docs/spec.md section 10).
//
// At each control instant t_k = k Ts (k = 0 .. N-1, N = T/Ts) the controller samples the plant
// state and the reference, computes u_k and holds it over [t_k, t_k + Ts). Between instants the
// augmented state
//
//   y = [x1, x2 | W (m), V (m) | x2_hat, d_hat | z0, z1, z2, z3, I]
//        plant    RBF weights    observer        differentiator      (blocks present as configured)
//
// integrates as one ODE with u_k and v_k held. The simulator composes the plant with the parts of
// core/sim_parts.hpp (model estimate, observer, reference filter), each owning its block of y. The
// adaptive laws are driven by the sampled sliding variable: their factor G(e_k) s_k is computed at
// the instant, like u_k, and held (W' = r1 G_k s_k h(x), V' = r2 G_k s_k h(x) u_k, h(x) at the
// current state). This is what a digital controller does, and it matters numerically: G ~
// |e2|^{q/p-1} is not Lipschitz at e2 = 0, so evaluating it at every integrator stage makes the run
// depend on the integrator. The observer and the differentiator see the state at every stage.
// Metrics are sums over the control instants, so refining the integrator leaves them unchanged to
// integration accuracy.
//
// The run stops early with a typed outcome (never an exception, never a huge number):
//   kFellOver       |x1| >= fall_angle (pi/2: the pendulum is down); built-in pendulum only
//   kLeftValidRegion x left the plant's valid region (Plant::IsInValidRegion, other plants)
//   kDiverged       |x2| > max_rate or |u| > max_input
//   kNonFinite      a state or u became NaN/inf
//   kBHatFloor      the b_hat floor acted and fail_on_b_floor is set
//   kStepSizeFailure dopri5 could not meet its tolerance above h_min within its step budget
//   kSaturated      |u| exceeded scenario.actuator.u_limit and fail_on_saturation is set
//
// Actuator and sensor (scenario fields, actuator.hpp and sensor.hpp; off by default, and off the
// run is bit-identical to one without them). Who sees what:
//   - the control law computes from the MEASURED state x_m,k (noisy, quantised, sampled at t_k);
//   - the plant integrates the APPLIED input a_k: the command after saturation, the delay line
//     and the rate limit (actuator.hpp gives the order);
//   - the controller-side parts (observer, RBF adaptation) use what the controller knows: its own
//     command u_k after the known saturation (not the delay or the rate limit), and at every
//     stage the state it sees, x(t) + (x_m,k - x(t_k)): the sensor error of the last instant
//     held over the period (with the sensor off, exactly x(t), as before);
//   - metrics (ISE, IAE against the clean reference) use the TRUE state (Sample::x1);
//     effort, tv_u and u_max use the applied input (Sample::u); Sample::u_cmd is the command.
// Samples stream to a SampleSink (metrics, trajectory recording); nothing is stored otherwise.

#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/controller.hpp"
#include "core/integrator.hpp"
#include "core/scenario.hpp"
#include "core/sensor.hpp"

namespace smctune {

enum class Outcome {
  kOk,
  kDiverged,
  kFellOver,
  kNonFinite,
  kBHatFloor,
  kStepSizeFailure,
  kSaturated,
  kLeftValidRegion
};
std::string ToString(Outcome o);

struct SimOptions {
  IntegratorOptions integrator;
  bool fail_on_saturation = false;  ///< stop with kSaturated when scenario.actuator.u_limit clips
  bool fail_on_b_floor = false;     ///< stop with kBHatFloor when the floor acts
  double fall_angle = std::numbers::pi / 2;  ///< rad, > 0 (built-in pendulum only)
  double max_rate = 1e4;                     ///< rad/s: |x2| above this is divergence
  double max_input = 1e9;                    ///< |u| above this is divergence
  /// Every this many control instants, estimate the closed-loop Jacobian of the augmented ODE by
  /// central differences and record its spectral radius (0: never).
  long jacobian_probe_every = 0;

  bool IsValid(std::string* error) const;
};

/// What the controller saw and did at one control instant.
struct Sample {
  long k = 0;
  double t = 0.0;
  double x1 = 0.0, x2 = 0.0;            ///< TRUE state at t_k (metrics use it)
  double x1_meas = 0.0, x2_meas = 0.0;  ///< what the sensor gave the controller
  double r = 0.0, r_dot = 0.0;          ///< clean reference (what the user wants tracked)
  double v = 0.0;                       ///< sampled (noisy) reference given to the controller
  double xd = 0.0, xd_dot = 0.0, xd_ddot = 0.0;  ///< the controller's reference triple
  double e1 = 0.0, e2 = 0.0;  ///< measured state minus the controller's reference
  double u = 0.0;      ///< input APPLIED to the plant over [t_k, t_k + Ts) (after the actuator)
  double u_cmd = 0.0;  ///< the controller's command (after the known saturation)
  double s = 0.0;      ///< sliding variable the controller computed
  double d = 0.0;      ///< true disturbance at t_k
  double d_hat = 0.0;  ///< observer estimate (0 without observer)
  double f_hat = 0.0, b_hat = 0.0;
  bool b_floor_active = false;
  bool saturated = false;  ///< the command was clipped to scenario.actuator.u_limit
};

class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void OnSample(const Sample& s) = 0;
};

/// Stores every sample (for plots and CSV output).
class TrajectoryRecorder final : public SampleSink {
 public:
  void OnSample(const Sample& s) override { samples.push_back(s); }
  std::vector<Sample> samples;
};

/// Fans one stream out to several sinks.
class SinkList final : public SampleSink {
 public:
  explicit SinkList(std::vector<SampleSink*> sinks) : sinks_(std::move(sinks)) {}
  void OnSample(const Sample& s) override {
    for (SampleSink* k : sinks_) k->OnSample(s);
  }

 private:
  std::vector<SampleSink*> sinks_;
};

struct SimResult {
  Outcome outcome = Outcome::kOk;
  std::string message;       ///< why the run stopped early; empty when kOk
  double t_end = 0.0;        ///< time reached, s
  long control_steps = 0;    ///< control instants processed
  long b_floor_hits = 0;     ///< control instants at which the b_hat floor acted
  long saturated_steps = 0;  ///< instants at which the command was clipped to the u_limit
  IntegratorStats integrator;
  double max_jacobian_radius = 0.0;  ///< max spectral radius seen by the probe, 1/s
  double max_jacobian_radius_t = 0.0;
  long jacobian_probes = 0;
  bool ok() const { return outcome == Outcome::kOk; }
};

/// Size of the augmented state for a controller: 2 plus the ODE states of its parts
/// (core/sim_parts.hpp: RBF 2m, observer 2, differentiator 5).
std::size_t AugmentedStateSize(const ControllerConfig& c);

/// Runs one closed-loop simulation of `plant` (the integrated dynamics) with a controller whose
/// model-based parts believe `design`: the exact model's f_hat, b_hat and the observer's "design"
/// model come from the design plant. Passing the same plant twice (or built-in pendulums with
/// equal parameters) costs nothing extra. Throws InputError only for invalid configuration
/// (checked before the first step); every numerical failure is a typed Outcome.
SimResult Simulate(const Plant& plant, const Plant& design, const ControllerConfig& controller,
                   const Scenario& scenario, const SimOptions& options, SampleSink* sink = nullptr);

/// The plant is its own design plant.
SimResult Simulate(const Plant& plant, const ControllerConfig& controller, const Scenario& scenario,
                   const SimOptions& options, SampleSink* sink = nullptr);

/// Convenience overload building the scenario's plant and design plant (Scenario::MakePlant,
/// Scenario::MakeDesignPlant).
SimResult Simulate(const ControllerConfig& controller, const Scenario& scenario,
                   const SimOptions& options, SampleSink* sink = nullptr);

}  // namespace smctune
