#pragma once
// Reaching laws (docs/spec.md section 4, paper eqs. 7 and 51). The controller injects the reaching
// term R(s), so that with an exact model and no disturbance s' = -G(e) R(s) (surface.hpp):
//
//   exponential:  R(s) = w s + rho sgn(s)                    (w, rho > 0)
//   second power: R(s) = k3 sig^{c2}(s) + k4 sig^{c3}(s)      (k3, k4 > 0, 0 < c2 < 1, c3 > 1)
//
// R is odd and increasing in s; units follow s (rad) -> rad/s^2 of the e2 channel.

#include <string>

#include "core/enum_names.hpp"

namespace smctune {

enum class ReachingKind { kExponential, kSecondPower };
inline constexpr EnumName<ReachingKind> kReachingKindNames[] = {
    {ReachingKind::kExponential, "exponential"}, {ReachingKind::kSecondPower, "second_power"}};
constexpr EnumTable<ReachingKind> EnumNames(ReachingKind) { return kReachingKindNames; }

struct ReachingLawParams {
  ReachingKind kind = ReachingKind::kSecondPower;
  double w = 1000.0;  ///< exponential, > 0 (Table 2)
  double rho = 1.0;   ///< exponential, > 0 (Table 2)
  double k3 = 100.0;  ///< second power, > 0 (Table 2)
  double k4 = 1.0;    ///< second power, > 0 (Table 2)
  double c2 = 0.5;    ///< second power, 0 < c2 < 1 (Table 2)
  double c3 = 1.5;    ///< second power, c3 > 1 (Table 2)

  bool IsValid(std::string* error) const;
};

/// R(s).
double ReachingTerm(const ReachingLawParams& p, double s);

}  // namespace smctune
