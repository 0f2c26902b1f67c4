#include "tuner/tuning_problem.hpp"

#include <algorithm>
#include <cmath>
#include <future>

#include "core/math.hpp"
#include "objectives/metric_residuals.hpp"

namespace smctune {

namespace {

bool IsSumMetric(const std::string& m) { return MetricByName(m).fold == MetricFold::kSum; }

}  // namespace

SimulationTuningProblem::SimulationTuningProblem(TuningSetup setup) : setup_(std::move(setup)) {
  std::string err;
  if (!setup_.cost.IsValid(&err) || !setup_.sim.IsValid(&err)) throw InputError(err);
  if (setup_.scenarios.empty()) throw InputError("tuning needs at least one scenario");
  if (!(setup_.stiffness_margin > 0.0 && setup_.stiffness_margin <= 1.0))
    throw InputError("stiffness_margin = " + FormatValue(setup_.stiffness_margin) +
                     " violates 0 < stiffness_margin <= 1");
  if (setup_.scenario_threads < 1) setup_.scenario_threads = 1;
  const ControllerConfig& base = setup_.space.base();
  for (const auto& t : setup_.cost.terms)
    if (MetricByName(t.metric).needs_observer && !base.use_observer)
      throw InputError("objective " + t.metric + " needs a controller with an observer");
  for (const Scenario& sc : setup_.scenarios) {
    const Evaluation ev = smctune::Evaluate(base, sc, setup_.sim);
    if (!ev.sim.ok())
      throw InputError("the paper's gains fail on scenario " + sc.name + ": " +
                       ToString(ev.sim.outcome) + " (" + ev.sim.message +
                       "); they cannot normalise the cost");
    for (const auto& t : setup_.cost.terms)
      if (!(ev.metrics.Get(t.metric, sc.duration) > 0.0))
        throw InputError("objective " + t.metric + " is zero for the paper's gains on " + sc.name +
                         "; it cannot be normalised");
    for (const auto& c : setup_.cost.constraints)
      if (c.relative_to_paper && !(ev.metrics.Get(c.metric, sc.duration) > 0.0))
        throw InputError("constraint " + c.ToString() + " is relative to a zero paper value on " +
                         sc.name);
    paper_.push_back(ev.metrics);
    durations_.push_back(sc.duration);
  }
  paper_cost_ = CompositeCost(setup_.cost, paper_, paper_, durations_);
  for (const Scenario& sc : setup_.scenarios) {
    const long n = WindowSampleCount(sc);
    window_samples_.push_back(n);
    for (const auto& t : setup_.cost.terms)
      num_residuals_ += ResidualCount(MetricByName(t.metric).id, n);
  }
  num_residuals_ += num_constraints();
}

std::vector<double> SimulationTuningProblem::lower_bounds() const {
  return std::vector<double>(dim(), 0.0);
}
std::vector<double> SimulationTuningProblem::upper_bounds() const {
  return std::vector<double>(dim(), 1.0);
}
std::size_t SimulationTuningProblem::num_constraints() const {
  return setup_.cost.constraints.size() * setup_.scenarios.size();
}

std::vector<std::string> SimulationTuningProblem::extra_names() const {
  std::vector<std::string> out;
  for (const Scenario& sc : setup_.scenarios)
    for (const std::string& m : MetricNames())
      if (!MetricByName(m).needs_observer || setup_.space.base().use_observer)
        out.push_back(sc.name + "." + m);
  return out;
}

std::vector<std::string> SimulationTuningProblem::objective_metrics() const {
  std::vector<std::string> out;
  for (const auto& t : setup_.cost.terms) out.push_back(t.metric);
  for (const auto& c : setup_.cost.constraints)
    if (std::find(out.begin(), out.end(), c.metric) == out.end()) out.push_back(c.metric);
  return out;
}

std::vector<std::string> SimulationTuningProblem::constraint_names() const {
  std::vector<std::string> out;
  for (const auto& c : setup_.cost.constraints)
    for (const Scenario& sc : setup_.scenarios) out.push_back(sc.name + ": " + c.ToString());
  return out;
}

CandidateResult SimulationTuningProblem::EvaluateConfig(const ControllerConfig& c) const {
  CandidateResult res;
  res.config = c;
  ProblemEvaluation& pe = res.eval;
  std::string err;
  if (!c.IsValid(&err)) {
    pe.ok = false;
    pe.failure = "invalid";
    return res;
  }
  res.stiffness = Stiffness(c);
  if (!res.stiffness.pass) {
    pe.ok = false;
    pe.failure = "step_size_check";
    return res;
  }
  const std::size_t S = setup_.scenarios.size();
  res.runs.resize(S);
  if (setup_.scenario_threads > 1 && S > 1) {
    std::vector<std::future<Evaluation>> fut;
    for (std::size_t s = 1; s < S; ++s)
      fut.push_back(std::async(std::launch::async, [&, s] {
        return smctune::Evaluate(c, setup_.scenarios[s], setup_.sim);
      }));
    res.runs[0] = smctune::Evaluate(c, setup_.scenarios[0], setup_.sim);
    for (std::size_t s = 1; s < S; ++s) res.runs[s] = fut[s - 1].get();
  } else {
    for (std::size_t s = 0; s < S; ++s)
      res.runs[s] = smctune::Evaluate(c, setup_.scenarios[s], setup_.sim);
  }
  std::vector<Metrics> m;
  for (std::size_t s = 0; s < S; ++s) {
    if (!res.runs[s].sim.ok() && pe.failure.empty()) pe.failure = ToString(res.runs[s].sim.outcome);
    m.push_back(res.runs[s].metrics);
  }
  for (std::size_t s = 0; s < S; ++s)
    for (const std::string& name : MetricNames())
      if (!MetricByName(name).needs_observer || c.use_observer)
        pe.extras.push_back(res.runs[s].sim.ok() ? m[s].Get(name, durations_[s]) : std::nan(""));
  if (!pe.failure.empty()) {
    pe.ok = false;
    return res;
  }
  pe.ok = true;
  pe.cost = CompositeCost(setup_.cost, m, paper_, durations_);
  pe.constraints = ConstraintValues(setup_.cost, m, paper_, durations_);
  return res;
}

StiffnessReport SimulationTuningProblem::Stiffness(const ControllerConfig& c) const {
  // The RK4 step is each scenario's Ts / substeps; the first failing scenario is reported.
  StiffnessReport r;
  for (const Scenario& sc : setup_.scenarios) {
    r = CheckStiffness(c, sc.sample_time, setup_.sim.integrator, setup_.stiffness_margin);
    if (!r.pass) break;
  }
  return r;
}

ProblemEvaluation SimulationTuningProblem::Evaluate(const std::vector<double>& u) const {
  try {
    return EvaluateConfig(setup_.space.Decode(u)).eval;
  } catch (const std::exception& e) {
    ProblemEvaluation pe;
    pe.ok = false;
    pe.failure = std::string("exception: ") + e.what();
    return pe;
  }
}

bool SimulationTuningProblem::Residuals(const std::vector<double>& u,
                                        std::vector<double>* r) const {
  try {
    const ControllerConfig c = setup_.space.Decode(u);
    const std::size_t S = setup_.scenarios.size();
    if (!Stiffness(c).pass) return false;
    r->assign(num_residuals_, 0.0);
    double* out = r->data();
    std::vector<Metrics> m;
    for (std::size_t s = 0; s < S; ++s) {
      const Scenario& sc = setup_.scenarios[s];
      // Scale a = w / (S P) of each term: sum r^2 over its residuals = a m (metric_residuals.hpp).
      auto scale = [&](const CostTerm& t) {
        return t.weight / (static_cast<double>(S) * paper_[s].Get(t.metric, sc.duration));
      };
      std::vector<std::pair<MetricId, double>> sum_terms;
      for (const auto& t : setup_.cost.terms)
        if (IsSumMetric(t.metric)) sum_terms.push_back({MetricByName(t.metric).id, scale(t)});
      const long n = window_samples_[s];
      MetricResidualSink rs(sum_terms, sc.sample_time, sc.metrics.t0, out);
      MetricAccumulator acc(sc.sample_time, sc.metrics, c.use_observer);
      SinkList both({&rs, &acc});
      // The per-instant residuals are interleaved term-major within an instant.
      const SimResult sim = Simulate(c, sc, setup_.sim, &both);
      if (!sim.ok() || rs.written() != n) return false;
      out += n * static_cast<long>(sum_terms.size());
      const Metrics mm = acc.Result();
      for (const auto& t : setup_.cost.terms)
        if (!IsSumMetric(t.metric)) *out++ = FoldResidual(scale(t), mm.Get(t.metric, sc.duration));
      m.push_back(mm);
    }
    for (double g : ConstraintValues(setup_.cost, m, paper_, durations_))
      *out++ = std::sqrt(setup_.penalty_mu) * std::max(0.0, g);
    return std::all_of(r->begin(), r->end(), [](double v) { return std::isfinite(v); });
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace smctune
