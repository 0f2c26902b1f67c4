#pragma once
// Names and units of a scenario's signals (docs/studies.md "Units"): what every plot label,
// data-file header and report calls x1, x2, u and t. Labels only: no computation reads them.
//
// The built-in pendulum's are angle x1 in rad, rate x2 in rad/s, input u in N (the force on the
// cart) and t in s; an expression plant's are undeclared (its names x1, x2, input u; no units
// but s for t) until its scenario's "units" gives them. The disturbance enters x2', so its unit
// is x2's per t.

#include <string>

namespace smctune {

struct SignalUnits {
  std::string x1_name = "angle x1", x1_unit = "rad";
  std::string x2_name = "rate x2", x2_unit = "rad/s";
  std::string u_name = "input u", u_unit = "N";
  std::string t_unit = "s";

  /// The built-in pendulum's (the defaults above).
  static SignalUnits Pendulum() { return {}; }
  /// An expression plant's before its scenario declares any.
  static SignalUnits Undeclared() { return {"x1", "", "x2", "", "input u", "", "s"}; }
  /// The disturbance's unit: x2's per t ("rad/s^2" when x2's is x1's per t); empty if x2's is.
  std::string DUnit() const {
    if (x2_unit.empty()) return {};
    if (x2_unit == x1_unit + "/" + t_unit) return x2_unit + "^2";
    return x2_unit + "/" + t_unit;
  }
  /// "NAME (UNIT)", or NAME when unit is empty.
  static std::string Axis(const std::string& name, const std::string& unit) {
    return unit.empty() ? name : name + " (" + unit + ")";
  }
  bool operator==(const SignalUnits&) const = default;
};

/// The longest name or unit (bytes).
inline constexpr std::size_t kMaxUnitText = 64;

}  // namespace smctune
