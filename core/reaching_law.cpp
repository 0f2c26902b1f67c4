#include "core/reaching_law.hpp"

#include <cmath>

#include "core/math.hpp"

namespace smctune {

bool ReachingLawParams::IsValid(std::string* error) const {
  if (kind == ReachingKind::kExponential)
    return CheckPositive(error, "gains.w", w) && CheckPositive(error, "gains.rho", rho);
  if (!CheckPositive(error, "gains.k3", k3) || !CheckPositive(error, "gains.k4", k4) ||
      !CheckFinite(error, "gains.c2", c2) || !CheckFinite(error, "gains.c3", c3))
    return false;
  if (!(c2 > 0.0 && c2 < 1.0)) return Fail(error, "gains.c2", c2, "0 < c2 < 1");
  if (!(c3 > 1.0)) return Fail(error, "gains.c3", c3, "c3 > 1");
  return true;
}

double ReachingTerm(const ReachingLawParams& p, double s) {
  if (p.kind == ReachingKind::kExponential) return p.w * s + p.rho * Sgn(s);
  const double a = std::abs(s);
  if (a == 0.0) return 0.0;
  const double l = std::log(a);  // one logarithm for both powers
  return std::copysign(p.k3 * std::exp(p.c2 * l) + p.k4 * std::exp(p.c3 * l), s);
}

}  // namespace smctune
