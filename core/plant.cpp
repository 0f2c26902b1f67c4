#include "core/plant.hpp"

#include <cmath>

namespace smctune {

bool InvertedPendulum::Params::IsValid(std::string* error, const std::string& path) const {
  return CheckPositive(error, path + ".mc", mc) && CheckPositive(error, path + ".mp", mp) &&
         CheckPositive(error, path + ".l", l) && CheckPositive(error, path + ".g", g);
}

InvertedPendulum::InvertedPendulum(const Params& p) : p_(p) {
  std::string err;
  if (!p.IsValid(&err)) throw InputError(err);
  inv_m_ = 1.0 / (p.mc + p.mp);
}

}  // namespace smctune
