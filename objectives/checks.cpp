#include "objectives/checks.hpp"

#include <algorithm>
#include <cmath>

#include "core/math.hpp"
#include "objectives/evaluate.hpp"

namespace smctune {

namespace {
double MaxAbs(const std::vector<std::complex<double>>& v) {
  double m = 0.0;
  for (const auto& z : v) m = std::max(m, std::abs(z));
  return m;
}
double RelDev(double ref, double x) {
  const double den = std::max(std::abs(ref), 1e-300);
  return std::abs(x - ref) / den;
}
}  // namespace

StiffnessReport CheckStiffness(const ControllerConfig& c, double sample_time,
                               const IntegratorOptions& integ, double margin) {
  StiffnessReport r;
  // The discrete realisation advances the observer and the differentiator by one RK4 step of Ts
  // whatever the plant's integrator (core/discrete_realisation.hpp): the check is on that step.
  const bool discrete = c.realisation == Realisation::kDiscrete;
  r.step = discrete ? sample_time : sample_time / integ.substeps;
  r.margin = margin;
  r.limit = margin * kRk4RealStabilityLimit;
  r.applies = discrete || integ.kind == IntegratorKind::kRk4;
  if (c.use_observer) r.observer_lambda_h = MaxAbs(c.observer.LinearPoles()) * r.step;
  if (c.reference_filter == ReferenceFilter::kAtd)
    r.differentiator_lambda_h = MaxAbs(c.differentiator.LinearPoles()) * r.step;
  r.pass = !r.applies || (r.observer_lambda_h <= r.limit && r.differentiator_lambda_h <= r.limit);
  return r;
}

ValidityReport CheckIntegratorValidity(const ControllerConfig& c,
                                       const std::vector<Scenario>& scenarios,
                                       const SimOptions& base,
                                       const std::vector<std::string>& metrics, double tol) {
  ValidityReport rep;
  rep.tolerance = tol;
  rep.metrics = metrics;
  SimOptions finer = base;
  finer.integrator.kind = IntegratorKind::kRk4;
  finer.integrator.substeps = base.integrator.substeps * kValidityRk4SubstepsFactor;
  SimOptions tight = base;
  tight.integrator.kind = IntegratorKind::kDopri5;
  tight.integrator.rtol = kValidityDopri5Rtol;
  tight.integrator.atol = kValidityDopri5Atol;
  // The base and the finer RK4 runs of every scenario on the lanes (the same results as one by
  // one); dopri5 runs one by one, only as far as the report needs.
  std::vector<LaneRun> runs;
  for (const Scenario& sc : scenarios) runs.push_back({c, sc});
  const std::vector<Evaluation> refs = EvaluateRuns(runs, base, LaneWidth());
  std::vector<Evaluation> fines;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const Scenario& sc = scenarios[i];
    const Evaluation& ref = refs[i];
    if (!ref.sim.ok()) {
      rep.pass = false;
      rep.failure = sc.name + ": reference run " + ToString(ref.sim.outcome);
      return rep;
    }
    if (fines.empty()) fines = EvaluateRuns(runs, finer, LaneWidth());
    for (int which = 0; which < 2; ++which) {
      const std::string label = which == 0 ? "rk4 x" + std::to_string(finer.integrator.substeps)
                                           : "dopri5 rtol " + FormatValue(kValidityDopri5Rtol);
      const Evaluation ev = which == 0 ? fines[i] : Evaluate(c, sc, tight);
      if (!ev.sim.ok()) {
        rep.pass = false;
        rep.failure = sc.name + " with " + label + ": " + ToString(ev.sim.outcome) + " (" +
                      ev.sim.message + ")";
        return rep;
      }
      for (const std::string& m : metrics) {
        if (!ref.metrics.Has(m)) continue;
        ValidityEntry e{
            sc.name, label, m, ref.metrics.Get(m, sc.duration), ev.metrics.Get(m, sc.duration),
            0.0};
        e.rel_dev = RelDev(e.reference, e.refined);
        if (e.rel_dev > rep.max_rel_dev) rep.max_rel_dev = e.rel_dev;
        if (e.rel_dev > tol && rep.pass) {
          rep.pass = false;
          rep.failure = sc.name + " " + m + " moves by " + std::to_string(100.0 * e.rel_dev) +
                        "% with " + label;
        }
        rep.entries.push_back(e);
      }
    }
  }
  return rep;
}

JacobianReport ProbeJacobian(const ControllerConfig& c, const std::vector<Scenario>& scenarios,
                             const SimOptions& base, long probe_every) {
  JacobianReport r;
  SimOptions o = base;
  o.jacobian_probe_every = probe_every;
  for (const Scenario& sc : scenarios) {
    const SimResult res = Simulate(c, sc, o);
    if (res.max_jacobian_radius > r.max_radius) {
      r.max_radius = res.max_jacobian_radius;
      r.max_radius_t = res.max_jacobian_radius_t;
      r.scenario = sc.name;
      r.radius_times_h = r.max_radius * sc.sample_time / base.integrator.substeps;
    }
  }
  return r;
}

std::vector<SensitivityEntry> SampleRateSensitivity(const ControllerConfig& c,
                                                    const std::vector<Scenario>& scenarios,
                                                    const SimOptions& base,
                                                    const std::vector<std::string>& metrics) {
  std::vector<SensitivityEntry> out;
  std::vector<LaneRun> runs, halves;  // on the lanes: the same results as one by one
  for (const Scenario& sc : scenarios) {
    runs.push_back({c, sc});
    halves.push_back({c, sc});
    halves.back().scenario.sample_time = sc.sample_time / 2.0;
  }
  const std::vector<Evaluation> as = EvaluateRuns(runs, base, LaneWidth());
  const std::vector<Evaluation> bs = EvaluateRuns(halves, base, LaneWidth());
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const Scenario& sc = scenarios[i];
    const Evaluation& a = as[i];
    const Evaluation& b = bs[i];
    for (const std::string& m : metrics) {
      if (!a.metrics.Has(m)) continue;
      SensitivityEntry e{sc.name, m, a.metrics.Get(m, sc.duration), 0.0, 0.0};
      if (b.sim.ok()) {
        e.value_half_ts = b.metrics.Get(m, sc.duration);
        e.rel_change = (e.value_half_ts - e.value) / std::max(std::abs(e.value), 1e-300);
      } else {
        e.value_half_ts = std::nan("");
        e.rel_change = std::nan("");
      }
      out.push_back(e);
    }
  }
  return out;
}

}  // namespace smctune
