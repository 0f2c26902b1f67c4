#pragma once
// Small numerical helpers shared by every component.
//
//   sig^a(v) = |v|^a * sgn(v)   (docs/spec.md section 1; defined for any real a > 0)
//
// The sign-preserving power avoids the "odd integers p, q" restriction of the paper: writing
// v^(q/p) literally is only real for odd p, q; sig^a is real for every a > 0.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

namespace smctune {

/// sgn(v) in {-1, 0, +1}.
inline double Sgn(double v) { return static_cast<double>((v > 0.0) - (v < 0.0)); }

/// sig^a(v) = |v|^a sgn(v). Zero at v = 0 for a > 0.
inline double SigPow(double v, double a) {
  return v == 0.0 ? 0.0 : std::copysign(std::pow(std::abs(v), a), v);
}

/// sin x and cos x for |x| < pi/2 (pendulum angles: the simulator stops at pi/2) with the
/// fdlibm / musl polynomial kernels (__sin, __cos; error < 1 ulp), reducing [pi/4, pi/2) through
/// pi/2 - |x| with a two-part pi/2 (the subtraction is exact by Sterbenz's lemma). About a third
/// of the cost of a libm sincos call; |x| >= pi/2 falls back to std::sin and std::cos.
/// Agreement with glibc is tested to 2 ulp over the range (tests/test_core_sincos.cpp).
namespace detail {
inline double KernelSin(double x, double y, bool tail) {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double z = x * x, w = z * z;
  const double r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
  const double v = z * x;
  if (!tail) return x + v * (S1 + z * r);
  return x - ((z * (0.5 * y - v * r) - y) - v * S1);
}
inline double KernelCos(double x, double y) {
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double z = x * x, w = z * z;
  const double r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
  const double hz = 0.5 * z;
  const double ww = 1.0 - hz;
  return ww + (((1.0 - ww) - hz) + (z * r - x * y));
}
}  // namespace detail

inline void SinCosSmall(double x, double* s, double* c) {
  constexpr double kPio4 = 7.85398163397448278999e-01;
  constexpr double kPio2Hi = 1.57079632679489655800e+00;  // fl(pi/2)
  constexpr double kPio2Lo = 6.12323399573676603587e-17;  // pi/2 - kPio2Hi
  const double a = std::abs(x);
  if (a < 0x1p-26) {  // sin x = x and cos x = 1 to double precision (keeps the sign of -0)
    *s = x;
    *c = 1.0;
    return;
  }
  if (a <= kPio4) {
    *s = detail::KernelSin(x, 0.0, false);
    *c = detail::KernelCos(x, 0.0);
    return;
  }
  if (!(a < kPio2Hi)) {
    *s = std::sin(x);
    *c = std::cos(x);
    return;
  }
  const double hi = kPio2Hi - a;  // exact (Sterbenz)
  const double r = hi + kPio2Lo;
  const double y = (hi - r) + kPio2Lo;
  *s = std::copysign(detail::KernelCos(r, y), x);
  *c = detail::KernelSin(r, y, true);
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

/// printf-style formatting of one double (for tables and reports), e.g. FormatNumber("%.4e", v).
inline std::string FormatNumber(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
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
