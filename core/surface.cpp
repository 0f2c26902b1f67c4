#include "core/surface.hpp"

#include <cmath>

#include "core/law_parts.hpp"
#include "core/parameter_table.hpp"

namespace smctune {

bool SurfaceParams::IsValid(std::string* error) const {
  ControllerConfig c;
  c.surface = *this;
  return ValidateParameters(c, error, Part::kSurface);  // rules: core/parameters.cpp
}

SurfaceEval EvalSurface(const SurfaceParams& p, double e1, double e2, bool with_n) {
  ControllerConfig c;
  c.surface = p;
  const GainArray g = GainsOf(c);
  const law::SurfaceOut<double> r = law::Surface(p.kind, g.data(), e1, e2);
  return {r.s, r.g, with_n ? r.n : 0.0};
}

}  // namespace smctune
