#include "objectives/lane_metrics.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace smctune {

namespace {

// One instant's inputs, copied out of the LaneSamples arrays so that the fold loop reads
// memory that nothing it writes can alias; lanes from the group's count to the kernel's width
// are zeros, not taken (and those past the width are not read).
struct Instant {
  double t;
  double take[kMaxLaneWidth];  // 1: live (a double: bool lanes kept GCC 12 from vectorising)
  double x1[kMaxLaneWidth], r[kMaxLaneWidth], xd[kMaxLaneWidth], u[kMaxLaneWidth];
  double d_hat[kMaxLaneWidth], d[kMaxLaneWidth];
};

using Block = LaneMetricAccumulator::Block;

template <std::size_t... I>
inline void FoldLane(bool take, const MetricStep& x, Block* __restrict b, int j,
                     std::index_sequence<I...>) {
  (metric_fold::Fold<I>(take, x, b->band[j], b->acc[I][j], b->aux[I][j], b->last_outside_t[j]),
   ...);
}

// MetricAccumulator::OnSample for every lane of the block, as selects (a lane that does not
// take the instant keeps its state). Built for AVX-512, AVX2 and the baseline where the
// compiler supports function multiversioning; every clone computes the same IEEE operations
// (no contraction: -ffp-contract=off for this file).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
void FoldInstant(Block* __restrict b, const Instant* __restrict in, int width) {
  for (int j = 0; j < width; ++j) {
    const bool take = (in->take[j] != 0.0) & InMetricWindow(in->t, b->t0[j], b->ts[j]);
    const bool first = b->samples[j] == 0.0;
    const MetricMove mv{b->x1_0[j], b->dir[j], b->scale[j], b->bias[j]};
    const MetricStep x =
        MakeMetricStep(in->t, b->ts[j], in->x1[j], in->r[j], in->xd[j], in->u[j], b->u_prev[j],
                       first, in->d_hat[j], in->d[j], mv, b->target[j]);
    FoldLane(take, x, b, j, std::make_index_sequence<kNumMetrics>{});
    b->first_t[j] = take & first ? in->t : b->first_t[j];
    b->u_prev[j] = take ? in->u[j] : b->u_prev[j];
    const double count = b->samples[j] + 1.0;
    b->samples[j] = take ? count : b->samples[j];
  }
}

}  // namespace

LaneMetricAccumulator::LaneMetricAccumulator(std::span<const LaneRun> runs) {
  for (const LaneRun& r : runs) {
    ts_.push_back(r.scenario.sample_time);
    targets_.push_back(MetricTarget(r.scenario));
    windows_.push_back(r.scenario.metrics);
    observer_.push_back(r.controller.use_observer);
  }
}

void LaneMetricAccumulator::OnSamples(const LaneSamples& s) {
  if (width_ == 0) {
    if (s.width < 1 || s.width > kMaxLaneWidth)
      throw std::logic_error("LaneMetricAccumulator: lane width " + std::to_string(s.width));
    width_ = s.width;
    const std::size_t w = static_cast<std::size_t>(width_);
    blocks_.assign((size() + w - 1) / w, Block{});
    for (std::size_t i = 0; i < size(); ++i) {
      Block& b = blocks_[i / w];
      const std::size_t j = i % w;
      b.ts[j] = ts_[i], b.t0[j] = windows_[i].t0, b.band[j] = windows_[i].arrival_band;
      b.target[j] = targets_[i];
      const MetricFolds initial;
      b.last_outside_t[j] = initial.last_outside_t;
      for (std::size_t m = 0; m < kNumMetrics; ++m)
        b.acc[m][j] = initial.acc[m], b.aux[m][j] = initial.aux[m];
    }
  }
  if (s.width != width_ || s.first % static_cast<std::size_t>(width_) != 0 || s.count < 0 ||
      s.count > width_ || s.first + static_cast<std::size_t>(s.count) > size())
    throw std::logic_error("LaneMetricAccumulator: samples of runs [" + std::to_string(s.first) +
                           ", +" + std::to_string(s.count) + ") in groups of " +
                           std::to_string(s.width) + " do not fit its " + std::to_string(size()) +
                           " runs in groups of " + std::to_string(width_));
  Instant in;
  in.t = s.t;
  // One loop, not memcpy calls (GCC turns copy loops into them, which cost more than the
  // fold for the 2- and 4-lane kernels of the tuner's libm lanes).
  for (int j = 0; j < width_; ++j) {
    const bool run = j < s.count;
    in.take[j] = run && s.live[j] ? 1.0 : 0.0;
    in.x1[j] = run ? s.x1[j] : 0.0, in.r[j] = run ? s.r[j] : 0.0, in.xd[j] = run ? s.xd[j] : 0.0,
    in.u[j] = run ? s.u[j] : 0.0;
    in.d_hat[j] = run ? s.d_hat[j] : 0.0, in.d[j] = run ? s.d[j] : 0.0;
  }
  Block* b = &blocks_[s.first / static_cast<std::size_t>(width_)];
  // A lane's move is fixed at its window's first instant (rare: a scalar branch, outside the
  // vectorised fold).
  for (int j = 0; j < width_; ++j)
    if (in.take[j] != 0.0 && b->samples[j] == 0.0 && InMetricWindow(in.t, b->t0[j], b->ts[j])) {
      const MetricMove mv = MakeMetricMove(in.x1[j], b->target[j]);
      b->x1_0[j] = mv.x1_0, b->dir[j] = mv.dir, b->scale[j] = mv.scale, b->bias[j] = mv.bias;
    }
  FoldInstant(b, &in, width_);
}

Metrics LaneMetricAccumulator::Result(std::size_t i) const {
  MetricFolds f;
  if (width_ > 0) {
    const Block& b = blocks_[i / static_cast<std::size_t>(width_)];
    const std::size_t j = i % static_cast<std::size_t>(width_);
    for (std::size_t m = 0; m < kNumMetrics; ++m) f.acc[m] = b.acc[m][j], f.aux[m] = b.aux[m][j];
    f.last_outside_t = b.last_outside_t[j];
    f.first_t = b.first_t[j];
    f.samples = static_cast<long>(b.samples[j]);
  }
  return ResolveMetrics(f, ts_.at(i), observer_.at(i));
}

}  // namespace smctune
