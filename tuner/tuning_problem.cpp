#include "tuner/tuning_problem.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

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
  if (!setup_.evaluator) setup_.evaluator = MakeBatchEvaluator(setup_.scenario_threads);
  SetUpGroups();
  const ControllerConfig& base = setup_.space.base();
  for (const auto& t : setup_.cost.terms)
    if (MetricByName(t.metric).needs_observer && !base.use_observer)
      throw InputError("objective " + t.metric + " needs a controller with an observer");
  const std::vector<Evaluation> runs = RunAll(base);
  for (std::size_t s = 0; s < runs.size(); ++s) {
    const Scenario& sc = setup_.scenarios[s];
    // A plain scenario must run with the paper's gains; an ensemble sample may fail (its group's
    // aggregate is over the samples the paper's gains succeed on).
    if (!runs[s].sim.ok() && GroupOf(s).count == 1)
      throw InputError("the paper's gains fail on scenario " + sc.name + ": " +
                       ToString(runs[s].sim.outcome) + " (" + runs[s].sim.message +
                       "); they cannot normalise the cost");
    paper_.push_back(runs[s].metrics);
    durations_.push_back(sc.duration);
  }
  std::vector<long> failed;
  paper_group_ = GroupMetrics(runs, &failed);
  for (std::size_t g = 0; g < setup_.groups.size(); ++g) {
    const ScenarioGroup& grp = setup_.groups[g];
    if (failed[g] == static_cast<long>(grp.count))
      throw InputError("the paper's gains fail on every sample of " + grp.name +
                       "; they cannot normalise the cost");
    const double d = group_durations_[g];
    for (const auto& t : setup_.cost.terms)
      if (!(paper_group_[g].Get(t.metric, d) > 0.0))
        throw InputError("objective " + t.metric + " is zero for the paper's gains on " + grp.name +
                         "; it cannot be normalised");
  }
  SetUpConstraints(runs);
  paper_cost_ = CompositeCost(setup_.cost, paper_group_, paper_group_, group_durations_);
  for (const Scenario& sc : setup_.scenarios) {
    const long n = WindowSampleCount(sc);
    window_samples_.push_back(n);
    for (const auto& t : setup_.cost.terms)
      num_residuals_ += ResidualCount(MetricByName(t.metric).id, n);
  }
  num_residuals_ += num_constraints();
}

void SimulationTuningProblem::SetUpGroups() {
  std::vector<ScenarioGroup>& groups = setup_.groups;
  if (groups.empty())
    for (std::size_t s = 0; s < setup_.scenarios.size(); ++s)
      groups.push_back({setup_.scenarios[s].name, s, 1, Aggregation{}, 0.0});
  std::size_t next = 0;
  std::string err;
  for (const ScenarioGroup& g : groups) {
    if (g.first != next || g.count < 1 || g.first + g.count > setup_.scenarios.size())
      throw InputError("scenario group " + g.name + " does not continue the scenarios in order");
    if (!g.aggregate.IsValid(&err)) throw InputError(err);
    if (!(g.max_failure_rate >= 0.0 && g.max_failure_rate < 1.0))
      throw InputError("max_failure_rate = " + FormatValue(g.max_failure_rate) +
                       " violates 0 <= max_failure_rate < 1");
    next += g.count;
    grouped_ = grouped_ || g.count > 1;
    double d = 0.0;
    for (std::size_t s = g.first; s < g.first + g.count; ++s)
      d = std::max(d, setup_.scenarios[s].duration);
    group_durations_.push_back(d);
  }
  if (next != setup_.scenarios.size())
    throw InputError("the scenario groups do not cover every scenario");
}

const ScenarioGroup& SimulationTuningProblem::GroupOf(std::size_t s) const {
  for (const ScenarioGroup& g : setup_.groups)
    if (s >= g.first && s < g.first + g.count) return g;
  return setup_.groups.back();
}

std::vector<Metrics> SimulationTuningProblem::GroupMetrics(const std::vector<Evaluation>& runs,
                                                           std::vector<long>* failed) const {
  std::vector<Metrics> out;
  failed->assign(setup_.groups.size(), 0);
  for (std::size_t g = 0; g < setup_.groups.size(); ++g) {
    const ScenarioGroup& grp = setup_.groups[g];
    Metrics agg;
    std::vector<double> values;
    for (const MetricDef& def : kMetricTable) {
      values.clear();
      bool present = true;
      for (std::size_t s = grp.first; s < grp.first + grp.count; ++s) {
        if (!runs[s].sim.ok()) continue;
        if (def.needs_observer && !runs[s].metrics.Value(def.id)) {
          present = false;
          break;
        }
        values.push_back(runs[s].metrics.Get(def.id, setup_.scenarios[s].duration));
      }
      if (present && !values.empty()) agg.Set(def.id, Aggregate(grp.aggregate, values));
    }
    for (std::size_t s = grp.first; s < grp.first + grp.count; ++s)
      if (!runs[s].sim.ok()) ++(*failed)[g];
    out.push_back(agg);
  }
  return out;
}

