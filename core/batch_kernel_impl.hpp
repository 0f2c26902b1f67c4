// The lane-batched simulator's SIMD kernel (core/batch_simulator.hpp), included once per
// instruction set by core/batch_kernel_<isa>.cpp with SMCTUNE_LANE_NS (namespace) and
// SMCTUNE_LANE_ARCH (xsimd architecture) defined. No include guard: one inclusion per TU.
//
// Every lane computes the scalar simulator's operations in the same order (core/simulator.cpp,
// core/sim_parts.hpp, core/plant.hpp, core/surface.cpp, core/reaching_law.cpp, core/rbf.cpp,
// core/observer.hpp, core/differentiator.cpp) with the law's math (core/law_math.hpp). The
// TUs are compiled with -ffp-contract=off so no multiply-add is fused. Where the scalar code
// branches, both sides are computed and selected lane-wise. tests/test_core_batch_simulator.cpp
// checks bit-identity on every kernel, so a change to one of those formulas that is not made
// here too fails that test.

#include <xsimd/xsimd.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/batch_kernel.hpp"

#include "core/batch_kernel_math.hpp"

namespace smctune::lanes::SMCTUNE_LANE_NS {
namespace {

// The run-constant inputs of the law, per lane (core/law_parts.hpp): gains by table row, the
// constants derived from them, the RBF nodes, the plant, the design model and the disturbance.
struct Params {
  PlantLaw plant, design;
  ExprLaw dist_expr;  // the disturbance's expression part (core/disturbance.hpp)
  B dist_gain, dist_offset, amp, omega, rot_c, rot_s, u_limit;
  B g[kNumGains];
  law::Derived<B> derived;
  std::vector<B> cx1, cx2, inv_two_w2;  // RBF node j: centre and 1 / (2 g_j^2)
  M sensed;

  explicit Params(const GroupSetup& s) {
    plant = PlantLaw({Load(s.g), Load(s.mp), Load(s.l), Load(s.inv_m)}, s.plant_expr);
    design = PlantLaw({Load(s.dg), Load(s.dmp), Load(s.dl), Load(s.dinv_m)}, s.design_expr);
    dist_expr = ExprLaw(s.dist_expr);
    dist_gain = Load(s.dist_gain);
    dist_offset = Load(s.dist_offset);
    amp = Load(s.amp), omega = Load(s.omega), rot_c = Load(s.rot_c), rot_s = Load(s.rot_s);
    u_limit = Load(s.u_limit);
    for (std::size_t row = 0; row < kNumGains; ++row) g[row] = Load(s.gains[row]);
    derived = law::Derive(static_cast<const B*>(g));
    for (int j = 0; j < s.structure.nodes; ++j) {
      cx1.push_back(Load(s.cx1 + j * kMaxLanes));
      cx2.push_back(Load(s.cx2 + j * kMaxLanes));
      inv_two_w2.push_back(law::RbfInvTwoWidth2(Load(s.rbf_width + j * kMaxLanes)));
    }
    sensed = LoadMask(s.sensed);
  }
};

class Group {
 public:
  Group(const GroupSetup& s, Host& host)
      : s_(s), st_(s.structure), host_(host), p_(s), nodes_(s.structure.nodes) {
    const std::size_t m = static_cast<std::size_t>(nodes_);
    const bool rbf = st_.model == ModelKind::kRbf;
    w_at_ = 2;
    v_at_ = 2 + m;
    obs_at_ = 2 + (rbf ? 2 * m : 0);
    filt_at_ = obs_at_ + (st_.observer ? 2 : 0);
    n_ = filt_at_ + (st_.filter == ReferenceFilter::kAtd ? 5 : 0);
    y_.assign(n_, B(0.0));
    y_[0] = Load(s.x0_1);
    y_[1] = Load(s.x0_2);
    for (std::size_t j = 0; j < (rbf ? m : 0); ++j) {
      y_[w_at_ + j] = p_.g[GainIndex("w0")];
      y_[v_at_ + j] = p_.g[GainIndex("v0")];
    }
    if (st_.observer) y_[obs_at_] = y_[1];  // x2_hat(0) = x2(0), d_hat(0) = 0
    y_init_ = y_;
    for (auto* v : {&k1_, &k2_, &k3_, &k4_, &yt_}) v->assign(n_, B(0.0));
    h_.assign(m, B(0.0));
    stack_.assign(static_cast<std::size_t>(
                      std::max({2, s.plant_expr.depth, s.design_expr.depth, s.dist_expr.depth})),
                  B(0.0));
  }

