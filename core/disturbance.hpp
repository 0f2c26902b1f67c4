#pragma once
// External disturbance entering the x2 channel (docs/spec.md section 2, paper section 4.1):
//
//   d(t, x) = state_gain * sin(x1) + amplitude * sin(omega * t) + offset
//
// Units rad/s^2. The paper's value is state_gain = 1, amplitude = 5, omega = pi rad/s, offset = 0.
// A value type: parameters are data, evaluation is const and thread-safe.

#include <cmath>
#include <numbers>
#include <string>

#include "core/law_math.hpp"

namespace smctune {

struct Disturbance {
  double state_gain = 1.0;          ///< coefficient of sin(x1), rad/s^2
  double amplitude = 5.0;           ///< coefficient of sin(omega t), rad/s^2
  double omega = std::numbers::pi;  ///< angular frequency, rad/s
  double offset = 0.0;              ///< constant part, rad/s^2

  double operator()(double t, double x1) const { return StatePart(x1) + TimePart(t); }
  /// state_gain sin(x1) + offset (the law's sine, core/law_math.hpp)
  double StatePart(double x1) const {
    double s, c;
    law::SinCosSmall(x1, &s, &c);
    return StatePartFromSin(s);
  }
  /// StatePart() given sin x1.
  double StatePartFromSin(double sin_x1) const { return state_gain * sin_x1 + offset; }
  /// amplitude sin(omega t) (the law's sine, core/law_math.hpp)
  double TimePart(double t) const {
    if (amplitude == 0.0) return 0.0;
    double s, c;
    law::SinCosAny(omega * t, &s, &c);
    return amplitude * s;
  }
  bool IsValid(std::string* error) const;
  /// No disturbance at all.
  static Disturbance None() { return {0.0, 0.0, 0.0, 0.0}; }
};

}  // namespace smctune
