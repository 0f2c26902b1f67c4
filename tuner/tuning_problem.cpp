#include "tuner/tuning_problem.hpp"

#include <algorithm>
#include <cmath>
#include <future>

#include "core/math.hpp"

namespace smctune {

namespace {

bool IsSumMetric(const std::string& m) {
  return m == "ise" || m == "iae" || m == "itae" || m == "ise_given" || m == "iae_given" ||
         m == "effort" || m == "tv_u" || m == "observer_ise";
}

long WindowSamples(const Scenario& sc) {
  long n = 0;
  for (long k = 0; k < sc.Steps(); ++k)
    if (static_cast<double>(k) * sc.sample_time >= sc.metrics.t0 - 1e-9 * sc.sample_time) ++n;
  return n;
}

// Streams the per-instant residuals of the sum-type cost terms of one scenario. Metric names
// are resolved once, not per sample.
class ResidualSink final : public SampleSink {
 public:
  enum class Term { kIse, kIae, kItae, kIseGiven, kIaeGiven, kEffort, kTvU, kObserverIse };
  ResidualSink(const std::vector<std::pair<std::string, double>>& terms, double ts, double t0,
               double* out)
      : ts_(ts), t0_(t0), out_(out) {
    for (const auto& [m, scale] : terms) terms_.push_back({Resolve(m), scale});
  }
  void OnSample(const Sample& s) override {
    if (s.t < t0_ - 1e-9 * ts_) return;
    const double e = s.x1 - s.r, eg = s.x1 - s.xd;
    for (const auto& [kind, scale] : terms_) {
      double term = 0.0;
      switch (kind) {
        case Term::kIse:
          term = e * e * ts_;
          break;
        case Term::kIae:
          term = std::abs(e) * ts_;
          break;
        case Term::kItae:
          term = s.t * std::abs(e) * ts_;
          break;
        case Term::kIseGiven:
          term = eg * eg * ts_;
          break;
        case Term::kIaeGiven:
          term = std::abs(eg) * ts_;
          break;
        case Term::kEffort:
          term = s.u * s.u * ts_;
          break;
        case Term::kTvU:
          term = first_ ? 0.0 : std::abs(s.u - u_prev_);
          break;
        case Term::kObserverIse:
          term = (s.d_hat - s.d) * (s.d_hat - s.d) * ts_;
          break;
      }
      *out_++ = std::sqrt(scale * term);
    }
    first_ = false;
    u_prev_ = s.u;
    ++written_;
  }
  long written() const { return written_; }

 private:
  static Term Resolve(const std::string& m) {
    if (m == "ise") return Term::kIse;
    if (m == "iae") return Term::kIae;
    if (m == "itae") return Term::kItae;
    if (m == "ise_given") return Term::kIseGiven;
    if (m == "iae_given") return Term::kIaeGiven;
    if (m == "effort") return Term::kEffort;
    if (m == "tv_u") return Term::kTvU;
    if (m == "observer_ise") return Term::kObserverIse;
    throw InputError("metric " + m + " has no per-instant residual form");
  }
  std::vector<std::pair<Term, double>> terms_;
  double ts_, t0_;
  double* out_;
  bool first_ = true;
  double u_prev_ = 0.0;
  long written_ = 0;
};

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
    if (t.metric == "observer_ise" && !base.use_observer)
      throw InputError("objective observer_ise needs a controller with an observer");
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
    const long n = WindowSamples(sc);
    window_samples_.push_back(n);
    for (const auto& t : setup_.cost.terms) num_residuals_ += IsSumMetric(t.metric) ? n : 1;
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
      if (m != "observer_ise" || setup_.space.base().use_observer) out.push_back(sc.name + "." + m);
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
      if (name != "observer_ise" || c.use_observer)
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
      std::vector<std::pair<std::string, double>> sum_terms;
      for (const auto& t : setup_.cost.terms)
        if (IsSumMetric(t.metric))
          sum_terms.push_back({t.metric, t.weight / (S * paper_[s].Get(t.metric, sc.duration))});
      const long n = window_samples_[s];
      ResidualSink rs(sum_terms, sc.sample_time, sc.metrics.t0, out);
      MetricAccumulator acc(sc.sample_time, sc.metrics, c.use_observer);
      SinkList both({&rs, &acc});
      // The per-instant residuals are interleaved term-major within an instant.
      const SimResult sim = Simulate(c, sc, setup_.sim, &both);
      if (!sim.ok() || rs.written() != n) return false;
      out += n * static_cast<long>(sum_terms.size());
      const Metrics mm = acc.Result();
      for (const auto& t : setup_.cost.terms)
        if (!IsSumMetric(t.metric))
          *out++ = std::sqrt(t.weight * mm.Get(t.metric, sc.duration) /
                             (S * paper_[s].Get(t.metric, sc.duration)));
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
