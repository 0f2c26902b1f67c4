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
// integrates as one ODE with u_k and v_k held. The adaptive laws are driven by the sampled
// sliding variable: their factor G(e_k) s_k is computed at the instant, like u_k, and held
// (W' = r1 G_k s_k h(x), V' = r2 G_k s_k h(x) u_k, h(x) at the current state). This is what a
// digital controller does, and it matters numerically: G ~ |e2|^{q/p-1} is not Lipschitz at
// e2 = 0, so evaluating it at every integrator stage makes the run depend on the integrator.
// The observer and the differentiator see the state at every stage. Metrics are sums over the
// control instants, so refining the integrator leaves them unchanged to integration accuracy.
//
// The run stops early with a typed outcome (never an exception, never a huge number):
//   kFellOver       |x1| >= fall_angle (pi/2: the pendulum is down); built-in pendulum only
//   kLeftValidRegion x left the plant's valid region (Plant::IsInValidRegion, other plants)
//   kDiverged       |x2| > max_rate or |u| > max_input
//   kNonFinite      a state or u became NaN/inf
//   kBHatFloor      the b_hat floor acted and fail_on_b_floor is set
//   kStepSizeFailure dopri5 could not meet its tolerance above h_min within its step budget
//   kSaturated      |u| exceeded u_limit and fail_on_saturation is set
// Samples stream to a SampleSink (metrics, trajectory recording); nothing is stored otherwise.

#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/controller.hpp"
#include "core/integrator.hpp"
#include "core/scenario.hpp"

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
  double u_limit = std::numeric_limits<double>::infinity();  ///< actuator limit, > 0 (inf: none)
  bool fail_on_saturation = false;           ///< stop with kSaturated instead of clipping
  bool fail_on_b_floor = false;              ///< stop with kBHatFloor when the floor acts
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
  double x1 = 0.0, x2 = 0.0;
  double r = 0.0, r_dot = 0.0;  ///< clean reference (what the user wants tracked)
  double v = 0.0;               ///< sampled (noisy) reference given to the controller
  double xd = 0.0, xd_dot = 0.0, xd_ddot = 0.0;  ///< the controller's reference triple
  double e1 = 0.0, e2 = 0.0;                     ///< errors against the controller's reference
  double u = 0.0, s = 0.0;
  double d = 0.0;      ///< true disturbance at t_k
  double d_hat = 0.0;  ///< observer estimate (0 without observer)
  double f_hat = 0.0, b_hat = 0.0;
  bool b_floor_active = false;
  bool saturated = false;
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
  long saturated_steps = 0;  ///< control instants at which |u| was clipped to u_limit
  IntegratorStats integrator;
  double max_jacobian_radius = 0.0;  ///< max spectral radius seen by the probe, 1/s
  double max_jacobian_radius_t = 0.0;
  long jacobian_probes = 0;
  bool ok() const { return outcome == Outcome::kOk; }
};

/// Index layout of the augmented state for a controller.
struct StateLayout {
  std::size_t n = 2;
  std::size_t w = 0, v = 0, m = 0;  ///< RBF blocks and node count (m = 0: none)
  std::size_t obs = 0;              ///< observer block start (x2_hat, d_hat), 0: none
  std::size_t atd = 0;              ///< differentiator block start (5 states), 0: none
  static StateLayout For(const ControllerConfig& c);
};

/// Runs one closed-loop simulation. Throws InputError only for invalid configuration
/// (checked before the first step); every numerical failure is a typed Outcome.
SimResult Simulate(const Plant& plant, const ControllerConfig& controller, const Scenario& scenario,
                   const SimOptions& options, SampleSink* sink = nullptr);

/// Convenience overload building the scenario's plant.
SimResult Simulate(const ControllerConfig& controller, const Scenario& scenario,
                   const SimOptions& options, SampleSink* sink = nullptr);

}  // namespace smctune
