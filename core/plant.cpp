#include "core/plant.hpp"

#include <cmath>

namespace smctune {

bool InvertedPendulum::Params::IsValid(std::string* error) const {
  return CheckPositive(error, "plant.mc", mc) && CheckPositive(error, "plant.mp", mp) &&
         CheckPositive(error, "plant.l", l) && CheckPositive(error, "plant.g", g);
}

InvertedPendulum::InvertedPendulum(const Params& p) : p_(p) {
  std::string err;
  if (!p.IsValid(&err)) throw InputError(err);
  inv_m_ = 1.0 / (p.mc + p.mp);
}

PlantTerms InvertedPendulum::Eval(double x1, double x2) const {
  const double s = std::sin(x1);
  const double c = std::cos(x1);
  const double inv_den = 1.0 / (p_.l * (4.0 / 3.0 - p_.mp * c * c * inv_m_));
  return {(p_.g * s - p_.mp * p_.l * x2 * x2 * c * s * inv_m_) * inv_den, c * inv_m_ * inv_den};
}

}  // namespace smctune
