#include "core/reaching_law.hpp"

#include <cmath>

#include "core/law_parts.hpp"
#include "core/parameter_table.hpp"

namespace smctune {

bool ReachingLawParams::IsValid(std::string* error) const {
  ControllerConfig c;
  c.reaching = *this;
  return ValidateParameters(c, error, Part::kReachingLaw);  // rules: core/parameters.cpp
}

double ReachingTerm(const ReachingLawParams& p, double s) {
  ControllerConfig c;
  c.reaching = p;
  const GainArray g = GainsOf(c);
  return law::Reaching(p.kind, g.data(), s);
}

}  // namespace smctune
