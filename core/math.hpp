#pragma once
// Small helpers shared by every component: sgn, the validators' messages and number formats.
// The control law's exp, log, tanh and sin/cos are core/law_math.hpp's.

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
