#pragma once
// Parts of the augmented closed loop that the simulator composes (simulator.hpp).
//
// The augmented state is the plant's [x1, x2] followed by one block per stateful part, in this
// order:
//
//   y = [x1, x2 | W (m), V (m) | x2_hat, d_hat | z0, z1, z2, z3, I]
//        plant    model part     observer part   reference-filter part
//
// Every part has the same shape (a compile-time choice, so the calls inline):
//
//   std::size_t Size() const                     number of ODE states it owns (0: none)
//   void Init(double* y) const                   writes its initial values into its block
//   <instant call>                               what it gives the control law at t_k
//   void Derivative(..., const double* y, double* dy)
//                                                writes its block of dy at one integrator stage
//
// Model parts (f_hat, b_hat):   ExactModel (the design plant), RbfModel.
// Observer parts (d_hat):       NoObserver, TanhObserver.
// Reference-filter parts:       SampledFilter (none | fd, no ODE state), AtdFilter.
// Their laws are core/law_parts.hpp's (the lane kernel instantiates the same), read from one
// LawData per run.
//
// What a controller-side part sees at an integrator stage is a Stage: the true state (for the
// plant) and the state as the controller sees it (the true state plus the sensor error of the
// last control instant, held over the period; equal to the true state with the sensor off).
// Held values (u, v, G s) are fixed at the instant, like u_k.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <type_traits>
#include <vector>

#include "core/controller.hpp"
#include "core/disturbance.hpp"
#include "core/integrator.hpp"
#include "core/law_parts.hpp"
#include "core/parameter_table.hpp"
#include "core/plant.hpp"
#include "core/reference.hpp"
#include "core/simulator.hpp"

namespace smctune::sim {

/// Values held over one control period.
struct Held {
  double u_plant = 0.0;  ///< input applied to the plant (after the actuator)
  double u = 0.0;        ///< the controller's own command (after the known saturation)
  double v = 0.0;        ///< sampled reference given to the controller
  double gs = 0.0;       ///< adaptation drive G(e_k) s_k
};

/// The state at one integrator stage.
struct Stage {
  double t = 0.0;               ///< the stage's time
  double x1 = 0.0, x2 = 0.0;    ///< true plant state
  double x1s = 0.0, x2s = 0.0;  ///< as the controller sees it
  PlantTerms pt;                ///< the true plant's f, b at (x1, x2)
};

/// The true plant and the design plant (what the model-based parts believe), evaluated with one
/// shared sin/cos cache for the built-in pendulum (sin x1 does not depend on the parameters).
/// When both are the same plant (the same object, or built-in pendulums with equal parameters),
/// the design terms at the true state are the true terms: no second evaluation.
template <class P>
class PlantPair {
 public:
  PlantPair(const P& plant, const P& design)
      : plant_(plant), design_(design), same_(SamePlant(plant, design)) {}
  static constexpr bool kSharesSin = std::is_same_v<P, InvertedPendulum>;

  PlantTerms True(double x1, double x2, double t) { return Eval(plant_, x1, x2, t); }
  const P& true_plant() const { return plant_; }
  PlantTerms Design(double x1, double x2, double t) { return Eval(design_, x1, x2, t); }
  /// Design terms at the stage's seen state.
  PlantTerms DesignAt(const Stage& st) {
    if (same_ && st.x1s == st.x1 && st.x2s == st.x2) return st.pt;
    return Design(st.x1s, st.x2s, st.t);
  }
  /// sin x1 through the cache (built-in pendulum only).
  double Sin(double x1) {
    SinCos(x1);
    return sin_x1_;
  }

 private:
  static bool SamePlant(const P& a, const P& b) {
    if (&a == &b) return true;
    if constexpr (kSharesSin) {
      const auto &pa = a.params(), &pb = b.params();
      return pa.mc == pb.mc && pa.mp == pb.mp && pa.l == pb.l && pa.g == pb.g;
    }
    return false;
  }
  void SinCos(double x1) {
    if (x1 != x1_cached_) {
      x1_cached_ = x1;
      law::SinCosSmall(x1, &sin_x1_, &cos_x1_);
    }
  }
  PlantTerms Eval(const P& p, double x1, double x2, double t) {
    if constexpr (kSharesSin) {
      SinCos(x1);  // RK4's first stage sees the sampled state again
      return p.EvalWithSin(x1, x2, sin_x1_, cos_x1_);
    } else {
      return p.Eval(x1, x2, t);
    }
  }

  const P& plant_;
  const P& design_;
  bool same_;
  double x1_cached_ = std::numeric_limits<double>::quiet_NaN(), sin_x1_ = 0.0, cos_x1_ = 1.0;
};

/// amplitude sin(omega t) of the disturbance, cached. Single-substep RK4 evaluates the time part
/// at t_k, t_k + Ts/2 (twice) and t_k + Ts: one sin/cos at t_k and a rotation by the constant
/// angle omega Ts / 2 give all three (absolute error ~1e-16, below the rounding of sin itself).
class DisturbanceClock {
 public:
  DisturbanceClock(const Disturbance& d, double ts, const IntegratorOptions& io);
  void BeginPeriod(double t0, double t1);
  double TimePart(double t) {
    if (t == tk_[0]) return dk_[0];
    if (t == tk_[1]) return dk_[1];
    if (t == tk_[2]) return dk_[2];
    if (t != t_cached_) {
      t_cached_ = t;
      d_cached_ = dist_.TimePart(t);
    }
    return d_cached_;
  }

