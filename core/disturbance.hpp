#pragma once
// External disturbance entering the x2 channel (docs/spec.md section 2, paper section 4.1):
//
//   d(t, x) = state_gain * sin(x1) + amplitude * sin(omega * t) + offset + e(t, x1, x2)
//
// Units rad/s^2 (the plant's x2 unit per second). The paper's value is state_gain = 1,
// amplitude = 5, omega = pi rad/s, offset = 0, no expression. e is an optional expression over
// t, x1 and x2 in the vocabulary of expression plants (core/plant_expression.hpp), compiled once
// by SetExpression; the simulator and every lane kernel run the same program.
// A value type: parameters are data, evaluation is const and thread-safe.

#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "core/law_math.hpp"

namespace smctune {

struct ExpressionProgram;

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
  static Disturbance None() { return {0.0, 0.0, 0.0, 0.0, {}, {}}; }

  /// The expression part's text (empty: none) and its compiled program (one result).
  std::string expression;
  std::shared_ptr<const ExpressionProgram> program;
  /// Compiles text as the expression part (empty: none); throws InputError naming
  /// "<path>.expression" and quoting an excerpt of the text.
  void SetExpression(std::string text, const std::string& path = "scenario.disturbance");
  /// e(t, x1, x2); 0 without an expression.
  double ExpressionPart(double t, double x1, double x2) const;
};

}  // namespace smctune
