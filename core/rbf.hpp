#pragma once
// RBF network estimate of the unknown model (docs/spec.md section 6, paper eqs. 21-31).
//
//   h_j(x) = exp(-||x - c_j||^2 / (2 g_j^2)),  x = [x1, x2],  j = 1..m
//   f_hat  = W^T h(x),   b_hat = max(V^T h(x), b_floor)
//
// Adaptive laws (sign corrected, docs/spec.md section 14 erratum 1; G = ds/de2 >= 0 from
// surface.hpp):
//
//   W' = + r1 G s h(x)
//   V' = + r2 G s h(x) u
//
// The floor keeps b_hat away from zero so that u = -b_hat^{-1}[...] stays finite; the simulator
// counts every control instant at which it acts. Defaults are the values that reproduce Table 3
// (docs/spec.md section 15: the paper does not state them).

#include <array>
#include <span>
#include <string>
#include <vector>

namespace smctune {

struct RbfParams {
  /// Node centres, one (c_x1, c_x2) pair per node. Default: c_j = (c, c), c in {-1,-0.5,0,0.5,1}.
  std::vector<std::array<double, 2>> centres = {
      {-1.0, -1.0}, {-0.5, -0.5}, {0.0, 0.0}, {0.5, 0.5}, {1.0, 1.0}};
  std::vector<double> widths = {5.0, 5.0, 5.0, 5.0, 5.0};  ///< g_j > 0
  double w0 = 0.1;                                         ///< initial value of every entry of W
  double v0 = 0.1;                                         ///< initial value of every entry of V
  double r1 = 10.0;                                        ///< adaptation gain of W, >= 0
  double r2 = 1.0;                                         ///< adaptation gain of V, >= 0
  double b_floor = 0.1;                                    ///< lower bound applied to b_hat, > 0

  std::size_t nodes() const { return centres.size(); }
  /// Node arrays (centres, widths) and the scalars' rules of the parameter table.
  bool IsValid(std::string* error) const;
  /// The node arrays alone: at least one node, one width per centre, finite centres, widths > 0.
  bool NodesAreValid(std::string* error) const;
};

/// Writes h(x) into h (size nodes()).
void RbfBasis(const RbfParams& p, double x1, double x2, std::span<double> h);

}  // namespace smctune
