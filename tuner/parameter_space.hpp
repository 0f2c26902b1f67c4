#pragma once
// Which gains are free, with bounds and a scale, mapped to and from the unit cube [0, 1]^n that
// the back-ends search:
//
//   linear: value = lo + u (hi - lo)          log: value = lo (hi/lo)^u      (u in [0, 1])
//
// The structural constraints (docs/spec.md section 13) hold by construction, so no candidate
// violates them: bounds must lie inside each gain's domain (q_over_p in (1, 2), c2 in (0, 1),
// c3 > 1, positive gains > 0, r1, r2 >= 0), and gamma is searched as gamma = q_over_p + delta
// with delta in [lo, hi], delta > 0 (so gamma > q_over_p whatever q_over_p is). For gamma the
// bounds given by the user are bounds on delta = gamma - q_over_p.
//
// Parameter names: the gain-set keys alpha1, alpha2, gamma, q_over_p, beta, w, rho, k3, k4, c2,
// c3, k; observer.R, observer.a1, observer.a2, observer.b1, observer.b2; r1, r2 (RBF
// adaptation gains); differentiator.R, differentiator.a0 .. a3, differentiator.b.

#include <string>
#include <vector>

#include "core/controller.hpp"

namespace smctune {

enum class Scale { kLinear, kLog };
std::string ToString(Scale s);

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

  /// Every parameter name that applies to a structure.
  static std::vector<std::string> ApplicableNames(const ControllerConfig& c);
  /// Default free set: the reaching-law and surface gains (alpha1, alpha2 or beta; k3, k4, c2,
  /// c3 or w, rho), k and the observer gains where there is an observer.
  static std::vector<std::string> DefaultFree(const ControllerConfig& c);
  /// Default bounds and scale of a parameter (documented in parameter_space.cpp).
  static FreeParameter DefaultBounds(const std::string& name);
  /// Canonical name ("gains.k3" -> "k3", "rbf.r1" -> "r1"); throws InputError for unknown names.
  static std::string Canonical(const std::string& name);

 private:
  ControllerConfig base_;
  std::vector<FreeParameter> free_;
  int gamma_index_ = -1;     // position of gamma (delta) in free_, -1 if fixed
  int q_over_p_index_ = -1;  // position of q_over_p, -1 if fixed
};

}  // namespace smctune
