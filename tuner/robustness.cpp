#include "tuner/robustness.hpp"

#include <algorithm>
#include <variant>

#include "core/math.hpp"
#include "objectives/aggregate.hpp"
#include "objectives/evaluate.hpp"
#include "results/ensemble.hpp"

namespace smctune {
namespace {

Json Uniform(double nominal, double spread) {
  const double a = nominal * (1.0 - spread), b = nominal * (1.0 + spread);
  return {{"dist", "uniform"}, {"low", std::min(a, b)}, {"high", std::max(a, b)}};
}

struct Runs {
  std::vector<double> iae, effort;
  std::vector<bool> ok;
};

Runs RunAll(const ControllerConfig& c, const std::vector<Scenario>& samples,
            const SimOptions& sim) {
  Runs r;
  for (const Scenario& sc : samples) {
    const Evaluation ev = Evaluate(c, sc, sim);
    r.ok.push_back(ev.sim.ok());
    if (!ev.sim.ok()) continue;
    r.iae.push_back(ev.metrics.Get("iae", sc.duration));
    r.effort.push_back(ev.metrics.Get("effort", sc.duration));
  }
  return r;
}

}  // namespace

Json MismatchEnsembleJson(const Scenario& base, const RobustnessOptions& o) {
  Scenario nominal = base;
  if (!nominal.design_model) nominal.design_model = nominal.plant;
  Json uncertain = Json::object();
  if (const auto* p = std::get_if<InvertedPendulum::Params>(&base.plant)) {
    uncertain["plant.mc"] = Uniform(p->mc, o.spread);
    uncertain["plant.mp"] = Uniform(p->mp, o.spread);
    uncertain["plant.l"] = Uniform(p->l, o.spread);
    uncertain["plant.g"] = Uniform(p->g, o.spread);
  } else {
    for (const auto& [name, value] : std::get<ExpressionPlantSpec>(base.plant).parameters)
      if (value != 0.0) uncertain["plant.parameters." + name] = Uniform(value, o.spread);
  }
  return {{"base", ScenarioToJson(nominal)}, {"uncertain", uncertain}, {"seed", o.seed}};
}

RobustnessReport CheckRobustness(const ControllerConfig& tuned, const ControllerConfig& paper,
                                 const Scenario& base, const SimOptions& sim,
                                 const RobustnessOptions& o) {
  const Ensemble e = EnsembleFromJson(MismatchEnsembleJson(base, o));
  std::vector<Scenario> samples;
  for (long i = 0; i < o.samples; ++i)
    samples.push_back(DrawSample(e, static_cast<std::uint64_t>(i)).scenario);
  SimOptions plain = sim;
  plain.fail_on_b_floor = false;  // the floor is a safeguard here, not a failure
  const Runs t = RunAll(tuned, samples, plain), p = RunAll(paper, samples, plain);
  RobustnessReport r;
  r.samples = o.samples;
  for (long i = 0; i < o.samples; ++i) {
    r.tuned_failures += t.ok[i] ? 0 : 1;
    r.paper_failures += p.ok[i] ? 0 : 1;
    if (!t.ok[i] && p.ok[i]) ++r.failures_where_paper_succeeds;
  }
  if (!t.iae.empty()) {
    r.tuned_p90_iae = Quantile(t.iae, 0.9);
    r.tuned_p90_effort = Quantile(t.effort, 0.9);
  }
  if (!p.iae.empty()) {
    r.paper_p90_iae = Quantile(p.iae, 0.9);
    r.paper_p90_effort = Quantile(p.effort, 0.9);
  }
  std::vector<std::string> why;
  if (r.failures_where_paper_succeeds > 0)
    why.push_back("fails on " + std::to_string(r.failures_where_paper_succeeds) +
                  " mismatched plant(s) where the paper's gains succeed");
  if (!t.iae.empty() && !p.iae.empty()) {
    const auto limit = [](double f) {
      return f == 1.0 ? std::string() : " (limit " + FormatNumber("%g", f) + "x)";
    };
    if (r.tuned_p90_iae > o.iae_limit * r.paper_p90_iae)
      why.push_back("p90 IAE " + FormatNumber("%.3g", r.tuned_p90_iae / r.paper_p90_iae) +
                    "x the paper's" + limit(o.iae_limit));
    if (r.tuned_p90_effort > o.effort_limit * r.paper_p90_effort)
      why.push_back("p90 effort " + FormatNumber("%.3g", r.tuned_p90_effort / r.paper_p90_effort) +
                    "x the paper's" + limit(o.effort_limit));
  }
  r.fragile = !why.empty();
  for (const std::string& w : why) r.reason += (r.reason.empty() ? "" : "; ") + w;
  if (r.fragile) r.reason += " on the +-20% plant mismatch ensemble";
  return r;
}

RobustnessOptions RobustnessLimitsFrom(const std::vector<MetricConstraint>& constraints,
                                       RobustnessOptions o) {
  bool iae = false, effort = false;
  for (const MetricConstraint& c : constraints) {
    if (c.sense != ConstraintSense::kAtMost || !c.relative_to_paper) continue;
    if (c.metric == "iae") {
      o.iae_limit = iae ? std::min(o.iae_limit, c.limit) : c.limit;
      iae = true;
    }
    if (c.metric == "effort") {
      o.effort_limit = effort ? std::min(o.effort_limit, c.limit) : c.limit;
      effort = true;
    }
  }
  return o;
}

Json RobustnessJson(const RobustnessReport& r, const RobustnessOptions& o) {
  auto num = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  return {{"ensemble", "plant parameters uniform within +-" + FormatNumber("%g", 100 * o.spread) +
                           "%, design model nominal, seed " + std::to_string(o.seed)},
          {"samples", r.samples},
          {"iae_limit", o.iae_limit},
          {"effort_limit", o.effort_limit},
          {"tuned_p90_iae", num(r.tuned_p90_iae)},
          {"paper_p90_iae", num(r.paper_p90_iae)},
          {"tuned_p90_effort", num(r.tuned_p90_effort)},
          {"paper_p90_effort", num(r.paper_p90_effort)},
          {"tuned_failures", r.tuned_failures},
          {"paper_failures", r.paper_failures},
          {"failures_where_paper_succeeds", r.failures_where_paper_succeeds},
          {"fragile", r.fragile},
          {"reason", r.reason}};
}

}  // namespace smctune
