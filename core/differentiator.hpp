#pragma once
// Augmented nonlinear tracking differentiator (docs/spec.md section 8, paper eq. 59, Table 4):
//
//   z0' = z1,  z1' = z2,  z2' = z3,  I' = v
//   z3' = -R^4 [ sigma(z0 - I; a0) + sigma(z1/R; a1) + sigma(z2/R^2; a2) + sigma(z3/R^3; a3) ]
//   sigma(z; a) = a (1/(1 + e^{-b z}) - 0.5) = (a/2) tanh(b z / 2)
//
// v is the (noisy) reference given to the controller, held over each control period; I = int v.
// Outputs z1 ~ v, z2 ~ v', z3 ~ v'' (rad, rad/s, rad/s^2) replace x_d, x_d', x_d''.
// Linearised (sigma ~ a b z / 4) its poles are R times the roots of
//   s^4 + (a3 b/4) s^3 + (a2 b/4) s^2 + (a1 b/4) s + a0 b/4.

#include <array>
#include <complex>
#include <string>
#include <vector>

namespace smctune {

struct DifferentiatorParams {
  double R = 25.0;   ///< time scale, 1/s, > 0 (Table 4)
  double a0 = 10.0;  ///< > 0 (Table 4)
  double a1 = 10.0;  ///< > 0 (Table 4)
  double a2 = 10.0;  ///< > 0 (Table 4)
  double a3 = 1.0;   ///< > 0 (Table 4)
  double b = 10.0;   ///< sigmoid slope, > 0 (Table 4)

  bool IsValid(std::string* error) const;
  /// Poles of the linearisation about the origin, 1/s.
  std::vector<std::complex<double>> LinearPoles() const;
};

/// Derivative of the 5 differentiator states [z0, z1, z2, z3, I] given input v.
void DifferentiatorDerivative(const DifferentiatorParams& p, const double* z, double v, double* dz);

}  // namespace smctune
