#include "core/reaching_law.hpp"

#include <cmath>

#include "core/law_math.hpp"
#include "core/math.hpp"
#include "core/parameters.hpp"

namespace smctune {

bool ReachingLawParams::IsValid(std::string* error) const {
  ControllerConfig c;
  c.reaching = *this;
  return ValidateParameters(c, error, Part::kReachingLaw);  // rules: core/parameters.cpp
}

double ReachingTerm(const ReachingLawParams& p, double s) {
  if (p.kind == ReachingKind::kExponential) return p.w * s + p.rho * Sgn(s);
  const double a = std::abs(s);
  if (a == 0.0) return 0.0;
  const double l = law::Log(a);  // one logarithm for both powers
  return std::copysign(p.k3 * law::Exp(p.c2 * l) + p.k4 * law::Exp(p.c3 * l), s);
}

}  // namespace smctune