  void Run(bool* alive) {
    for (long k = 0; k < s_.steps; ++k) {
      const double t = static_cast<double>(k) * s_.ts;
      const double t_next = static_cast<double>(k + 1) * s_.ts;
      alignas(64) double x1[kW], x2[kW];
      Store(y_[0], x1);
      Store(y_[1], x2);
      InstantIn in;  // trivial: the host writes every field
      host_.Instant(k, t, t_next, x1, x2, &in);
      InstantOut out;  // trivial: Control writes every lane's fields
      if (s_.clock_in_kernel) BeginPeriod(t, t_next);
      Store(dk_[0], out.d_time);
      Control(k, in, &out);
      alignas(64) double u_plant[kMaxLanes] = {};
      host_.AfterControl(k, t, out, u_plant, alive);
      if (!AnyAlive(alive)) return;
      const M live = Mask(alive);
      const B zero(0.0);
      u_ = Select(live, Load(out.u), zero);
      u_plant_ = Select(live, Load(u_plant), zero);
      v_ = Select(live, Load(in.v), zero);
      err1_ = Select(live, Load(in.x1m) - y_[0], zero);
      err2_ = Select(live, Load(in.x2m) - y_[1], zero);
      gs_ = Select(live, Load(out.g) * Load(out.s), zero);
      Advance(t, t_next);
      M bad = !IsFinite(y_[0]);
      for (std::size_t i = 1; i < n_; ++i) bad = bad || !IsFinite(y_[i]);
      bool nonfinite[kMaxLanes] = {};
      const M check = bad || Abs(y_[0]) >= s_.fall_angle || Abs(y_[1]) > s_.max_rate;
      const bool any_check = Any(check);
      if (any_check) StoreMask(bad, nonfinite);
      Store(y_[0], x1);
      Store(y_[1], x2);
      host_.AfterAdvance(k, t, t_next, x1, x2, nonfinite, any_check, alive);
      if (!AnyAlive(alive)) return;
    }
  }

 private:
  static bool AnyAlive(const bool* alive) {
    for (int i = 0; i < kW; ++i)
      if (alive[i]) return true;
    return false;
  }
  // Stopped lanes go back to their initial state, so that they compute on benign values.
  M Mask(const bool* alive) {
    bool all_alive = true;  // the usual case, without building the mask from the bools
    for (int i = 0; i < kW; ++i) all_alive = all_alive && alive[i];
    if (all_alive) return M(true);
    const M live = LoadMask(alive);
    for (std::size_t i = 0; i < n_; ++i) y_[i] = Select(live, y_[i], y_init_[i]);
    v1_ = Select(live, v1_, B(0.0));
    v2_ = Select(live, v2_, B(0.0));
    return live;
  }

  void Basis(const B& x1, const B& x2) {
    law::RbfBasis(nodes_, p_.cx1.data(), p_.cx2.data(), p_.inv_two_w2.data(), x1, x2, h_.data());
  }
  void Control(long k, const InstantIn& in, InstantOut* out);
  void BeginPeriod(double t0, double t1);
  B TimePart(double t, int stage);
  void Rhs(double t, const B& time_part, const B* y, B* dy, bool at_instant_state);
  // Out of line: the program's interpreter inlined into Rhs slows every run without one (3%).
  [[gnu::noinline]] B DisturbanceExpression(const B& x1, const B& x2, const B& t, const B& s,
                                            const B& c) {
    p_.dist_expr.Run(x1, x2, t, s, c, stack_.data());
    return stack_[0];
  }
  void Advance(double t0, double t1);

