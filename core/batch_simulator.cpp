// The host side of the lane-batched simulator (batch_simulator.hpp): grouping, the per-lane
// scalar parts of core/simulator.cpp's Runner and the kernel dispatch. The group's set-up and
// the structure check are in core/batch_setup.cpp.
#include "core/batch_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <variant>

#include "core/batch_kernel.hpp"
#include "core/batch_setup.hpp"
#include "core/lane_kernels.hpp"
#include "core/law_parts.hpp"
#include "core/limits.hpp"
#include "core/math.hpp"
#include "core/parameter_table.hpp"
#include "core/plant_expression.hpp"
#include "core/sim_parts.hpp"

namespace smctune {

namespace lanes {
Host::~Host() = default;
}  // namespace lanes

namespace {

using batch_detail::ChooseKernel;
using batch_detail::ExprLanes;
using batch_detail::Kernel;
using batch_detail::Pendulum;
using batch_detail::SetDisturbanceExpression;
using batch_detail::SetExpression;
using batch_detail::SetLane;

using lanes::kMaxLanes;

/// The scalar simulator checks the true plant's region (not the fall angle) unless both plants
/// are the built-in pendulum (Simulate's devirtualised path).
bool ChecksRegion(const Scenario& sc) {
  return !(Pendulum(sc.plant) && Pendulum(sc.DesignModelSpec()));
}

// One run's scalar parts: what Runner (core/simulator.cpp) keeps per run besides the ODE state.
struct Lane {
  Lane(const LaneRun& r, const SimOptions& opt)
      : run(&r),
        noise(r.scenario.noise_seed),
        sensor(r.scenario.sensor),
        actuator(r.scenario.actuator, r.scenario.sample_time),
        clock(r.scenario.disturbance, r.scenario.sample_time, opt.integrator),
        sensed(r.scenario.sensor.Active()),
        actuated(r.scenario.actuator.delay > 0 || std::isfinite(r.scenario.actuator.rate_limit)) {
    if (ChecksRegion(r.scenario)) region = r.scenario.MakePlant();
  }
  const LaneRun* run;
  NoiseSource noise;
  Sensor sensor;
  Actuator actuator;
  sim::DisturbanceClock clock;
  bool sensed;
  bool actuated;  // delay line or rate limit (Actuator::Apply is the identity otherwise)
  std::shared_ptr<const Plant> region;  ///< checked every period (ChecksRegion), else null
  SimResult res;
};

// The host side of one group: reference, noise, sensor, actuator, disturbance clock, samples,
// checks and outcomes, per lane and in the scalar simulator's order (Runner::Run).
class GroupHost final : public lanes::Host {
 public:
  GroupHost(std::vector<Lane>& lanes, const SimOptions& opt, int width, bool clock_in_kernel,
            LaneSampleSink* sink, std::size_t first)
      : lanes_(lanes),
        opt_(opt),
        width_(width),
        clock_in_kernel_(clock_in_kernel),
        sink_(sink),
        first_(first) {
    plain_in_ = clock_in_kernel;
    for (const Lane& ln : lanes)
      shared_ref_ =
          shared_ref_ && ln.run->scenario.reference == lanes.front().run->scenario.reference;
    for (const Lane& ln : lanes) {
      plain_in_ = plain_in_ && !ln.sensed && !(ln.run->scenario.noise_eta > 0.0);
      any_actuated_ = any_actuated_ || ln.actuated;
      any_region_ = any_region_ || ln.region;
    }
  }

  void Instant(long, double t, double t_next, const double* x1, const double* x2,
               lanes::InstantIn* in) override;
  void AfterControl(long k, double t, const lanes::InstantOut& out, double* u_plant,
                    bool* alive) override;
  void TimeParts(double t, double* out) override {
    for (int i = 0; i < width_; ++i) out[i] = Live(i) ? lanes_[i].clock.TimePart(t) : 0.0;
  }
  void AfterAdvance(long k, double t, double t_next, const double* x1, const double* x2,
                    const bool* nonfinite, bool any_check, bool* alive) override;
  void SetAlive(const bool* alive) { alive_ = alive; }
  /// Control steps, integrator statistics and t_end of the lanes that ran to the end.
  void Finish();

