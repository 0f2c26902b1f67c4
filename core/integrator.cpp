#include "core/integrator.hpp"

#include "core/math.hpp"

namespace smctune {

bool IntegratorOptions::IsValid(std::string* error) const {
  if (substeps < 1) return Fail(error, "integrator.substeps", substeps, "substeps >= 1");
  if (kind == IntegratorKind::kDopri5) {
    if (!(rtol > 0.0 && rtol < 1.0)) return Fail(error, "integrator.rtol", rtol, "0 < rtol < 1");
    if (!CheckPositive(error, "integrator.atol", atol) ||
        !CheckPositive(error, "integrator.h_min", h_min))
      return false;
    if (max_steps < 1) return Fail(error, "integrator.max_steps", max_steps, "max_steps >= 1");
  }
  return true;
}

}  // namespace smctune
