#include "objectives/evaluate.hpp"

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

}  // namespace smctune