 private:
  bool Live(int i) const { return i < static_cast<int>(lanes_.size()) && alive_[i]; }
  bool CheckInstant(Lane& ln, double t, const lanes::InstantOut& out, int i) const;
  // What every live lane shares: periods advanced, the smallest and largest RK4 step so far,
  // the last period's end. A lane takes them when it stops or at the end (Snapshot).
  void Snapshot(Lane& ln, long control_steps) const {
    ln.res.control_steps = control_steps;
    IntegratorStats& st = ln.res.integrator;
    st.accepted = advanced_ * opt_.integrator.substeps;
    st.rhs_evals = 4 * st.accepted;
    st.h_smallest = h_smallest_;
    st.h_largest = h_largest_;
  }
  void Emit(long k, double t, const lanes::InstantOut& out, const double* u_plant);

  std::vector<Lane>& lanes_;
  const SimOptions& opt_;
  int width_;
  bool clock_in_kernel_;
  LaneSampleSink* sink_;
  std::size_t first_;
  const bool* alive_ = nullptr;
  const lanes::InstantIn* in_ = nullptr;  ///< this instant's, from Instant to AfterControl
  /// Every lane without sensor and reference noise, and the clock in the kernel: Instant is
  /// copies, one loop over the lanes.
  bool plain_in_ = true;
  bool any_actuated_ = false;  ///< some lane has a delay line or a rate limit
  bool any_region_ = false;    ///< some lane checks its plant's region every period
  bool shared_ref_ = true;     ///< every lane tracks the same reference: one Eval an instant
  alignas(64) double r_[kMaxLanes] = {};  ///< each lane's clean reference at this instant
  long advanced_ = 0, control_steps_ = 0;
  double h_smallest_ = std::numeric_limits<double>::infinity(), h_largest_ = 0.0;
  double t_end_ = 0.0;
};

void GroupHost::Instant(long k, double t, double t_next, const double* x1, const double* x2,
                        lanes::InstantIn* in) {
  in_ = in;
  RefSample ref = lanes_.front().run->scenario.reference.Eval(t);
  for (int i = 0; i < width_; ++i) {
    if (!shared_ref_ && i > 0 && Live(i)) ref = lanes_[i].run->scenario.reference.Eval(t);
    r_[i] = ref.r;  // a dead or padding lane repeats a live one's values (never read)
    in->r_dot[i] = ref.r_dot;
    in->r_ddot[i] = ref.r_ddot;
    in->x1m[i] = x1[i];
    in->x2m[i] = x2[i];
  }
  if (plain_in_) {  // the branches below, resolved for every lane at once
    for (int i = 0; i < width_; ++i) in->v[i] = Live(i) ? r_[i] + 0.0 : 0.0;  // -0 becomes +0
    return;
  }
  for (int i = 0; i < width_; ++i) {
    in->v[i] = 0.0;
    if (!Live(i)) continue;
    Lane& ln = lanes_[i];
    const Scenario& sc = ln.run->scenario;
    if (!clock_in_kernel_) ln.clock.BeginPeriod(t, t_next);
    in->v[i] = r_[i] + (sc.noise_eta > 0.0 ? sc.noise_eta * ln.noise.Next() : 0.0);
    if (ln.sensed) {
      const Measurement xm = ln.sensor.Measure(k, x1[i], x2[i]);
      in->x1m[i] = xm.x1;
      in->x2m[i] = xm.x2;
    }
  }
}

// One instant of the group's samples (Runner::Run's Sample per lane) to the sink.
void GroupHost::Emit(long k, double t, const lanes::InstantOut& out, const double* u_plant) {
  // Runner::DisturbanceAt, with the kernel's sine of the true x1 (the law's, as Disturbance's).
  alignas(64) double d[kMaxLanes] = {};
  for (int i = 0; i < width_; ++i) {
    if (!Live(i)) continue;
    const Disturbance& dist = lanes_[i].run->scenario.disturbance;
    d[i] = dist.StatePartFromSin(out.sin_x1[i]) +
           (clock_in_kernel_ ? out.d_time[i] : lanes_[i].clock.TimePart(t));
    if (dist.program) d[i] += dist.ExpressionPart(t, out.x1[i], out.x2[i]);
  }
  LaneSamples s;
  s.first = first_;
  s.width = width_;
  s.count = static_cast<int>(lanes_.size());
  s.live = alive_;
  s.k = k;
  s.t = t;
  s.r = r_;
  s.r_dot = in_->r_dot;
  s.x1 = out.x1, s.x2 = out.x2, s.x1_meas = in_->x1m, s.x2_meas = in_->x2m, s.v = in_->v;
  s.xd = out.xd, s.xd_dot = out.xd_dot, s.xd_ddot = out.xd_ddot, s.e1 = out.e1, s.e2 = out.e2;
  s.u = u_plant, s.u_cmd = out.u, s.s = out.s, s.d = d, s.d_hat = out.d_hat;
  s.f_hat = out.f_hat, s.b_hat = out.b_hat, s.b_floor_active = out.floor;
  s.saturated = out.saturated;
  sink_->OnSamples(s);
}

bool GroupHost::CheckInstant(Lane& ln, double t, const lanes::InstantOut& out, int i) const {
  return sim::CheckInstant(out.floor[i], out.saturated[i], out.u[i], ln.run->controller.rbf.b_floor,
                           ln.run->scenario.actuator.u_limit, opt_, t, &ln.res);
}

void GroupHost::AfterControl(long k, double t, const lanes::InstantOut& out, double* u_plant,
                             bool* alive) {
  control_steps_ = k + 1;
  for (int i = 0; i < width_; ++i) u_plant[i] = Live(i) ? out.u[i] : 0.0;
  if (any_actuated_)
    for (int i = 0; i < width_; ++i)
      if (Live(i) && lanes_[i].actuated) u_plant[i] = lanes_[i].actuator.Apply(out.u[i]);
  // Every live lane's sample before any check, as Runner emits the instant it then checks (the
  // lanes are independent, so the order across lanes is not observable).
  if (sink_) Emit(k, t, out, u_plant);
  for (int i = 0; i < width_; ++i) {
    if (!Live(i)) continue;
    Lane& ln = lanes_[i];
    if (out.check[i] && !CheckInstant(ln, t, out, i)) {
      Snapshot(ln, k + 1);
      alive[i] = false;
    }
  }
}

// Integrator statistics of the period and Runner::Advance's checks.
void GroupHost::AfterAdvance(long k, double t, double t_next, const double* x1, const double* x2,
                             const bool* nonfinite, bool any_check, bool* alive) {
  const double h = (t_next - t) / opt_.integrator.substeps;  // as Integrator::Advance
  ++advanced_;
  h_smallest_ = std::min(h_smallest_, h);
  h_largest_ = std::max(h_largest_, h);
  t_end_ = t_next;
  if (!any_check && !any_region_) return;
  for (int i = 0; i < width_; ++i) {
    if (!Live(i)) continue;
    Lane& ln = lanes_[i];
    if (sim::CheckPeriodEnd(!nonfinite[i], x1[i], x2[i], ln.region.get(), opt_, t_next, &ln.res))
      continue;
    Snapshot(ln, k + 1);
    alive[i] = false;
  }
}

void GroupHost::Finish() {
  for (int i = 0; i < static_cast<int>(lanes_.size()); ++i)
    if (alive_[i]) {
      Snapshot(lanes_[i], control_steps_);
      lanes_[i].res.t_end = t_end_;
    }
}

// One group of at most width runs through the kernel.
void RunGroup(const Kernel& kern, std::span<const LaneRun> runs, const SimOptions& opt,
              LaneSampleSink* sink, std::size_t first_run, std::span<SimResult> out) {
  const LaneRun& first = runs.front();
  const ControllerConfig& c = first.controller;
  lanes::GroupSetup s;
  s.lanes = kern.width;
  s.structure = law::StructureOf(c);
  s.steps = first.scenario.Steps();
  s.ts = first.scenario.sample_time;
  s.substeps = opt.integrator.substeps;
  s.max_input = opt.max_input;
  s.fall_angle = opt.fall_angle;
  s.max_rate = opt.max_rate;
  s.clock_in_kernel = s.substeps == 1;  // RK4 (LaneStructureError), as DisturbanceClock rotates
  const std::size_t m = static_cast<std::size_t>(s.structure.nodes);
  std::vector<double> nodes(3 * m * kMaxLanes, 0.0);
  std::vector<Lane> lanes;
  lanes.reserve(runs.size());
  for (int i = 0; i < kMaxLanes; ++i) {
    const std::size_t src = i < static_cast<int>(runs.size()) ? i : 0;  // padding: lane 0
    SetLane(s, i, runs[src], nodes);
    if (src == static_cast<std::size_t>(i)) lanes.emplace_back(runs[i], opt);
  }
  for (int i = 0; i < static_cast<int>(runs.size()); ++i) s.any_sensed |= s.sensed[i];
  ExprLanes plant_expr, design_expr;
  SetExpression(runs, false, &plant_expr, &s.plant_expr);
  SetExpression(runs, true, &design_expr, &s.design_expr);
  std::vector<double> dist_consts;
  SetDisturbanceExpression(runs, &dist_consts, &s.dist_expr);
  s.cx1 = nodes.data();
  s.cx2 = nodes.data() + m * kMaxLanes;
  s.rbf_width = nodes.data() + 2 * m * kMaxLanes;
  bool alive[kMaxLanes] = {};
  for (std::size_t i = 0; i < runs.size(); ++i) alive[i] = true;
  GroupHost host(lanes, opt, kern.width, s.clock_in_kernel, sink, first_run);
  host.SetAlive(alive);
  kern.fn(s, host, alive);
  host.Finish();
  for (std::size_t i = 0; i < runs.size(); ++i) out[i] = std::move(lanes[i].res);
}

// The per-run sinks as one LaneSampleSink: lane i's Sample to sinks[first + i].
class PerRunSinks final : public LaneSampleSink {
 public:
  explicit PerRunSinks(std::span<SampleSink* const> sinks) : sinks_(sinks) {}
  void OnSamples(const LaneSamples& s) override {
    for (int i = 0; i < s.count; ++i)
      if (SampleSink* k = sinks_[s.first + i]; k && s.live[i]) k->OnSample(s.At(i));
  }

