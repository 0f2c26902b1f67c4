#include "core/rbf.hpp"

#include <cmath>

#include "core/law_math.hpp"
#include "core/math.hpp"
#include "core/parameters.hpp"

namespace smctune {

bool RbfParams::NodesAreValid(std::string* error) const {
  if (centres.empty()) {
    if (error) *error = "rbf.centres must hold at least one node";
    return false;
  }
  if (widths.size() != centres.size()) {
    if (error)
      *error = "rbf.widths has " + std::to_string(widths.size()) + " entries but rbf.centres has " +
               std::to_string(centres.size()) + " nodes; they must match";
    return false;
  }
  for (std::size_t j = 0; j < centres.size(); ++j) {
    std::string idx = std::to_string(j);  // "[j]", built without operator+ (GCC 12 -Wrestrict)
    idx.insert(idx.begin(), '[');
    idx.push_back(']');
    if (!CheckFinite(error, "rbf.centres" + idx + "[0]", centres[j][0]) ||
        !CheckFinite(error, "rbf.centres" + idx + "[1]", centres[j][1]) ||
        !CheckPositive(error, "rbf.widths" + idx, widths[j]))
      return false;
  }
  return true;
}

bool RbfParams::IsValid(std::string* error) const {
  if (!NodesAreValid(error)) return false;
  ControllerConfig c;
  c.model = ModelKind::kRbf;
  c.rbf = *this;
  return ValidateParameters(c, error, Part::kRbf);  // scalar rules: core/parameters.cpp
}

void RbfBasis(const RbfParams& p, double x1, double x2, std::span<double> h) {
  const std::size_t m = p.centres.size();
  for (std::size_t j = 0; j < m; ++j) {
    const double d1 = x1 - p.centres[j][0];
    const double d2 = x2 - p.centres[j][1];
    h[j] = law::Exp(-(d1 * d1 + d2 * d2) * (1.0 / (2.0 * p.widths[j] * p.widths[j])));
  }
}

}  // namespace smctune
