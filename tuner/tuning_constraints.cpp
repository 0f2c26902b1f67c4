// The constraints of a tuning problem (tuning_problem.hpp): each checked against the structure
// and the paper's values when the problem is made, one slot per scenario group or sample time.
#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "core/math.hpp"
#include "tuner/tuning_problem.hpp"

namespace smctune {

void SimulationTuningProblem::SetUpConstraints(const std::vector<Evaluation>& paper_runs) {
  const ControllerConfig& base = setup_.space.base();
  std::vector<double> ts;  // distinct sample times, in order of first appearance
  for (const Scenario& sc : setup_.scenarios)
    if (std::find(ts.begin(), ts.end(), sc.sample_time) == ts.end()) ts.push_back(sc.sample_time);
  for (std::size_t i = 0; i < setup_.cost.constraints.size(); ++i) {
    const MetricConstraint& c = setup_.cost.constraints[i];
    const std::string where = "constraint " + c.ToString();
    if (const DesignMetricDef* d = c.design()) {
      RequireDesignMetric(*d, base, where);
      for (std::size_t k = 0; k < (d->uses_sample_time ? ts.size() : 1); ++k) {
        const std::string label =
            d->uses_sample_time ? "design (Ts = " + FormatValue(ts[k]) + " s): " : "design: ";
        if (c.relative_to_paper && !(*d->eval(base, ts[k]) > 0.0))
          throw InputError(where + " is relative to the paper's value " +
                           FormatValue(*d->eval(base, ts[k])) + "; it must be > 0");
        slots_.push_back({i, 0, ts[k], label + c.ToString(), {}});
      }
      continue;
    }
    if (MetricByName(c.metric).needs_observer && !base.use_observer)
      throw InputError(where + " needs a controller with an observer");
    for (std::size_t g = 0; g < setup_.groups.size(); ++g) {
      const ScenarioGroup& grp = setup_.groups[g];
      if (c.relative_to_paper) CheckRelativeLimit(c, g, where);
      // The paper's side of the slot is fixed: with its own aggregate, re-aggregated once here.
      slots_.push_back(
          {i, g, 0.0, grp.name + ": " + c.ToString(),
           c.aggregate ? OwnAggregate(c, g, paper_runs, paper_group_[g]) : paper_group_[g]});
    }
  }
}

// A relative limit needs a paper value that means something: above zero, and for a metric in
// x1's unit (overshoot, ss_error) above the arrival band, inside which a value is what the
// reports call settled (rounding noise, as a 1e-12 m overshoot): F times it holds the set to
// noise.
void SimulationTuningProblem::CheckRelativeLimit(const MetricConstraint& c, std::size_t g,
                                                 const std::string& where) const {
  const ScenarioGroup& grp = setup_.groups[g];
  const double paper = paper_group_[g].Get(c.metric, group_durations_[g]);
  if (!(paper > 0.0)) throw InputError(where + " is relative to a zero paper value on " + grp.name);
  if (std::string_view(MetricByName(c.metric).unit) != "x1 unit") return;
  double band = 0.0;
  for (std::size_t s = grp.first; s < grp.first + grp.count; ++s)
    band = std::max(band, setup_.scenarios[s].metrics.arrival_band);
  if (paper <= band)
    throw InputError(where + " is relative to the paper's " + c.metric + " of " +
                     FormatValue(paper) + " on " + grp.name + ", inside the arrival band " +
                     FormatValue(band) + " (rounding, not a response): give an absolute limit, " +
                     "e.g. " + c.metric + "<=" + FormatValue(band));
}

Metrics SimulationTuningProblem::OwnAggregate(const MetricConstraint& mc, std::size_t g,
                                              const std::vector<Evaluation>& runs,
                                              Metrics mg) const {
  const ScenarioGroup& grp = setup_.groups[g];
  const MetricDef& def = MetricByName(mc.metric);
  std::vector<double> values;
  for (std::size_t s = grp.first; s < grp.first + grp.count; ++s)
    if (runs[s].sim.ok() && runs[s].metrics.Has(mc.metric))
      values.push_back(runs[s].metrics.Get(def.id, setup_.scenarios[s].duration));
  if (!values.empty()) mg.Set(def.id, Aggregate(*mc.aggregate, values));
  return mg;
}

std::vector<ConstraintReading> SimulationTuningProblem::ConstraintReadings(
    const ControllerConfig& c, const std::vector<Metrics>& mg,
    const std::vector<Evaluation>* runs) const {
  std::vector<ConstraintReading> out;
  out.reserve(slots_.size());
  for (const ConstraintSlot& sl : slots_) {
    const MetricConstraint& mc = setup_.cost.constraints[sl.constraint];
    if (mc.design()) {
      out.push_back(ReadDesignConstraint(mc, c, setup_.space.base(), sl.ts));
    } else if (mc.aggregate && runs) {
      const std::size_t g = sl.group;
      out.push_back(
          ReadConstraint(mc, OwnAggregate(mc, g, *runs, mg[g]), sl.paper, group_durations_[g]));
    } else {
      out.push_back(ReadConstraint(mc, mg[sl.group], sl.paper, group_durations_[sl.group]));
    }
  }
  return out;
}

std::vector<double> SimulationTuningProblem::ConstraintValuesFor(
    const ControllerConfig& c, const std::vector<Metrics>& mg,
    const std::vector<Evaluation>* runs) const {
  std::vector<double> g;
  for (const ConstraintReading& r : ConstraintReadings(c, mg, runs)) g.push_back(r.g);
  return g;
}

}  // namespace smctune
