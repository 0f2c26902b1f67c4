#pragma once
// Second-order plants of the form (docs/spec.md section 2, paper eq. 1)
//
//   x1' = x2
//   x2' = f(x) + b(x) u + d(t, x)
//
// x1 in rad, x2 in rad/s, u in the plant's input unit (N for the cart-pole), f in rad/s^2,
// b in rad/s^2 per unit input. A plant is const: its parameters are values fixed at construction,
// so one plant object can be shared by simulations running in parallel. The disturbance d is a
// separate component (disturbance.hpp), so f and b are the nominal model.

#include <cmath>
#include <memory>
#include <string>

#include "core/law_parts.hpp"
#include "core/math.hpp"

namespace smctune {

/// Nominal dynamics at a state: x2' = f + b u (+ d).
struct PlantTerms {
  double f = 0.0;  ///< drift, rad/s^2
  double b = 0.0;  ///< input gain, rad/s^2 per unit input
};

/// Interface of a swappable second-order plant. Implementations must be thread-safe (const).
class Plant {
 public:
  virtual ~Plant() = default;
  /// f(x, t), b(x, t) at x = [x1, x2] and time t (s).
  virtual PlantTerms Eval(double x1, double x2, double t) const = 0;
  /// True if Eval or IsInValidRegion depends on t (a time-varying plant).
  virtual bool ReadsTime() const { return false; }
  /// Stable identifier used in JSON ("inverted_pendulum", "expression").
  virtual std::string type() const = 0;
  /// True if x lies in the region where the model holds; outside it the simulator stops with
  /// Outcome::kLeftValidRegion. Default: valid everywhere. (The built-in pendulum keeps its own
  /// check, |x1| >= SimOptions::fall_angle -> kFellOver.)
  virtual bool IsInValidRegion(double x1, double x2, double t) const {
    (void)x1;
    (void)x2;
    (void)t;
    return true;
  }
  /// The region as text for messages ("abs(x1) < 1.5"); empty when valid everywhere.
  virtual std::string ValidRegionText() const { return {}; }
};

/// Single inverted pendulum on a cart (paper eq. 50, Table 1; docs/spec.md section 2):
///
///   M      = mc + mp
///   den(x) = l (4/3 - mp cos^2 x1 / M)
///   f(x)   = (g sin x1 - mp l x2^2 cos x1 sin x1 / M) / den(x)
///   b(x)   = (cos x1 / M) / den(x)
///
/// x1 = 0 is upright; the model is singular at neither |x1| < pi/2 nor beyond, but b(x) changes
/// sign at |x1| = pi/2 (the pendulum has fallen over), which the simulator treats as failure.
class InvertedPendulum final : public Plant {
 public:
  struct Params {
    double mc = 1.0;  ///< cart mass, kg (Table 1)
    double mp = 0.1;  ///< pendulum mass, kg (Table 1)
    double l = 0.5;   ///< half-length of the pendulum, m (Table 1)
    double g = 9.8;   ///< gravitational acceleration, m/s^2 (Table 1)
    /// True if every field is finite and positive; otherwise names the field, as
    /// "<path>.mc" etc., in *error.
    bool IsValid(std::string* error, const std::string& path = "plant") const;
  };

  explicit InvertedPendulum(const Params& p);
  /// Inline so that the simulator's devirtualised path can fuse sin/cos with the disturbance.
  PlantTerms Eval(double x1, double x2, double) const override {
    double sn, cs;
    law::SinCosSmall(x1, &sn, &cs);
    return EvalWithSin(x1, x2, sn, cs);
  }
  /// Eval() given sin x1 and cos x1 (the simulator shares sin x1 with the disturbance).
  PlantTerms EvalWithSin(double, double x2, double s, double c) const {
    PlantTerms t;
    law::PendulumTerms(p_.g, p_.mp, p_.l, inv_m_, x2, s, c, &t.f, &t.b);
    return t;
  }
  std::string type() const override { return "inverted_pendulum"; }
  const Params& params() const { return p_; }

 private:
  Params p_;
  double inv_m_;  // 1 / (mc + mp)
};

}  // namespace smctune
