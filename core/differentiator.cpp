#include "core/differentiator.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "core/law_parts.hpp"
#include "core/math.hpp"
#include "core/parameter_table.hpp"
#include "core/parameters.hpp"

namespace smctune {

bool DifferentiatorParams::IsValid(std::string* error) const {
  ControllerConfig c;
  c.reference_filter = ReferenceFilter::kAtd;
  c.differentiator = *this;
  return ValidateParameters(c, error, Part::kDifferentiator);  // rules: core/parameters.cpp
}

std::vector<std::complex<double>> DifferentiatorParams::LinearPoles() const {
  // Companion matrix of s^4 + c3 s^3 + c2 s^2 + c1 s + c0, scaled by R.
  const double c3 = a3 * b / 4.0, c2 = a2 * b / 4.0, c1 = a1 * b / 4.0, c0 = a0 * b / 4.0;
  Eigen::Matrix4d comp = Eigen::Matrix4d::Zero();
  comp(0, 0) = -c3;
  comp(0, 1) = -c2;
  comp(0, 2) = -c1;
  comp(0, 3) = -c0;
  comp(1, 0) = comp(2, 1) = comp(3, 2) = 1.0;
  const Eigen::Vector4cd ev = comp.eigenvalues();
  std::vector<std::complex<double>> out;
  for (int i = 0; i < 4; ++i) out.push_back(R * ev(i));
  return out;
}

void DifferentiatorDerivative(const DifferentiatorParams& p, const double* z, double v,
                              double* dz) {
  ControllerConfig c;
  c.reference_filter = ReferenceFilter::kAtd;
  c.differentiator = p;
  const GainArray g = GainsOf(c);
  law::AtdDerivative(g.data(), law::Derive(g.data()), z, v, dz);
}

}  // namespace smctune