 private:
  const Disturbance& dist_;
  bool rotate_ = false;
  double rot_c_ = 1.0, rot_s_ = 0.0;
  double t_cached_ = std::numeric_limits<double>::quiet_NaN(), d_cached_ = 0.0;
  double tk_[3] = {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0}, dk_[3] = {0, 0, 0};
};

inline void DisturbanceClock::BeginPeriod(double t0, double t1) {
  if (!rotate_) return;
  double s0, c0;
  law::SinCosAny(dist_.omega * t0, &s0, &c0);
  const double sm = s0 * rot_c_ + c0 * rot_s_, cm = c0 * rot_c_ - s0 * rot_s_;
  tk_[0] = t0;
  tk_[1] = t0 + 0.5 * (t1 - t0);  // the integrator's own expression for the midpoint
  tk_[2] = t1;
  dk_[0] = dist_.amplitude * s0;
  dk_[1] = dist_.amplitude * sm;
  dk_[2] = dist_.amplitude * (sm * rot_c_ + cm * rot_s_);
}

/// Spectral radius of the closed-loop Jacobian d rhs / d y at (t, y), by central differences
/// (step 1e-6 max(1, |y_j|)); infinity if an entry is not finite.
double JacobianRadius(const std::function<void(double, const double*, double*)>& rhs, double t,
                      const std::vector<double>& y);
bool AllFinite(const std::vector<double>& y);

/// Stops a run: res's outcome, t_end = t and the message "why at t = T s".
void Stop(SimResult* res, Outcome o, double t, const std::string& why);
/// The checks of a control instant (the scalar simulator's and the lane host's): counts the
/// b_hat-floor hits and saturated steps in *res, and stops the run (false) on a floor or a
/// saturation that SimOptions makes fatal, a non-finite u or |u| > max_input.
bool CheckInstant(bool floor_active, bool saturated, double u, double b_floor, double u_limit,
                  const SimOptions& opt, double t, SimResult* res);
/// The checks at the end of a period (t_next): the state finite, the plant's region (region
/// null: the built-in pendulum, |x1| < fall_angle; otherwise region->IsInValidRegion) and
/// |x2| <= max_rate; false stops the run.
bool CheckPeriodEnd(bool finite, double x1, double x2, const Plant* region, const SimOptions& opt,
                    double t_next, SimResult* res);

/// The law's inputs that are fixed for a run: the structure, every gain by its table row, the
/// constants derived from them, and the RBF nodes (core/law_parts.hpp).
struct LawData {
  explicit LawData(const ControllerConfig& c);
  law::Structure structure;
  GainArray gains;
  law::Derived<double> derived;
  std::vector<double> cx1, cx2, inv_two_w2;  ///< RBF node j: centre and 1 / (2 g_j^2)
  const double* g() const { return gains.data(); }
};

/// What a model part gives the control law at an instant.
struct ModelEstimate {
  double f_hat = 0.0, b_hat = 1.0;
  bool floor_active = false;
};

/// f_hat, b_hat from the design plant (no ODE state).
class ExactModel {
 public:
  std::size_t Size() const { return 0; }
  void Init(double*) const {}
  template <class PP>
  ModelEstimate AtInstant(PP& plants, const double*, double x1, double x2, double t) {
    const PlantTerms d = plants.Design(x1, x2, t);
    return {d.f, d.b, false};
  }
  template <class PP>
  void Derivative(PP&, const Held&, const Stage&, const double*, double*) {}
  /// The model's f, b at the stage (the observer's "estimated" model).
  template <class PP>
  PlantTerms StageEstimate(PP& plants, const Stage& st, const double*) {
    return plants.DesignAt(st);
  }
};

/// f_hat = W^T h(x), b_hat = max(V^T h(x), b_floor) with the adaptive laws (law::Rbf*).
class RbfModel {
 public:
  RbfModel(const LawData& law, std::size_t offset)
      : law_(law),
        m_(law.structure.nodes),
        w_(offset),
        v_(offset + static_cast<std::size_t>(m_)),
        h_(static_cast<std::size_t>(m_)) {}
  std::size_t Size() const { return 2 * static_cast<std::size_t>(m_); }
  void Init(double* y) const {
    std::fill(y + w_, y + v_, law_.gains[GainIndex("w0")]);
    std::fill(y + v_, y + v_ + (v_ - w_), law_.gains[GainIndex("v0")]);
  }
  template <class PP>
  ModelEstimate AtInstant(PP&, const double* y, double x1, double x2, double) {
    Basis(x1, x2);
    ModelEstimate e;
    law::RbfEstimate(m_, law_.g(), y + w_, y + v_, h_.data(), &e.f_hat, &e.b_hat, &e.floor_active);
    return e;
  }
  template <class PP>
  void Derivative(PP&, const Held& hd, const Stage& st, const double*, double* dy) {
    Basis(st.x1s, st.x2s);
    law::RbfAdapt(m_, law_.g(), hd.gs, hd.u, h_.data(), dy + w_, dy + v_);
  }
  /// Valid after Derivative() at the same stage (uses its h(x)).
  template <class PP>
  PlantTerms StageEstimate(PP&, const Stage&, const double* y) {
    PlantTerms t;
    law::RbfStageEstimate(m_, law_.g(), y + w_, y + v_, h_.data(), &t.f, &t.b);
    return t;
  }

