#include "core/differentiator.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "core/law_math.hpp"
#include "core/math.hpp"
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
  // sigma(z; a) = (a/2) tanh(b z / 2): core/law_math.hpp.
  const double hb = 0.5 * p.b;
  const double ir = 1.0 / p.R;
  const double r2 = p.R * p.R;
  const double sum =
      0.5 * (p.a0 * law::Tanh(hb * (z[0] - z[4])) + p.a1 * law::Tanh(hb * z[1] * ir) +
             p.a2 * law::Tanh(hb * z[2] * ir * ir) + p.a3 * law::Tanh(hb * z[3] * ir * ir * ir));
  dz[0] = z[1];
  dz[1] = z[2];
  dz[2] = z[3];
  dz[3] = -r2 * r2 * sum;
  dz[4] = v;
}

}  // namespace smctune
