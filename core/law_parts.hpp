#pragma once
// The control law's parts, each written once as a template on the value type V: `double` in the
// scalar simulator (core/sim_parts.hpp, core/simulator.cpp) and a lane vector in every lane
// kernel (core/batch_kernel_impl.hpp), with the value vocabulary and the math of
// core/law_math.hpp. Where the law branches, both sides are computed and selected, so a lane
// computes exactly what the scalar run does.
//
// Every gain is read from the gain array g, indexed by its row in the parameter table
// (core/parameter_table.hpp): g[GainIndex("k3")]. The scalar simulator fills g from the
// ControllerConfig through the table, the lane set-up fills one array per lane the same way, so
// a new gain is its field, its table row and the formula that reads it here. Values that are
// not gains (the RBF nodes, the plant's parameters, the actuator's limit) are arguments.
//
// The equations (docs/spec.md): the surfaces (section 3), the reaching laws (section 4), the
// control law (section 5), the RBF network and its adaptive laws (section 6), the tanh
// observer (section 7), the tracking differentiator (section 8), the pendulum (section 1).
// Kind dispatch is an exhaustive switch (a kind without a case does not compile cleanly: -Wall
// has -Wswitch).

#include <cstddef>

#include "core/controller.hpp"
#include "core/law_math.hpp"
#include "core/parameter_table.hpp"