 private:
  std::span<SampleSink* const> sinks_;
};

}  // namespace

static_assert(kMaxLaneWidth == lanes::kMaxLanes, "LaneSamples arrays are the kernel's");

Sample LaneSamples::At(int i) const {
  Sample o;
  o.k = k;
  o.t = t;
  o.x1 = x1[i], o.x2 = x2[i], o.x1_meas = x1_meas[i], o.x2_meas = x2_meas[i];
  o.r = r[i], o.r_dot = r_dot[i], o.v = v[i];
  o.xd = xd[i], o.xd_dot = xd_dot[i], o.xd_ddot = xd_ddot[i], o.e1 = e1[i], o.e2 = e2[i];
  o.u = u[i], o.u_cmd = u_cmd[i], o.s = s[i];
  o.d = d[i], o.d_hat = d_hat[i], o.f_hat = f_hat[i], o.b_hat = b_hat[i];
  o.b_floor_active = b_floor_active[i];
  o.saturated = saturated[i];
  return o;
}

std::vector<SimResult> SimulateLanes(std::span<const LaneRun> runs, const SimOptions& options,
                                     std::span<SampleSink* const> sinks, const std::string& isa) {
  if (!sinks.empty() && sinks.size() != runs.size())
    throw InputError("sinks: " + std::to_string(sinks.size()) + " sinks for " +
                     std::to_string(runs.size()) + " runs; give none or one per run");
  PerRunSinks per_run(sinks);
  return SimulateLanes(runs, options, sinks.empty() ? nullptr : &per_run, isa);
}

std::vector<SimResult> SimulateLanes(std::span<const LaneRun> runs, const SimOptions& options,
                                     LaneSampleSink* sink, const std::string& isa) {
  std::string err;
  if (!options.IsValid(&err)) throw InputError(err);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const LaneRun& r = runs[i];
    if (!r.controller.IsValid(&err) || !r.scenario.IsValid(&err) ||
        !CheckRunSize(r.scenario.duration, r.scenario.sample_time, options.integrator, false,
                      &err) ||
        !(err = LaneStructureError(runs[0], r, options)).empty())
      throw InputError("runs[" + std::to_string(i) + "]: " + err);
  }
  const Kernel& kern = ChooseKernel(isa);
  std::vector<SimResult> out(runs.size());
  const std::size_t w = static_cast<std::size_t>(kern.width);
  for (std::size_t at = 0; at < runs.size(); at += w) {
    const std::size_t n = std::min(w, runs.size() - at);
    RunGroup(kern, runs.subspan(at, n), options, sink, at,
             std::span<SimResult>(out).subspan(at, n));
  }
  return out;
}

}  // namespace smctune
