#include "objectives/evaluate.hpp"

#include <algorithm>
#include <limits>

#include "objectives/lane_metrics.hpp"

namespace smctune {

Evaluation Evaluate(const ControllerConfig& c, const Scenario& sc, const SimOptions& opt,
                    bool record) {
  Evaluation ev;
  MetricAccumulator acc(sc.sample_time, sc.metrics, c.use_observer);
  if (record) {
    TrajectoryRecorder rec;
    rec.samples.reserve(static_cast<std::size_t>(sc.Steps()));
    SinkList both({&acc, &rec});
    ev.sim = Simulate(c, sc, opt, &both);
    ev.trajectory = std::move(rec.samples);
  } else {
    ev.sim = Simulate(c, sc, opt, &acc);
  }
  ev.metrics = acc.Result();
  return ev;
}

namespace {

// runs[begin, end) share a structure: one SimulateLanes call, or one by one if it refuses them.
// Returns the number of runs the lane kernel simulated (0 or end - begin).
long EvaluateGroup(std::span<const LaneRun> runs, std::size_t begin, std::size_t end,
                   const SimOptions& opt, std::vector<Evaluation>* out) {
  const std::span<const LaneRun> group = runs.subspan(begin, end - begin);
  LaneMetricAccumulator acc(group);
  std::vector<SimResult> sims;
  try {
    sims = SimulateLanes(group, opt, &acc, LaneIsaFor(group.size()));
  } catch (const InputError&) {
    for (std::size_t i = begin; i < end; ++i)
      (*out)[i] = Evaluate(runs[i].controller, runs[i].scenario, opt);
    return 0;
  }
  for (std::size_t i = begin; i < end; ++i) {
    (*out)[i].sim = std::move(sims[i - begin]);
    (*out)[i].metrics = acc.Result(i - begin);
  }
  return static_cast<long>(end - begin);
}

}  // namespace

std::vector<Evaluation> EvaluateRuns(std::span<const LaneRun> runs, const SimOptions& opt,
                                     int lanes, long* laned) {
  std::vector<Evaluation> out(runs.size());
  long on_lanes = 0;
  const std::size_t width = static_cast<std::size_t>(std::max(1, lanes));
  for (std::size_t i = 0; i < runs.size();) {
    if (width == 1 || !LaneStructureError(runs[i], runs[i], opt).empty()) {
      out[i] = Evaluate(runs[i].controller, runs[i].scenario, opt);
      ++i;
      continue;
    }
    std::size_t end = i + 1;
    while (end < runs.size() && end - i < width &&
           LaneStructureError(runs[i], runs[end], opt).empty())
      ++end;
    if (end - i == 1) {  // a lane group of one costs a whole group: the scalar run is cheaper
      out[i] = Evaluate(runs[i].controller, runs[i].scenario, opt);
      i = end;
      continue;
    }
    on_lanes += EvaluateGroup(runs, i, end, opt, &out);
    i = end;
  }
  if (laned) *laned = on_lanes;
  return out;
}

}  // namespace smctune