 private:
  // h(x1, x2), kept while the arguments repeat: without a sensor, RK4's first stage evaluates
  // the basis at the instant's own state, where AtInstant just did (one of five bases a step).
  void Basis(double x1, double x2) {
    if (x1 == hx1_ && x2 == hx2_) return;  // NaN never equals: recomputed
    law::RbfBasis(m_, law_.cx1.data(), law_.cx2.data(), law_.inv_two_w2.data(), x1, x2, h_.data());
    hx1_ = x1;
    hx2_ = x2;
  }
  const LawData& law_;
  int m_;
  std::size_t w_, v_;
  std::vector<double> h_;
  double hx1_ = std::numeric_limits<double>::quiet_NaN(), hx2_ = hx1_;
};

class NoObserver {
 public:
  std::size_t Size() const { return 0; }
  void Init(double*) const {}
  double DHat(const double*) const { return 0.0; }
  template <class PP, class M>
  void Derivative(PP&, M&, const Held&, const Stage&, const double*, double*) {}
};

/// The tanh observer (law::ObserverDerivative); x2_hat(0) = x2(0), d_hat(0) = 0 (docs/spec.md,
/// section "Simulation"). Its model is the design plant (kDesign) or the model part's estimate
/// (kEstimated).
class TanhObserver {
 public:
  TanhObserver(const LawData& law, std::size_t offset, double x2_0)
      : law_(law), o_(offset), x2_0_(x2_0) {}
  std::size_t Size() const { return 2; }
  void Init(double* y) const {
    y[o_] = x2_0_;
    y[o_ + 1] = 0.0;
  }
  double DHat(const double* y) const { return y[o_ + 1]; }
  template <class PP, class M>
  void Derivative(PP& plants, M& model, const Held& hd, const Stage& st, const double* y,
                  double* dy) {
    const PlantTerms m = law_.structure.observer_model == ObserverModel::kEstimated
                             ? model.StageEstimate(plants, st, y)
                             : plants.DesignAt(st);
    law::ObserverDerivative(law_.g(), law_.derived, y[o_], y[o_ + 1], st.x2s, m.f, m.b, hd.u,
                            &dy[o_], &dy[o_ + 1]);
  }

 private:
  const LawData& law_;
  std::size_t o_;
  double x2_0_;
};

/// The controller's reference triple x_d, x_d', x_d''.
struct RefTriple {
  double xd = 0.0, xd_dot = 0.0, xd_ddot = 0.0;
};

/// Reference filters without ODE state: kNone (analytic derivatives) and kFd (backward
/// differences of the samples, law::FdDerivatives).
class SampledFilter {
 public:
  SampledFilter(ReferenceFilter kind, double ts) : fd_(kind == ReferenceFilter::kFd), ts_(ts) {}
  std::size_t Size() const { return 0; }
  void Init(double*) const {}
  RefTriple AtInstant(long k, const RefSample& ref, double v, const double*) {
    RefTriple out{v, 0.0, 0.0};
    if (!fd_) {
      out.xd_dot = ref.r_dot;
      out.xd_ddot = ref.r_ddot;
    } else {
      law::FdDerivatives(k, v, v1_, v2_, ts_, &out.xd_dot, &out.xd_ddot);
    }
    v2_ = v1_;
    v1_ = v;
    return out;
  }
  void Derivative(const Held&, const double*, double*) {}

 private:
  bool fd_;
  double ts_;
  double v1_ = 0.0, v2_ = 0.0;  // v_{k-1}, v_{k-2}
};

/// The augmented tracking differentiator (law::AtdDerivative); its states start at zero.
class AtdFilter {
 public:
  AtdFilter(const LawData& law, std::size_t offset) : law_(law), o_(offset) {}
  std::size_t Size() const { return 5; }
  void Init(double* y) const { std::fill(y + o_, y + o_ + 5, 0.0); }
  RefTriple AtInstant(long, const RefSample&, double, const double* y) const {
    return {y[o_ + 1], y[o_ + 2], y[o_ + 3]};
  }
  void Derivative(const Held& hd, const double* y, double* dy) const {
    law::AtdDerivative(law_.g(), law_.derived, y + o_, hd.v, dy + o_);
  }

 private:
  const LawData& law_;
  std::size_t o_;
};

}  // namespace smctune::sim
