#pragma once
// Small numerical helpers shared by every component.
//
//   sig^a(v) = |v|^a * sgn(v)   (SPEC notation; defined for any real a > 0)
//
// The sign-preserving power avoids the "odd integers p, q" restriction of the paper: writing
// v^(q/p) literally is only real for odd p, q; sig^a is real for every a > 0.

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace smctune {

/// sgn(v) in {-1, 0, +1}.
inline double Sgn(double v) { return static_cast<double>((v > 0.0) - (v < 0.0)); }

/// |v|^a with |0|^a = 0 for a > 0 (std::pow already does this; named for readability).
inline double AbsPow(double v, double a) { return std::pow(std::abs(v), a); }

/// sig^a(v) = |v|^a sgn(v). Zero at v = 0 for a > 0.
inline double SigPow(double v, double a) {
  return v == 0.0 ? 0.0 : std::copysign(std::pow(std::abs(v), a), v);
}

/// tanh(x) through one exp: sgn(x) (1 - 2/(e^{2|x|} + 1)) for |x| >= 0.02, and the Taylor
/// series x - x^3/3 + 2x^5/15 - 17x^7/315 below (truncation error < 2.2e-2 x^9, i.e. relative
/// < 1e-17 there), which avoids the cancellation of 1 - 2/(...) near 0. Measured against a
/// long-double reference: absolute error below 4e-16 and relative error below 2e-14 for every x
/// (tests/test_core_math.cpp). glibc's tanh goes through expm1 and costs about four times as
/// much; the observer and the differentiator call this at every integrator stage.
inline double FastTanh(double x) {
  const double a = std::abs(x);
  if (a < 0.02) {
    const double x2 = x * x;
    return x * (1.0 - x2 * (1.0 / 3.0 - x2 * (2.0 / 15.0 - x2 * (17.0 / 315.0))));
  }
  return std::copysign(1.0 - 2.0 / (std::exp(2.0 * a) + 1.0), x);
}

/// Thrown for invalid user-supplied input (bad gains, malformed files, out-of-domain values).
/// The message names the field, the value and the rule it breaks.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Formats a double the way every validator message shows it (shortest round-trippable form).
inline std::string FormatValue(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  std::string s = os.str();
  // Prefer the short form when it round-trips.
  for (int p = 1; p <= 17; ++p) {
    std::ostringstream o2;
    o2.precision(p);
    o2 << v;
    if (std::strtod(o2.str().c_str(), nullptr) == v || std::isnan(v)) return o2.str();
  }
  return s;
}

/// Appends "field = value violates rule" to *error and returns false; used by IsValid() methods.
inline bool Fail(std::string* error, const std::string& field, double value,
                 const std::string& rule) {
  if (error) *error = field + " = " + FormatValue(value) + " violates " + rule;
  return false;
}

/// Checks that v is finite and v > 0.
inline bool CheckPositive(std::string* error, const std::string& field, double v) {
  if (!std::isfinite(v)) return Fail(error, field, v, "must be finite");
  if (!(v > 0.0)) return Fail(error, field, v, field + " > 0");
  return true;
}
inline bool CheckNonNegative(std::string* error, const std::string& field, double v) {
  if (!std::isfinite(v)) return Fail(error, field, v, "must be finite");
  if (!(v >= 0.0)) return Fail(error, field, v, field + " >= 0");
  return true;
}
inline bool CheckFinite(std::string* error, const std::string& field, double v) {
  if (!std::isfinite(v)) return Fail(error, field, v, "must be finite");
  return true;
}

}  // namespace smctune
