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

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/batch_kernel.hpp"

#include "core/batch_kernel_math.hpp"

namespace smctune::lanes::SMCTUNE_LANE_NS {
namespace {

struct Params {
  Pendulum plant, design;
  B dist_gain, dist_offset, amp, omega, rot_c, rot_s;
  B alpha1, alpha2, gamma, qp, beta, w, rho, k3, k4, c2, c3, k, u_limit;
  std::vector<B> cx1, cx2, width;     // RBF node j: centre and width
  std::vector<B> two_w2, inv_two_w2;  // 2 g_j^2 (as rbf.cpp computes it) and its reciprocal
  B w0, v0, r1, r2, b_floor;
  B oR, oa1, oa2, ob1, ob2;
  B dR, da0, da1, da2, da3, db;
  B hb, dir, dr2, inv_oR;
  M sensed;

  explicit Params(const GroupSetup& s) {
    plant = {Load(s.g), Load(s.mp), Load(s.l), Load(s.inv_m)};
    design = {Load(s.dg), Load(s.dmp), Load(s.dl), Load(s.dinv_m)};
    dist_gain = Load(s.dist_gain);
    dist_offset = Load(s.dist_offset);
    amp = Load(s.amp), omega = Load(s.omega), rot_c = Load(s.rot_c), rot_s = Load(s.rot_s);
    alpha1 = Load(s.alpha1), alpha2 = Load(s.alpha2), gamma = Load(s.gamma), qp = Load(s.qp);
    beta = Load(s.beta), w = Load(s.w), rho = Load(s.rho), k3 = Load(s.k3), k4 = Load(s.k4);
    c2 = Load(s.c2), c3 = Load(s.c3), k = Load(s.k), u_limit = Load(s.u_limit);
    for (int j = 0; j < s.nodes; ++j) {
      cx1.push_back(Load(s.cx1 + j * kMaxLanes));
      cx2.push_back(Load(s.cx2 + j * kMaxLanes));
      width.push_back(Load(s.width_ + j * kMaxLanes));
      two_w2.push_back(2.0 * width.back() * width.back());
      inv_two_w2.push_back(1.0 / two_w2.back());
    }
    w0 = Load(s.w0), v0 = Load(s.v0), r1 = Load(s.r1), r2 = Load(s.r2), b_floor = Load(s.b_floor);
    oR = Load(s.oR), oa1 = Load(s.oa1), oa2 = Load(s.oa2), ob1 = Load(s.ob1), ob2 = Load(s.ob2);
    dR = Load(s.dR), da0 = Load(s.da0), da1 = Load(s.da1), da2 = Load(s.da2), da3 = Load(s.da3);
    db = Load(s.db);
    // Loop invariants of the differentiator and the observer, the same roundings as computed
    // at every stage (DifferentiatorDerivative: hb, 1/R, R^2).
    hb = 0.5 * db, dir = 1.0 / dR, dr2 = dR * dR, inv_oR = 1.0 / oR;
    sensed = LoadMask(s.sensed);
  }
};

class Group {
 public:
  Group(const GroupSetup& s, Host& host)
      : s_(s), host_(host), p_(s), nodes_(static_cast<std::size_t>(s.nodes)) {
    w_at_ = 2;
    v_at_ = 2 + nodes_;
    obs_at_ = 2 + (s.rbf ? 2 * nodes_ : 0);
    filt_at_ = obs_at_ + (s.observer ? 2 : 0);
    n_ = filt_at_ + (s.filter == ReferenceFilter::kAtd ? 5 : 0);
    y_.assign(n_, B(0.0));
    y_[0] = Load(s.x0_1);
    y_[1] = Load(s.x0_2);
    for (std::size_t j = 0; j < (s.rbf ? nodes_ : 0); ++j) {
      y_[w_at_ + j] = p_.w0;
      y_[v_at_ + j] = p_.v0;
    }
    if (s.observer) y_[obs_at_] = y_[1];  // x2_hat(0) = x2(0), d_hat(0) = 0
    y_init_ = y_;
    for (auto* v : {&k1_, &k2_, &k3_, &k4_, &yt_}) v->assign(n_, B(0.0));
    h_.assign(nodes_, B(0.0));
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

  void RbfBasis(const B& x1, const B& x2) {
    for (std::size_t j = 0; j < nodes_; ++j) {
      const B d1 = x1 - p_.cx1[j];
      const B d2 = x2 - p_.cx2[j];
      h_[j] = law::Exp(-(d1 * d1 + d2 * d2) * p_.inv_two_w2[j]);
    }
  }
  B Dot(const B* y, std::size_t at) const {
    B s(0.0);
    for (std::size_t j = 0; j < nodes_; ++j) s += y[at + j] * h_[j];
    return s;
  }

  void Control(long k, const InstantIn& in, InstantOut* out);
  void Surface(const B& e1, const B& e2, B* s, B* g, B* n) const;
  B Reaching(const B& s) const;
  void BeginPeriod(double t0, double t1);
  B TimePart(double t, int stage);
  void Rhs(const B& time_part, const B* y, B* dy, bool at_instant_state = false);
  void Advance(double t0, double t1);

  const GroupSetup& s_;
  Host& host_;
  Params p_;
  std::size_t nodes_, w_at_ = 0, v_at_ = 0, obs_at_ = 0, filt_at_ = 0, n_ = 0;
  std::vector<B> y_, y_init_, k1_, k2_, k3_, k4_, yt_, h_;
  B v1_ = B(0.0), v2_ = B(0.0);  // fd filter: v_{k-1}, v_{k-2}
  B dk_[3] = {B(0.0), B(0.0), B(0.0)};
  B sin0_ = B(0.0),
    cos0_ = B(1.0);  // sin/cos of y_[0] at the instant  // time part at t_k, the midpoint and t_k+1
  B u_ = B(0.0), u_plant_ = B(0.0), v_ = B(0.0), gs_ = B(0.0), err1_ = B(0.0),
    err2_ = B(0.0);  // held over the period
};

// EvalSurface (core/surface.cpp) with N.
void Group::Surface(const B& e1, const B& e2, B* s, B* g, B* n) const {
  const B a2 = Abs(e2);
  const M pos2 = a2 > 0.0;
  const B l2 = law::Log(Select(pos2, a2, B(1.0)));
  const B pq = law::Exp(p_.qp * l2);
  const B pow_qp = Select(pos2, pq, B(0.0));
  const B pow_qp_m1 = Select(pos2, pq / a2, B(0.0));
  const B pow_2mqp = Select(pos2, a2 * a2 / pq, B(0.0));
  const B sg2 = law::Sgn(e2);
  if (s_.surface == SurfaceKind::kNtsm) {
    const B ib = 1.0 / p_.beta;
    *s = e1 + ib * sg2 * pow_qp;
    *g = ib * p_.qp * pow_qp_m1;
    *n = p_.beta / p_.qp * sg2 * pow_2mqp;
    return;
  }
  const B a1 = Abs(e1);
  const M pos1 = a1 > 0.0;
  const B pg = law::Exp(p_.gamma * law::Log(Select(pos1, a1, B(1.0))));
  const B pow_g = Select(pos1, pg, B(0.0));
  *s = e1 + p_.alpha1 * law::Sgn(e1) * pow_g + p_.alpha2 * sg2 * pow_qp;
  *g = p_.alpha2 * p_.qp * pow_qp_m1;
  const B pow_gm1 = Select(pos1, pg / a1, B(0.0));
  *n = sg2 * pow_2mqp / (p_.alpha2 * p_.qp) * (1.0 + p_.alpha1 * p_.gamma * pow_gm1);
}

// ReachingTerm (core/reaching_law.cpp).
B Group::Reaching(const B& s) const {
  if (s_.reaching == ReachingKind::kExponential) return p_.w * s + p_.rho * law::Sgn(s);
  const B a = Abs(s);
  const M zero = a == 0.0;
  const B l = law::Log(Select(zero, B(1.0), a));
  const B r = CopySign(p_.k3 * law::Exp(p_.c2 * l) + p_.k4 * law::Exp(p_.c3 * l), s);
  return Select(zero, B(0.0), r);
}

// Runner::Control (core/simulator.cpp) with the parts' AtInstant calls and ControlLaw.
void Group::Control(long k, const InstantIn& in, InstantOut* out) {
  const B v = Load(in.v);
  B xd = v, xd_dot(0.0), xd_ddot(0.0);
  if (s_.filter == ReferenceFilter::kNone) {
    xd_dot = B(in.r_dot);
    xd_ddot = B(in.r_ddot);
  } else if (s_.filter == ReferenceFilter::kFd) {
    if (k >= 1) xd_dot = (v - v1_) / s_.ts;
    if (k >= 2) xd_ddot = (v - 2.0 * v1_ + v2_) / (s_.ts * s_.ts);
    v2_ = v1_;
    v1_ = v;
  } else {
    xd = y_[filt_at_ + 1];
    xd_dot = y_[filt_at_ + 2];
    xd_ddot = y_[filt_at_ + 3];
  }
  const B x1 = Load(in.x1m), x2 = Load(in.x2m);
  const B e1 = x1 - xd, e2 = x2 - xd_dot;
  B sn, cs;
  law::SinCosSmall(y_[0], &sn, &cs);
  sin0_ = sn;  // RK4's first stage starts from this state (Rhs reuses it)
  cos0_ = cs;
  Store(sn, out->sin_x1);
  B f_hat, b_hat;
  M floor(false);
  if (s_.rbf) {
    RbfBasis(x1, x2);
    const B b_raw = Dot(y_.data(), v_at_);
    floor = !(b_raw >= p_.b_floor);
    f_hat = Dot(y_.data(), w_at_);
    b_hat = Select(floor, p_.b_floor, b_raw);
  } else {
    if (s_.any_sensed) law::SinCosSmall(x1, &sn, &cs);
    p_.design.Eval(x2, sn, cs, &f_hat, &b_hat);
  }
  const B d_hat = s_.observer ? y_[obs_at_ + 1] : B(0.0);
  B s, g, n;
  Surface(e1, e2, &s, &g, &n);
  B bracket = f_hat + n + Reaching(s) - xd_ddot;
  if (s_.observer) bracket += p_.k * d_hat;
  B u = -bracket / b_hat;
  const M sat = Abs(u) > p_.u_limit;
  u = Select(sat, CopySign(p_.u_limit, u), u);
  Store(y_[0], out->x1);
  Store(y_[1], out->x2);
  Store(xd, out->xd);
  Store(xd_dot, out->xd_dot);
  Store(xd_ddot, out->xd_ddot);
  Store(e1, out->e1);
  Store(e2, out->e2);
  Store(u, out->u);
  Store(s, out->s);
  Store(g, out->g);
  Store(d_hat, out->d_hat);
  Store(f_hat, out->f_hat);
  Store(b_hat, out->b_hat);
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

// ClosedLoop::operator() (core/simulator.cpp) with the parts' Derivative calls.
void Group::Rhs(const B& time_part, const B* y, B* dy, bool at_instant_state) {
  const B x1 = y[0], x2 = y[1];
  B sn = sin0_, cs = cos0_, f, b;
  if (!at_instant_state) law::SinCosSmall(x1, &sn, &cs);
  p_.plant.Eval(x2, sn, cs, &f, &b);
  const B d_state = p_.dist_gain * sn + p_.dist_offset;
  dy[0] = x2;
  dy[1] = f + b * u_plant_ + d_state + time_part;
  B x1s = x1, x2s = x2;
  if (s_.any_sensed) {
    x1s = Select(p_.sensed, x1 + err1_, x1);
    x2s = Select(p_.sensed, x2 + err2_, x2);
  }
  if (s_.rbf) {
    // At the instant's own state without a sensor, the adaptation law's basis is the one Control
    // just computed from the same (x1, x2): h_ is reused (the same values, 1 of 5 bases a step).
    if (!(at_instant_state && !s_.any_sensed)) RbfBasis(x1s, x2s);
    const B kw = p_.r1 * gs_, kv = p_.r2 * gs_ * u_;
    for (std::size_t j = 0; j < nodes_; ++j) {
      dy[w_at_ + j] = kw * h_[j];
      dy[v_at_ + j] = kv * h_[j];
    }
  }
  if (s_.observer) {
    B mf, mb;
    if (s_.observer_estimated) {
      mf = Dot(y, w_at_);
      const B dv = Dot(y, v_at_);
      mb = Select(dv < p_.b_floor, p_.b_floor, dv);  // std::max(dv, b_floor)
    } else {
      B sd = sn, cd = cs;
      if (s_.any_sensed) law::SinCosSmall(x1s, &sd, &cd);
      p_.design.Eval(x2s, sd, cd, &mf, &mb);
    }
    const std::size_t o = obs_at_;
    dy[o] = mf + mb * u_ + y[o + 1];
    dy[o + 1] = -p_.oR * p_.oR *
                (p_.oa1 * law::Tanh(p_.ob1 * (y[o] - x2s)) +
                 p_.oa2 * law::Tanh(p_.ob2 * y[o + 1] * p_.inv_oR));
  }
  if (s_.filter == ReferenceFilter::kAtd) {
    const B* z = y + filt_at_;
    B* dz = dy + filt_at_;
    const B hb = p_.hb, ir = p_.dir, r2 = p_.dr2;
    const B sum =
        0.5 *
        (p_.da0 * law::Tanh(hb * (z[0] - z[4])) + p_.da1 * law::Tanh(hb * z[1] * ir) +
         p_.da2 * law::Tanh(hb * z[2] * ir * ir) + p_.da3 * law::Tanh(hb * z[3] * ir * ir * ir));
    dz[0] = z[1];
    dz[1] = z[2];
    dz[2] = z[3];
    dz[3] = -r2 * r2 * sum;
    dz[4] = v_;
  }
}

// Integrator::Advance / Rk4Step (core/integrator.hpp).
void Group::Advance(double t0, double t1) {
  const double h = (t1 - t0) / s_.substeps;
  const std::size_t n = n_;
  for (int i = 0; i < s_.substeps; ++i) {
    const double t = t0 + i * h;
    const double t_end = i + 1 == s_.substeps ? t1 : t0 + (i + 1) * h;
    B *y = y_.data(), *yt = yt_.data();
    B *k1 = k1_.data(), *k2 = k2_.data(), *k3 = k3_.data(), *k4 = k4_.data();
    Rhs(TimePart(t, 0), y, k1, i == 0);
    for (std::size_t j = 0; j < n; ++j) yt[j] = y[j] + 0.5 * h * k1[j];
    Rhs(TimePart(t + 0.5 * h, 1), yt, k2);
    for (std::size_t j = 0; j < n; ++j) yt[j] = y[j] + 0.5 * h * k2[j];
    Rhs(TimePart(t + 0.5 * h, 2), yt, k3);
    for (std::size_t j = 0; j < n; ++j) yt[j] = y[j] + h * k3[j];
    Rhs(TimePart(t_end, 3), yt, k4);
    const double h6 = h / 6.0;
    for (std::size_t j = 0; j < n; ++j) y[j] += h6 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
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
