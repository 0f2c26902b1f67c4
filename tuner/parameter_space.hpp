#pragma once
// Which gains are free, with bounds and a scale, mapped to and from the unit cube [0, 1]^n that
// the back-ends search:
//
//   linear: value = lo + u (hi - lo)          log: value = lo (hi/lo)^u      (u in [0, 1])
//
// Every parameter of the table in core/parameters.hpp is tunable where the structure uses it;
// its name, default bounds, scale, default --free membership and domain come from there
// (docs/parameters.md lists them). Bounds must lie inside the domain, so no candidate breaks a
// rule; a parameter whose rule is "> other" (gamma > q_over_p) is searched as
// other + delta with delta in [lo, hi], delta > 0: for it the bounds are bounds on delta.
// When such a parameter is fixed and its "other" is free, its delta is the base's, so that
// gamma follows a free q_over_p and the rule still holds.
// Names: the table's names (k3, observer.R, r1, ...); JSON paths (gains.k3, rbf.r1) are
// accepted and made canonical.

#include <string>
#include <vector>

#include "core/controller.hpp"
#include "core/parameters.hpp"

namespace smctune {

struct FreeParameter {
  std::string name;
  double lo = 0.0;
  double hi = 1.0;
  Scale scale = Scale::kLinear;
};

class ParameterSpace {
 public:
  /// Checks that every name applies to base's structure and that the bounds lie inside the
  /// parameter's domain; throws InputError naming the parameter, the value and the rule.
  ParameterSpace(ControllerConfig base, std::vector<FreeParameter> free);

  std::size_t dim() const { return free_.size(); }
  const std::vector<FreeParameter>& parameters() const { return free_; }
  const ControllerConfig& base() const { return base_; }

  /// Gains at u (each coordinate clamped into [0, 1]).
  ControllerConfig Decode(const std::vector<double>& u) const;
  /// Coordinates of c's free values (clamped into [0, 1] where c lies outside the bounds).
  std::vector<double> Encode(const ControllerConfig& c) const;
  /// The free parameter values (in gain units; gamma reported as gamma itself) of c.
  std::vector<double> Values(const ControllerConfig& c) const;
  /// The searched values of c: the values, except delta = gamma - q_over_p for an offset entry.
  std::vector<double> Searched(const ControllerConfig& c) const;
  /// Gains with the free parameters at searched values v (unclamped: v may lie outside the
  /// bounds; the caller keeps it in each domain). Decode(u) = WithSearched(values at u).
  ControllerConfig WithSearched(const std::vector<double>& v) const;

  /// Every parameter name that applies to a structure.
  static std::vector<std::string> ApplicableNames(const ControllerConfig& c);
  /// Default free set: the entries marked free_by_default that apply (surface and reaching-law
  /// gains except the exponents q_over_p and gamma; k and the observer gains with the observer).
  static std::vector<std::string> DefaultFree(const ControllerConfig& c);
  /// Default bounds and scale of a parameter (the table's; docs/parameters.md).
  static FreeParameter DefaultBounds(const std::string& name);
  /// Canonical name ("gains.k3" -> "k3", "rbf.r1" -> "r1"); throws InputError for unknown names.
  static std::string Canonical(const std::string& name);

 private:
  ControllerConfig base_;
  std::vector<FreeParameter> free_;
  std::vector<const ParameterInfo*> info_;  // table entry of each free parameter
};

}  // namespace smctune
