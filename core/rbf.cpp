#include "core/rbf.hpp"

#include <cmath>

#include "core/law_parts.hpp"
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
  std::vector<double> cx1, cx2, inv;
  for (std::size_t j = 0; j < p.nodes(); ++j) {
    cx1.push_back(p.centres[j][0]);
    cx2.push_back(p.centres[j][1]);
    inv.push_back(law::RbfInvTwoWidth2(p.widths[j]));
  }
  law::RbfBasis(static_cast<int>(p.nodes()), cx1.data(), cx2.data(), inv.data(), x1, x2, h.data());
}

}  // namespace smctune