  const GroupSetup& s_;
  const law::Structure& st_;
  Host& host_;
  Params p_;
  int nodes_;
  std::size_t w_at_ = 0, v_at_ = 0, obs_at_ = 0, filt_at_ = 0, n_ = 0;
  std::vector<B> y_, y_init_, k1_, k2_, k3_, k4_, yt_, h_;
  std::vector<B> stack_;                // an expression plant's program stack
  B v1_ = B(0.0), v2_ = B(0.0);         // fd filter: v_{k-1}, v_{k-2}
  B dk_[3] = {B(0.0), B(0.0), B(0.0)};  // time part at t_k, the midpoint and t_k+1
  B sin0_ = B(0.0), cos0_ = B(1.0);     // sin/cos of y_[0] at the instant
  B u_ = B(0.0), u_plant_ = B(0.0), v_ = B(0.0), gs_ = B(0.0);  // held over the period
  B err1_ = B(0.0), err2_ = B(0.0);                             // sensor error of the instant, held
};

// Runner::Control (core/simulator.cpp): the reference filter's triple, the model's estimate,
// the law (law::Control) and the known saturation.
void Group::Control(long k, const InstantIn& in, InstantOut* out) {
  const B v = Load(in.v);
  B xd = v, xd_dot(0.0), xd_ddot(0.0);
  switch (st_.filter) {
    case ReferenceFilter::kNone:
      xd_dot = Load(in.r_dot);
      xd_ddot = Load(in.r_ddot);
      break;
    case ReferenceFilter::kFd:
      law::FdDerivatives(k, v, v1_, v2_, s_.ts, &xd_dot, &xd_ddot);
      v2_ = v1_;
      v1_ = v;
      break;
    case ReferenceFilter::kAtd:
      xd = y_[filt_at_ + 1];
      xd_dot = y_[filt_at_ + 2];
      xd_ddot = y_[filt_at_ + 3];
      break;
  }
  const B x1 = Load(in.x1m), x2 = Load(in.x2m);
  B sn, cs;
  law::SinCosSmall(y_[0], &sn, &cs);
  sin0_ = sn;  // RK4's first stage starts from this state (Rhs reuses it)
  cos0_ = cs;
  Store(sn, out->sin_x1);
  law::ControlIn<B> ci{x1 - xd, x2 - xd_dot, xd_ddot, B(0.0), B(0.0), B(0.0)};
  M floor(false);
  switch (st_.model) {
    case ModelKind::kRbf:
      Basis(x1, x2);
      law::RbfEstimate(nodes_, p_.g, y_.data() + w_at_, y_.data() + v_at_, h_.data(), &ci.f_hat,
                       &ci.b_hat, &floor);
      break;
    case ModelKind::kExact:
      if (s_.any_sensed) law::SinCosSmall(x1, &sn, &cs);
      p_.design.Eval(x1, x2, B(static_cast<double>(k) * s_.ts), sn, cs, stack_.data(), &ci.f_hat,
                     &ci.b_hat);
      break;
  }
  if (st_.observer) ci.d_hat = y_[obs_at_ + 1];
  const law::ControlOut<B> co = law::Control(st_, p_.g, ci);
  M sat;
  const B u = law::Saturate(co.u, p_.u_limit, &sat);
  Store(y_[0], out->x1);
  Store(y_[1], out->x2);
  Store(xd, out->xd);
  Store(xd_dot, out->xd_dot);
  Store(xd_ddot, out->xd_ddot);
  Store(ci.e1, out->e1);
  Store(ci.e2, out->e2);
  Store(u, out->u);
  Store(co.s, out->s);
  Store(co.g, out->g);
  Store(ci.d_hat, out->d_hat);
  Store(ci.f_hat, out->f_hat);
  Store(ci.b_hat, out->b_hat);
  StoreMask(floor, out->floor);
  StoreMask(sat, out->saturated);
  StoreMask(floor || sat || !IsFinite(u) || Abs(u) > s_.max_input, out->check);
}

// DisturbanceClock::BeginPeriod (core/sim_parts.hpp); a lane with amplitude 0 has time part +0.
void Group::BeginPeriod(double t0, double t1) {
  (void)t1;
  B s0, c0;
  law::SinCosAny(p_.omega * t0, &s0, &c0);
  const B sm = s0 * p_.rot_c + c0 * p_.rot_s, cm = c0 * p_.rot_c - s0 * p_.rot_s;
  const M on = p_.amp != 0.0;
  const B zero(0.0);
  dk_[0] = Select(on, p_.amp * s0, zero);
  dk_[1] = Select(on, p_.amp * sm, zero);
  dk_[2] = Select(on, p_.amp * (sm * p_.rot_c + cm * p_.rot_s), zero);
}

// The time part at an RK4 stage (0: t_k, 1 and 2: the midpoint, 3: t_k+1).
B Group::TimePart(double t, int stage) {
  if (s_.clock_in_kernel) return dk_[stage == 0 ? 0 : stage == 3 ? 2 : 1];
  alignas(64) double tp[kMaxLanes];
  host_.TimeParts(t, tp);
  return Load(tp);
}

// ClosedLoop::operator() (core/simulator.cpp): the plant, then each part's law::*Derivative.
void Group::Rhs(double t, const B& time_part, const B* y, B* dy, bool at_instant_state) {
  const B x1 = y[0], x2 = y[1];
  B sn = sin0_, cs = cos0_, f, b;
  if (!at_instant_state) law::SinCosSmall(x1, &sn, &cs);
  const B tb(t);
  p_.plant.Eval(x1, x2, tb, sn, cs, stack_.data(), &f, &b);
  const B d_state = p_.dist_gain * sn + p_.dist_offset;
  dy[0] = x2;
  dy[1] = f + b * u_plant_ + d_state + time_part;
  if (p_.dist_expr.code) dy[1] = dy[1] + DisturbanceExpression(x1, x2, tb, sn, cs);
  B x1s = x1, x2s = x2;
  if (s_.any_sensed) {
    x1s = Select(p_.sensed, x1 + err1_, x1);
    x2s = Select(p_.sensed, x2 + err2_, x2);
  }
  if (st_.model == ModelKind::kRbf) {
    // At the instant's own state without a sensor, the adaptation law's basis is the one Control
    // just computed from the same (x1, x2): h_ is reused (the same values, 1 of 5 bases a step).
    if (!(at_instant_state && !s_.any_sensed)) Basis(x1s, x2s);
    law::RbfAdapt(nodes_, p_.g, gs_, u_, h_.data(), dy + w_at_, dy + v_at_);
  }
  if (st_.observer) {
    B mf, mb;
    if (st_.model == ModelKind::kRbf && st_.observer_model == ObserverModel::kEstimated) {
      law::RbfStageEstimate(nodes_, p_.g, y + w_at_, y + v_at_, h_.data(), &mf, &mb);
    } else {
      B sd = sn, cd = cs;
      if (s_.any_sensed) law::SinCosSmall(x1s, &sd, &cd);
      p_.design.Eval(x1s, x2s, tb, sd, cd, stack_.data(), &mf, &mb);
    }
    const std::size_t o = obs_at_;
    law::ObserverDerivative(p_.g, p_.derived, y[o], y[o + 1], x2s, mf, mb, u_, &dy[o], &dy[o + 1]);
  }
  if (st_.filter == ReferenceFilter::kAtd)
    law::AtdDerivative(p_.g, p_.derived, y + filt_at_, v_, dy + filt_at_);
}

// Integrator::Advance (core/integrator.hpp): law::Rk4Step per substep.
void Group::Advance(double t0, double t1) {
  const double h = (t1 - t0) / s_.substeps;
  for (int i = 0; i < s_.substeps; ++i) {
    const double t = t0 + i * h;
    const double t_end = i + 1 == s_.substeps ? t1 : t0 + (i + 1) * h;
    law::Rk4Step(
        [&](int stage, const B* y, B* dy) {
          const double ts = stage == 0 ? t : stage == 3 ? t_end : t + 0.5 * h;
          Rhs(ts, TimePart(ts, stage), y, dy, stage == 0 && i == 0);
        },
        n_, h, y_.data(), k1_.data(), k2_.data(), k3_.data(), k4_.data(), yt_.data());
  }
}

}  // namespace

void RunGroup(const GroupSetup& setup, Host& host, bool* alive) {
  Group g(setup, host);
  g.Run(alive);
}

void MathValues(int fn, const double* x, double* out, long n) {
  for (long i = 0; i + kW <= n; i += kW) {
    const B v = Load(x + i);
    B r, s, c;
    switch (fn) {  // smctune::LaneMathFn's order
      case 0:
        r = law::Exp(v);
        break;
      case 1:
        r = law::Log(v);
        break;
      case 2:
        r = law::Tanh(v);
        break;
      case 3:
      case 4:
        law::SinCosSmall(v, &s, &c);
        r = fn == 3 ? s : c;
        break;
      default:
        law::SinCosAny(v, &s, &c);
        r = fn == 5 ? s : c;
        break;
    }
    Store(r, out + i);
  }
}

}  // namespace smctune::lanes::SMCTUNE_LANE_NS
