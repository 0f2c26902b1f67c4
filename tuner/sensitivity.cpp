#include "tuner/sensitivity.hpp"

#include <algorithm>
#include <cmath>
#include <exception>

#include "core/math.hpp"
#include "core/parameters.hpp"
#include "objectives/metric_table.hpp"

namespace smctune {

namespace {

// The outputs of one evaluated candidate.
PointValue PointValueOf(const SimulationTuningProblem& problem,
                        const std::vector<SensitivityOutput>& outputs, const CandidateResult& r) {
  PointValue v;
  try {
    if (!r.eval.ok) {
      v.failure = r.eval.failure;
      return v;
    }
    std::vector<long> failed;
    const std::vector<Metrics> mg = problem.GroupMetrics(r.runs, &failed);
    const auto& groups = problem.groups();
    const auto& sc = problem.setup().scenarios;
    for (const SensitivityOutput& o : outputs) {
      std::size_t g = 0;
      while (groups[g].name != o.group) ++g;
      double end = 0.0;  // a run that never settles counts arrival_time as the window's end
      for (std::size_t s = groups[g].first; s < groups[g].first + groups[g].count; ++s)
        end = std::max(end, sc[s].duration);
      v.outputs.push_back(mg[g].Get(o.metric, end));
    }
    v.ok = true;
  } catch (const std::exception& e) {
    v.ok = false;
    v.outputs.clear();
    v.failure = std::string("exception: ") + e.what();
  }
  return v;
}

}  // namespace

PointValue SensitivityPointValue(const SimulationTuningProblem& problem,
                                 const std::vector<SensitivityOutput>& outputs,
                                 const ControllerConfig& c) {
  try {
    return PointValueOf(problem, outputs, problem.EvaluateConfig(c));
  } catch (const std::exception& e) {
    return {false, std::string("exception: ") + e.what(), {}};
  }
}

namespace {

std::vector<SensitivityParameter> ParametersOf(const ParameterSpace& space) {
  std::vector<SensitivityParameter> out;
  const std::vector<double> values = space.Values(space.base());
  const std::vector<double> searched = space.Searched(space.base());
  for (std::size_t i = 0; i < space.dim(); ++i) {
    const FreeParameter& f = space.parameters()[i];
    out.push_back({f.name, f.lo, f.hi, f.scale, values[i], searched[i],
                   !ParameterNamed(f.name).greater_than.empty()});
  }
  return out;
}

std::vector<LocalAxis> AxesOf(const std::vector<SensitivityParameter>& params) {
  std::vector<LocalAxis> axes;
  for (const SensitivityParameter& p : params) {
    const ParameterInfo& info = ParameterNamed(p.name);
    // The searched coordinate's domain: an offset must stay > 0, a value in its table domain.
    const Domain dom = p.offset ? Domain::Positive() : info.domain;
    axes.push_back({p.name, p.searched, p.hi - p.lo, [dom](double v) { return dom.Contains(v); }});
  }
  return axes;
}

}  // namespace

SensitivityStudy RunSensitivity(const SimulationTuningProblem& problem,
                                const SensitivityOptions& options,
                                const BatchEvaluator& evaluator) {
  std::string err;
  if (!options.IsValid(&err)) throw InputError(err);
  const ParameterSpace& space = problem.setup().space;
  if (space.dim() == 0) throw InputError("the gain set has no free parameter");
  SensitivityStudy st;
  st.controller = space.base().name;
  st.options = options;
  for (const std::string& m : options.objectives)
    if (MetricByName(m).needs_observer && !space.base().use_observer)
      throw InputError("objective " + m + " needs a controller with an observer");
  const auto& groups = problem.groups();
  for (const ScenarioGroup& g : groups)
    for (const std::string& m : options.objectives)
      st.outputs.push_back({g.name, m, groups.size() == 1 ? m : m + "@" + g.name});
  st.parameters = ParametersOf(space);
  st.local_design = MakeLocalDesign(AxesOf(st.parameters), options.step);

  // Every candidate of the study, local points first, then Morris points.
  std::vector<ControllerConfig> configs;
  for (std::size_t i = 0; i < st.local_design.points.size(); ++i)
    configs.push_back(space.WithSearched(LocalPointValues(st.local_design, i)));
  if (options.morris) {
    st.morris_design = MakeMorrisDesign(space.dim(), options.morris_options);
    for (const auto& u : st.morris_design->points) configs.push_back(space.Decode(u));
  }
  std::vector<PointValue> values(configs.size());
  // A range's candidates are simulated together on the evaluator's lanes (the same values as
  // one by one); should that throw, each candidate gets its own result.
  evaluator.Run(configs.size(), [&](std::size_t begin, std::size_t end) {
    try {
      const std::vector<CandidateResult> rs = problem.EvaluateConfigs(
          std::span<const ControllerConfig>(configs).subspan(begin, end - begin),
          evaluator.lanes());
      for (std::size_t i = begin; i < end; ++i)
        values[i] = PointValueOf(problem, st.outputs, rs[i - begin]);
    } catch (const std::exception&) {
      for (std::size_t i = begin; i < end; ++i)
        values[i] = SensitivityPointValue(problem, st.outputs, configs[i]);
    }
  });
  st.simulations = static_cast<long>(configs.size());
  st.scenario_runs = st.simulations * static_cast<long>(problem.setup().scenarios.size());

  const std::size_t nl = st.local_design.points.size();
  const std::vector<PointValue> local(values.begin(), values.begin() + static_cast<long>(nl));
  if (!local[0].ok)
    throw InputError("the gain set " + st.controller + " fails: " + local[0].failure +
                     "; no sensitivity at a failing point");
  st.local = AssembleLocal(st.local_design, local);
  if (options.morris) {
    const std::vector<PointValue> morris(values.begin() + static_cast<long>(nl), values.end());
    st.morris = AssembleMorris(*st.morris_design, st.outputs.size(), morris);
    std::vector<PointValue> logs = morris;
    for (PointValue& v : logs) {
      if (!v.ok) continue;
      for (double& x : v.outputs) {
        if (!(x > 0.0)) {
          v = {false, "non_positive", {}};
          break;
        }
        x = std::log(x);
      }
    }
    st.morris_log = AssembleMorris(*st.morris_design, st.outputs.size(), logs);
  }
  return st;
}

}  // namespace smctune