namespace smctune::law {

/// A controller's structure: what must be equal across the lanes of a group.
struct Structure {
  SurfaceKind surface = SurfaceKind::kNftsm;
  ReachingKind reaching = ReachingKind::kSecondPower;
  ModelKind model = ModelKind::kExact;
  bool observer = false;
  ObserverModel observer_model = ObserverModel::kDesign;
  ReferenceFilter filter = ReferenceFilter::kFd;
  int nodes = 0;  ///< RBF nodes (model kRbf)
};
/// The structure of c (core/controller.cpp).
Structure StructureOf(const ControllerConfig& c);

/// Constants the parts derive from the gains, once per run (the same roundings at every width).
template <class V>
struct Derived {
  V inv_observer_r;  ///< 1 / observer.R
  V atd_half_b;      ///< differentiator.b / 2
  V atd_inv_r;       ///< 1 / differentiator.R
  V atd_r2;          ///< differentiator.R^2
};
template <class V>
SMCTUNE_LAW_INLINE Derived<V> Derive(const V* g) {
  const V& obs_r = g[GainIndex("observer.R")];
  const V& atd_r = g[GainIndex("differentiator.R")];
  return {1.0 / obs_r, 0.5 * g[GainIndex("differentiator.b")], 1.0 / atd_r, atd_r * atd_r};
}

/// s, G = ds/de2 and N at one error pair (docs/spec.md section 3):
///   NTSM:  s = e1 + (1/beta) sig^{q/p}(e2), G = (q/p)/beta |e2|^{q/p-1}, N = beta (p/q)
///   sig^{2-q/p}(e2) NFTSM: s = e1 + alpha1 sig^gamma(e1) + alpha2 sig^{q/p}(e2), G = alpha2 (q/p)
///   |e2|^{q/p-1},
///          N = (1/alpha2) (p/q) sig^{2-q/p}(e2) (1 + alpha1 gamma |e1|^{gamma-1})
/// The powers of |e2| share one logarithm; at e2 = 0 (or e1 = 0) they are 0.
template <class V>
struct SurfaceOut {
  V s, g, n;
};
template <class V>
SMCTUNE_LAW_INLINE SurfaceOut<V> Surface(SurfaceKind kind, const V* g, const V& e1, const V& e2) {
  const V& qp = g[GainIndex("q_over_p")];
  const V a2 = Abs(e2);
  const auto pos2 = a2 > 0.0;
  const V pq = Exp(qp * Log(Select(pos2, a2, V(1.0))));
  const V pow_qp = Select(pos2, pq, V(0.0));
  const V pow_qp_m1 = Select(pos2, pq / a2, V(0.0));
  const V pow_2mqp = Select(pos2, a2 * a2 / pq, V(0.0));  // |e2|^{2-q/p} without another exp
  const V sg2 = Sgn(e2);
  switch (kind) {
    case SurfaceKind::kNtsm: {
      const V& beta = g[GainIndex("beta")];
      const V ib = 1.0 / beta;
      return {e1 + ib * sg2 * pow_qp, ib * qp * pow_qp_m1, beta / qp * sg2 * pow_2mqp};
    }
    case SurfaceKind::kNftsm: {
      const V& alpha1 = g[GainIndex("alpha1")];
      const V& alpha2 = g[GainIndex("alpha2")];
      const V& gamma = g[GainIndex("gamma")];
      const V a1 = Abs(e1);
      const auto pos1 = a1 > 0.0;
      const V pg = Exp(gamma * Log(Select(pos1, a1, V(1.0))));
      const V pow_g = Select(pos1, pg, V(0.0));
      const V pow_gm1 = Select(pos1, pg / a1, V(0.0));  // |e1|^{gamma-1}, gamma > 1
      return {e1 + alpha1 * Sgn(e1) * pow_g + alpha2 * sg2 * pow_qp, alpha2 * qp * pow_qp_m1,
              sg2 * pow_2mqp / (alpha2 * qp) * (1.0 + alpha1 * gamma * pow_gm1)};
    }
  }
  return {e1, V(0.0), V(0.0)};  // not reached: every kind has its case
}

/// The reaching term R(s) (docs/spec.md section 4): exponential w s + rho sgn(s); second power
/// k3 sig^{c2}(s) + k4 sig^{c3}(s) (one logarithm for both powers; 0 at s = 0).
template <class V>
SMCTUNE_LAW_INLINE V Reaching(ReachingKind kind, const V* g, const V& s) {
  switch (kind) {
    case ReachingKind::kExponential:
      return g[GainIndex("w")] * s + g[GainIndex("rho")] * Sgn(s);
    case ReachingKind::kSecondPower: {
      const V a = Abs(s);
      const auto zero = a == 0.0;
      const V l = Log(Select(zero, V(1.0), a));
      const V r = CopySign(g[GainIndex("k3")] * Exp(g[GainIndex("c2")] * l) +
                               g[GainIndex("k4")] * Exp(g[GainIndex("c3")] * l),
                           s);
      return Select(zero, V(0.0), r);
    }
  }
  return V(0.0);  // not reached: every kind has its case
}

/// What the control law reads at an instant.
template <class V>
struct ControlIn {
  V e1, e2;   ///< tracking errors x1m - x_d, x2m - x_d'
  V xd_ddot;  ///< x_d''
  V f_hat, b_hat, d_hat;
};
template <class V>
struct ControlOut {
  V u;  ///< the command before the actuator's limit
  V s;  ///< the sliding variable
  V g;  ///< ds/de2 (drives the adaptive laws)
};
/// u = -(f_hat + N + R(s) - x_d'' + k d_hat) / b_hat (docs/spec.md section 5; k d_hat with the
/// observer only).
template <class V>
SMCTUNE_LAW_INLINE ControlOut<V> Control(const Structure& st, const V* g, const ControlIn<V>& in) {
  const SurfaceOut<V> se = Surface(st.surface, g, in.e1, in.e2);
  V bracket = in.f_hat + se.n + Reaching(st.reaching, g, se.s) - in.xd_ddot;
  if (st.observer) bracket = bracket + g[GainIndex("k")] * in.d_hat;
  return {-bracket / in.b_hat, se.s, se.g};
}

/// |u| <= u_limit (the known saturation the controller applies to its own command).
template <class V, class Mask>
SMCTUNE_LAW_INLINE V Saturate(const V& u, const V& u_limit, Mask* saturated) {
  *saturated = Abs(u) > u_limit;
  return Select(*saturated, CopySign(u_limit, u), u);
}

/// The fd reference filter: backward differences of the reference samples v_k, v_{k-1},
/// v_{k-2} (zero before two samples exist).
template <class V>
SMCTUNE_LAW_INLINE void FdDerivatives(long k, const V& v, const V& v1, const V& v2, double ts,
                                      V* xd_dot, V* xd_ddot) {
  *xd_dot = k >= 1 ? (v - v1) / ts : V(0.0);
  *xd_ddot = k >= 2 ? (v - 2.0 * v1 + v2) / (ts * ts) : V(0.0);
}

/// 1 / (2 g_j^2) of an RBF width g_j.
template <class V>
SMCTUNE_LAW_INLINE V RbfInvTwoWidth2(const V& width) {
  return 1.0 / (2.0 * width * width);
}
/// h_j(x) = exp(-|x - c_j|^2 / (2 g_j^2)) for the m nodes (docs/spec.md section 6).
template <class V>
SMCTUNE_LAW_INLINE void RbfBasis(int m, const V* cx1, const V* cx2, const V* inv_two_w2,
                                 const V& x1, const V& x2, V* h) {
  for (int j = 0; j < m; ++j) {
    const V d1 = x1 - cx1[j];
    const V d2 = x2 - cx2[j];
    h[j] = Exp(-(d1 * d1 + d2 * d2) * inv_two_w2[j]);
  }
}
/// a^T h over m nodes.
template <class V>
SMCTUNE_LAW_INLINE V RbfDot(int m, const V* a, const V* h) {
  V s(0.0);
  for (int j = 0; j < m; ++j) s = s + a[j] * h[j];
  return s;
}
/// f_hat = W^T h, b_hat = V^T h floored at rbf.b_floor (floor: the floor was applied).
template <class V, class Mask>
SMCTUNE_LAW_INLINE void RbfEstimate(int m, const V* g, const V* w, const V* v, const V* h, V* f_hat,
                                    V* b_hat, Mask* floor) {
  const V& b_floor = g[GainIndex("b_floor")];
  const V b_raw = RbfDot(m, v, h);
  *floor = !(b_raw >= b_floor);
  *f_hat = RbfDot(m, w, h);
  *b_hat = Select(*floor, b_floor, b_raw);
}
/// The model's f and b inside the period (the observer's estimated model): b at least b_floor.
template <class V>
SMCTUNE_LAW_INLINE void RbfStageEstimate(int m, const V* g, const V* w, const V* v, const V* h,
                                         V* f, V* b) {
  const V& b_floor = g[GainIndex("b_floor")];
  *f = RbfDot(m, w, h);
  const V dv = RbfDot(m, v, h);
  *b = Select(dv < b_floor, b_floor, dv);
}
/// The adaptive laws W' = r1 G s h, V' = r2 G s u h with G s and u held over the period.
template <class V>
SMCTUNE_LAW_INLINE void RbfAdapt(int m, const V* g, const V& gs, const V& u, const V* h, V* dw,
                                 V* dv) {
  const V kw = g[GainIndex("r1")] * gs, kv = g[GainIndex("r2")] * gs * u;
  for (int j = 0; j < m; ++j) {
    dw[j] = kw * h[j];
    dv[j] = kv * h[j];
  }
}

/// The tanh observer (docs/spec.md section 7): x2_hat' = f + b u + d_hat,
/// d_hat' = -R^2 (a1 tanh(b1 (x2_hat - x2)) + a2 tanh(b2 d_hat / R)), with the model's f, b
/// and the controller's x2.
template <class V>
SMCTUNE_LAW_INLINE void ObserverDerivative(const V* g, const Derived<V>& d, const V& x2_hat,
                                           const V& d_hat, const V& x2, const V& f, const V& b,
                                           const V& u, V* dx2_hat, V* dd_hat) {
  const V& r = g[GainIndex("observer.R")];
  *dx2_hat = f + b * u + d_hat;
  *dd_hat =
      -r * r *
      (g[GainIndex("observer.a1")] * Tanh(g[GainIndex("observer.b1")] * (x2_hat - x2)) +
       g[GainIndex("observer.a2")] * Tanh(g[GainIndex("observer.b2")] * d_hat * d.inv_observer_r));
}

/// The augmented tracking differentiator (docs/spec.md section 8) on z = [z0, z1, z2, z3, I]:
/// z0..z2' = z1..z3, z3' = -R^4 sum_i sigma(z_i / R^i; a_i) with sigma(z; a) = (a/2) tanh(b z/2)
/// and z0 taken against the integral I, I' = v.
template <class V>
SMCTUNE_LAW_INLINE void AtdDerivative(const V* g, const Derived<V>& d, const V* z, const V& v,
                                      V* dz) {
  const V& hb = d.atd_half_b;
  const V& ir = d.atd_inv_r;
  const V sum = 0.5 * (g[GainIndex("differentiator.a0")] * Tanh(hb * (z[0] - z[4])) +
                       g[GainIndex("differentiator.a1")] * Tanh(hb * z[1] * ir) +
                       g[GainIndex("differentiator.a2")] * Tanh(hb * z[2] * ir * ir) +
                       g[GainIndex("differentiator.a3")] * Tanh(hb * z[3] * ir * ir * ir));
  dz[0] = z[1];
  dz[1] = z[2];
  dz[2] = z[3];
  dz[3] = -d.atd_r2 * d.atd_r2 * sum;
  dz[4] = v;
}

/// The inverted pendulum's f and b (docs/spec.md section 1) given sin x1 = s, cos x1 = c and
/// inv_m = 1 / (mc + mp).
template <class V>
SMCTUNE_LAW_INLINE void PendulumTerms(const V& grav, const V& mp, const V& l, const V& inv_m,
                                      const V& x2, const V& s, const V& c, V* f, V* b) {
  const V inv_den = 1.0 / (l * (4.0 / 3.0 - mp * c * c * inv_m));
  *f = (grav * s - mp * l * x2 * x2 * c * s * inv_m) * inv_den;
  *b = c * inv_m * inv_den;
}

/// One classical RK4 step of length h on the n values y, with the caller's stage buffers:
/// rhs(stage, y, dy) evaluates the right-hand side at stage 0 (t), 1 and 2 (t + h/2), 3 (t + h).
template <class V, class Rhs>
SMCTUNE_LAW_INLINE void Rk4Step(Rhs&& rhs, std::size_t n, double h, V* y, V* k1, V* k2, V* k3,
                                V* k4, V* yt) {
  rhs(0, static_cast<const V*>(y), k1);
  for (std::size_t i = 0; i < n; ++i) yt[i] = y[i] + 0.5 * h * k1[i];
  rhs(1, static_cast<const V*>(yt), k2);
  for (std::size_t i = 0; i < n; ++i) yt[i] = y[i] + 0.5 * h * k2[i];
  rhs(2, static_cast<const V*>(yt), k3);
  for (std::size_t i = 0; i < n; ++i) yt[i] = y[i] + h * k3[i];
  rhs(3, static_cast<const V*>(yt), k4);
  const double h6 = h / 6.0;
  for (std::size_t i = 0; i < n; ++i) y[i] = y[i] + h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}

}  // namespace smctune::law
