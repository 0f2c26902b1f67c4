#pragma once
// Actuator between the controller's command and the plant input (scenario field "actuator").
// All parts are off by default, and off they pass the command through unchanged (bit for bit).
//
// At each control instant t_k the control law gives u_law,k. Then, in this order:
//
//   1. saturation (in the controller; the controller knows it):
//        u_k = clip(u_law,k, -u_limit, u_limit)
//      u_k is the controller's own command: the observer and the RBF adaptation use it.
//   2. delay line of n = delay whole control periods (transport delay):
//        w_k = u_{k-n}, with u_j = 0 for j < 0 (the actuator is at rest before the run)
//   3. rate limit (slew rate, units per second):
//        a_k = a_{k-1} + clip(w_k - a_{k-1}, -rate_limit Ts, rate_limit Ts),  a_{-1} = 0
//
// a_k is the input applied to the plant over [t_k, t_k + Ts) (zero-order hold). Delay and rate
// limit commute here (both are time-invariant and start from rest at 0), and since the rate
// limiter moves a_k towards a value inside [-u_limit, u_limit] from a value inside it, |a_k| <=
// u_limit always. The delay and the rate limit are unknown to the controller.

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace smctune {

struct ActuatorSpec {
  /// |u| limit, plant input units (N for the cart-pole), > 0; infinity: no limit (JSON null).
  double u_limit = std::numeric_limits<double>::infinity();
  /// |du/dt| limit, plant input units per second, > 0; infinity: no limit (JSON null).
  double rate_limit = std::numeric_limits<double>::infinity();
  /// Transport delay in whole control periods, 0 <= delay <= kMaxDelay.
  long delay = 0;

  static constexpr long kMaxDelay = 1000000;
  bool IsValid(std::string* error) const;
  bool Active() const;  ///< any part on
};

/// Delay line and rate limiter (steps 2 and 3 above) for one run.
class Actuator {
 public:
  Actuator(const ActuatorSpec& spec, double sample_time);
  /// Takes the saturated command u_k of instant k (call once per instant, in order) and returns
  /// the input applied over [t_k, t_k + Ts).
  double Apply(double u) {
    if (!buffer_.empty()) {
      const double out = buffer_[pos_];
      buffer_[pos_] = u;
      pos_ = pos_ + 1 == buffer_.size() ? 0 : pos_ + 1;
      u = out;
    }
    if (limit_rate_) {
      const double du = u - applied_;
      u = applied_ + (du > max_step_ ? max_step_ : du < -max_step_ ? -max_step_ : du);
    }
    applied_ = u;
    return u;
  }

 private:
  std::vector<double> buffer_;  // u_{k-n} .. u_{k-1}, ring
  std::size_t pos_ = 0;
  bool limit_rate_ = false;
  double max_step_ = 0.0;  // rate_limit * Ts
  double applied_ = 0.0;   // a_{k-1}
};

}  // namespace smctune