std::vector<Evaluation> SimulationTuningProblem::RunAll(const ControllerConfig& c) const {
  const std::size_t S = setup_.scenarios.size();
  std::vector<Evaluation> runs(S);
  // Every run is a pure function of (c, scenario): the results do not depend on the evaluator.
  setup_.evaluator->Run(S, [&](std::size_t begin, std::size_t end) {
    std::vector<LaneRun> lr;
    for (std::size_t s = begin; s < end; ++s) lr.push_back({c, setup_.scenarios[s]});
    std::vector<Evaluation> got = EvaluateRuns(lr, setup_.sim, setup_.evaluator->lanes());
    std::move(got.begin(), got.end(), runs.begin() + static_cast<std::ptrdiff_t>(begin));
  });
  return runs;
}

std::vector<double> SimulationTuningProblem::lower_bounds() const {
  return std::vector<double>(dim(), 0.0);
}
std::vector<double> SimulationTuningProblem::upper_bounds() const {
  return std::vector<double>(dim(), 1.0);
}
std::size_t SimulationTuningProblem::num_constraints() const { return slots_.size(); }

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
    if (!c.design() && std::find(out.begin(), out.end(), c.metric) == out.end())
      out.push_back(c.metric);
  return out;
}

std::vector<std::string> SimulationTuningProblem::constraint_names() const {
  std::vector<std::string> out;
  for (const ConstraintSlot& sl : slots_) out.push_back(sl.label);
  return out;
}

std::string SimulationTuningProblem::PreCheck(const ControllerConfig& c,
                                              StiffnessReport* stiffness) const {
  std::string err;
  if (!c.IsValid(&err)) return "invalid";
  *stiffness = Stiffness(c);
  return stiffness->pass ? "" : "step_size_check";
}

CandidateResult SimulationTuningProblem::EvaluateConfig(const ControllerConfig& c) const {
  CandidateResult res;
  res.config = c;
  res.eval.failure = PreCheck(c, &res.stiffness);
  if (!res.eval.failure.empty()) {
    res.eval.ok = false;
    return res;
  }
  res.runs = RunAll(c);
  Combine(c, res.runs, &res.eval);
  return res;
}

std::vector<CandidateResult> SimulationTuningProblem::EvaluateConfigs(
    std::span<const ControllerConfig> cs, int lanes) const {
  const std::size_t S = setup_.scenarios.size();
  std::vector<CandidateResult> out(cs.size());
  std::vector<LaneRun> runs;
  std::vector<std::size_t> survivors;
  for (std::size_t k = 0; k < cs.size(); ++k) {
    out[k].config = cs[k];
    out[k].eval.failure = PreCheck(cs[k], &out[k].stiffness);
    if (!out[k].eval.failure.empty()) continue;
    survivors.push_back(k);
    for (const Scenario& sc : setup_.scenarios) runs.push_back({cs[k], sc});
  }
  std::vector<Evaluation> ev = EvaluateRuns(runs, setup_.sim, lanes);
  for (std::size_t j = 0; j < survivors.size(); ++j) {
    CandidateResult& r = out[survivors[j]];
    r.runs.assign(std::make_move_iterator(ev.begin() + static_cast<std::ptrdiff_t>(j * S)),
                  std::make_move_iterator(ev.begin() + static_cast<std::ptrdiff_t>((j + 1) * S)));
    Combine(r.config, r.runs, &r.eval);
  }
  return out;
}

void SimulationTuningProblem::Combine(const ControllerConfig& c,
                                      const std::vector<Evaluation>& runs,
                                      ProblemEvaluation* out) const {
  ProblemEvaluation& pe = *out;
  const std::size_t S = setup_.scenarios.size();
  // A failed run fails the candidate unless its group tolerates that many failures.
  std::vector<long> failed;
  const std::vector<Metrics> mg = GroupMetrics(runs, &failed);
  for (std::size_t g = 0; g < setup_.groups.size() && pe.failure.empty(); ++g) {
    const ScenarioGroup& grp = setup_.groups[g];
    if (static_cast<double>(failed[g]) <= grp.max_failure_rate * static_cast<double>(grp.count))
      continue;
    for (std::size_t s = grp.first; s < grp.first + grp.count; ++s)
      if (!runs[s].sim.ok()) {
        pe.failure = ToString(runs[s].sim.outcome);
        break;
      }
  }
  for (std::size_t s = 0; s < S; ++s)
    for (const std::string& name : MetricNames())
      if (!MetricByName(name).needs_observer || c.use_observer)
        pe.extras.push_back(runs[s].sim.ok() ? runs[s].metrics.Get(name, durations_[s])
                                             : std::nan(""));
  if (!pe.failure.empty()) {
    pe.ok = false;
    return;
  }
  pe.ok = true;
  pe.cost = CompositeCost(setup_.cost, mg, paper_group_, group_durations_);
  pe.constraints = ConstraintValuesFor(c, mg, &runs);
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
  return EvaluateBatch({u}).front();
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
      MetricAccumulator acc(sc, c.use_observer);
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
    // Without aggregated groups, group s is scenario s (has_residuals), so m serves as mg.
    for (double g : ConstraintValuesFor(c, m))
      *out++ = std::sqrt(setup_.penalty_mu) * std::max(0.0, g);
    return std::all_of(r->begin(), r->end(), [](double v) { return std::isfinite(v); });
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace smctune
