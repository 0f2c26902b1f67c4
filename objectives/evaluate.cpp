#include "objectives/evaluate.hpp"

#include <algorithm>
#include <limits>

#include "objectives/lane_metrics.hpp"

namespace smctune {

Evaluation Evaluate(const ControllerConfig& c, const Scenario& sc, const SimOptions& opt,
                    bool record) {
  Evaluation ev;
  MetricAccumulator acc(sc, c.use_observer);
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

// The metrics of a lane group and, if asked, every run's samples (as TrajectoryRecorder).
class GroupSink final : public LaneSampleSink {
 public:
  GroupSink(std::span<const LaneRun> group, bool record)
      : acc(group), samples(record ? group.size() : 0), record_(record) {}
  void OnSamples(const LaneSamples& s) override {
    acc.OnSamples(s);
    if (!record_) return;
    for (int i = 0; i < s.count; ++i)
      if (s.live[i]) samples[s.first + static_cast<std::size_t>(i)].push_back(s.At(i));
  }
  LaneMetricAccumulator acc;
  std::vector<std::vector<Sample>> samples;  ///< run i's samples (record only)

 private:
  bool record_;
};

// runs[begin, end) share a structure: one SimulateLanes call, or one by one if it refuses them.
// Returns the number of runs the lane kernel simulated (0 or end - begin).
long EvaluateGroup(std::span<const LaneRun> runs, std::size_t begin, std::size_t end,
                   const SimOptions& opt, bool record, std::vector<Evaluation>* out) {
  const std::span<const LaneRun> group = runs.subspan(begin, end - begin);
  GroupSink sink(group, record);
  std::vector<SimResult> sims;
  try {
    sims = SimulateLanes(group, opt, &sink, LaneIsaFor(group.size()));
  } catch (const InputError&) {
    for (std::size_t i = begin; i < end; ++i)
      (*out)[i] = Evaluate(runs[i].controller, runs[i].scenario, opt, record);
    return 0;
  }
  for (std::size_t i = begin; i < end; ++i) {
    (*out)[i].sim = std::move(sims[i - begin]);
    (*out)[i].metrics = sink.acc.Result(i - begin);
    if (record) (*out)[i].trajectory = std::move(sink.samples[i - begin]);
  }
  return static_cast<long>(end - begin);
}

}  // namespace

std::vector<Evaluation> EvaluateRuns(std::span<const LaneRun> runs, const SimOptions& opt,
                                     int lanes, long* laned, bool record) {
  std::vector<Evaluation> out(runs.size());
  long on_lanes = 0;
  const std::size_t width = static_cast<std::size_t>(std::max(1, lanes));
  for (std::size_t i = 0; i < runs.size();) {
    if (width == 1 || !LaneStructureError(runs[i], runs[i], opt).empty()) {
      out[i] = Evaluate(runs[i].controller, runs[i].scenario, opt, record);
      ++i;
      continue;
    }
    std::size_t end = i + 1;
    while (end < runs.size() && end - i < width &&
           LaneStructureError(runs[i], runs[end], opt).empty())
      ++end;
    if (end - i == 1) {  // a lane group of one costs a whole group: the scalar run is cheaper
      out[i] = Evaluate(runs[i].controller, runs[i].scenario, opt, record);
      i = end;
      continue;
    }
    on_lanes += EvaluateGroup(runs, i, end, opt, record, &out);
    i = end;
  }
  if (laned) *laned = on_lanes;
  return out;
}

}  // namespace smctune
