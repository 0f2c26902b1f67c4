#pragma once
// Small helpers shared by every component: sgn, the validators' messages and number formats.
// The control law's exp, log, tanh and sin/cos are core/law_math.hpp's.

#include <cmath>
#include <cstdint>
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

/// splitmix64 (Steele, Lea, Flood 2014), the one definition every stream of the project uses
/// (reference and sensor noise, ensemble draws, Morris trajectories): the golden-ratio
/// increment and the bijective finaliser.
inline constexpr std::uint64_t kSplitMixGamma = 0x9E3779B97F4A7C15ULL;
constexpr std::uint64_t SplitMixFinalise(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
/// The top 53 bits of z as a fraction in [0, 1).
constexpr double UnitFraction(std::uint64_t z) { return static_cast<double>(z >> 11) * 0x1.0p-53; }
/// The generator: each Next() adds the increment to the state and finalises it.
class SplitMix64 {
 public:
  explicit constexpr SplitMix64(std::uint64_t seed) : state_(seed) {}
  constexpr std::uint64_t Next() { return SplitMixFinalise(state_ += kSplitMixGamma); }

 private:
  std::uint64_t state_;
};

}  // namespace smctune
