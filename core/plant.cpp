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

}  // namespace smctune
