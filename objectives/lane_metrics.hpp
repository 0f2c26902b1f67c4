#pragma once
// The streaming metrics of every run of one SimulateLanes call (core/batch_simulator.hpp) at
// once: each control instant of a lane group is folded in structure-of-arrays form, one loop over
// the lanes that the compiler vectorises, with the same fold per lane as MetricAccumulator
// (objectives/metrics.hpp, metric_fold::Fold over kMetricTable). Result(i) equals the Result()
// of a MetricAccumulator that received run i's samples, bit for bit (tested). It exists because
// per-run accumulators behind SimulateLanes' per-run sinks cost a Sample and a virtual call per
// lane and instant.

#include <cstddef>
#include <span>
#include <vector>

#include "core/batch_simulator.hpp"
#include "objectives/metrics.hpp"

namespace smctune {

class LaneMetricAccumulator final : public LaneSampleSink {
 public:
  /// One accumulator per run: its scenario's sample time and metric window, and whether its
  /// controller has an observer. Hand it to SimulateLanes with the same runs.
  explicit LaneMetricAccumulator(std::span<const LaneRun> runs);
  /// Throws std::logic_error if s does not fit the runs (group past the end, width changed).
  void OnSamples(const LaneSamples& s) override;
  /// Run i's metrics so far (MetricAccumulator::Result()).
  Metrics Result(std::size_t i) const;
  std::size_t size() const { return ts_.size(); }

  /// The fold state of up to kMaxLaneWidth runs (one lane group), lane j at index j.
  struct alignas(64) Block {
    double acc[kNumMetrics][kMaxLaneWidth], aux[kNumMetrics][kMaxLaneWidth];
    double last_outside_t[kMaxLaneWidth], first_t[kMaxLaneWidth], u_prev[kMaxLaneWidth];
    double x1_0[kMaxLaneWidth], dir[kMaxLaneWidth], scale[kMaxLaneWidth], bias[kMaxLaneWidth];
    double target[kMaxLaneWidth];   ///< MetricMove's fields, fixed at the window's first instant
    double samples[kMaxLaneWidth];  ///< a count (exact in a double up to 2^53)
    double ts[kMaxLaneWidth], t0[kMaxLaneWidth], band[kMaxLaneWidth];
  };

 private:
  std::vector<double> ts_, targets_;
  std::vector<MetricWindow> windows_;
  std::vector<bool> observer_;
  int width_ = 0;              // the kernel's lanes, from the first OnSamples
  std::vector<Block> blocks_;  // run i: blocks_[i / width_], lane i % width_
};

}  // namespace smctune
