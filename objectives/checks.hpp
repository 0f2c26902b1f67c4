#pragma once
// Checks that make a tuned set a property of the controller, not of the integrator
// (docs/spec.md section 13). Used by both `tune` and `compare`; their one JSON form
// is results/checks_json.hpp.
//
//  - Stiffness, a priori: the linearised observer and differentiator poles lambda (docs/spec.md
//    sections 7-8) must satisfy |lambda h| <= margin * 2.785
//    for the RK4 step h = Ts / substeps (2.785 = RK4's real-axis stability limit; margin in
//    (0, 1], default 0.5); h = Ts for the discrete realisation, whose controller takes one RK4
//    step per period with any plant integrator. Closed form, checked for every candidate
//    before simulating.
//  - Stiffness, a posteriori: the spectral radius of the closed-loop Jacobian of the augmented
//    ODE along the run (central differences every `probe_every` control instants), reported as
//    rho * h.
//  - Integrator validity: the set re-simulated with kValidityRk4SubstepsFactor times the RK4
//    substeps and with dopri5 at tight tolerance (kValidityDopri5Rtol, kValidityDopri5Atol) must
//    reproduce every objective metric within a relative tolerance (default 1%).
//  - Sample-rate sensitivity: every objective metric with the controller sampled at Ts/2
//    (a different controller; reported, not enforced).

#include <string>
#include <vector>

#include "core/controller.hpp"
#include "core/scenario.hpp"
#include "core/simulator.hpp"
#include "objectives/metrics.hpp"

namespace smctune {

struct StiffnessReport {
  double step = 0.0;                     ///< RK4 step h, s
  double margin = 0.5;                   ///< fraction of the RK4 limit allowed, (0, 1]
  double observer_lambda_h = 0.0;        ///< max |lambda h| of the observer (0: none)
  double differentiator_lambda_h = 0.0;  ///< max |lambda h| of the differentiator (0: none)
  double limit = 0.0;                    ///< margin * 2.785
  bool applies = true;  ///< false for dopri5 (adaptive step), unless the realisation is discrete
  bool pass = true;
};
StiffnessReport CheckStiffness(const ControllerConfig& c, double sample_time,
                               const IntegratorOptions& integ, double margin);

struct ValidityEntry {
  std::string scenario, integrator, metric;
  double reference = 0.0, refined = 0.0, rel_dev = 0.0;
};
/// The refined integrators of the validity check.
inline constexpr int kValidityRk4SubstepsFactor = 2;  ///< RK4 with this many times the substeps
inline constexpr double kValidityDopri5Rtol = 1e-10;  ///< dopri5 at these tolerances
inline constexpr double kValidityDopri5Atol = 1e-12;

struct ValidityReport {
  double tolerance = 0.01;           ///< relative
  std::vector<std::string> metrics;  ///< the metrics compared
  double max_rel_dev = 0.0;          ///< relative
  bool pass = true;
  std::string failure;  ///< why it failed (a refined run that did not finish, or the worst entry)
  std::vector<ValidityEntry> entries;
};
/// Compares `metrics` of each scenario between `base` options and the refined integrators.
ValidityReport CheckIntegratorValidity(const ControllerConfig& c,
                                       const std::vector<Scenario>& scenarios,
                                       const SimOptions& base,
                                       const std::vector<std::string>& metrics, double tol);

struct JacobianReport {
  double max_radius = 0.0;    ///< 1/s
  double max_radius_t = 0.0;  ///< when, s
  std::string scenario;
  double radius_times_h = 0.0;  ///< max_radius * RK4 step
};
JacobianReport ProbeJacobian(const ControllerConfig& c, const std::vector<Scenario>& scenarios,
                             const SimOptions& base, long probe_every = 100);

struct SensitivityEntry {
  std::string scenario, metric;
  double value = 0.0, value_half_ts = 0.0;  ///< value_half_ts NaN if that run failed
  double rel_change = 0.0;                  ///< (value_half_ts - value) / |value|, NaN if failed
};
std::vector<SensitivityEntry> SampleRateSensitivity(const ControllerConfig& c,
                                                    const std::vector<Scenario>& scenarios,
                                                    const SimOptions& base,
                                                    const std::vector<std::string>& metrics);

}  // namespace smctune
