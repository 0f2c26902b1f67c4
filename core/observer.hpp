#pragma once
// Tanh nonlinear disturbance observer (docs/spec.md section 7, paper eq. 36):
//
//   x2_hat' = f_m(x) + b_m(x) u + d_hat
//   d_hat'  = -R^2 [ a1 tanh(b1 (x2_hat - x2)) + a2 tanh(b2 d_hat / R) ]
//
// (f_m, b_m) is the design model (kDesign: the scenario's design_model, which is the plant itself
// when absent and then reproduces Table 3) or the RBF estimate (kEstimated); with the estimate,
// d_hat estimates the lumped disturbance d + (f - f_hat) + (b - b_hat) u. JSON names: "design"
// and "estimated"; "true", the name before design models existed, reads as "design".
// Linearised with an exact model: d_hat/d = R^2 a1 b1 / (s^2 + R a2 b2 s + R^2 a1 b1):
// unit DC gain, natural frequency R sqrt(a1 b1) rad/s, damping a2 b2 / (2 sqrt(a1 b1)).
// The controller feeds k d_hat forward (k from the gain set).

#include <complex>
#include <string>
#include <vector>

#include "core/enum_names.hpp"

namespace smctune {

enum class ObserverModel { kDesign, kEstimated };
inline constexpr EnumName<ObserverModel> kObserverModelNames[] = {
    {ObserverModel::kDesign, "design"}, {ObserverModel::kEstimated, "estimated"}};
constexpr EnumTable<ObserverModel> EnumNames(ObserverModel) { return kObserverModelNames; }

struct ObserverParams {
  double R = 50.0;  ///< bandwidth scale, 1/s, > 0 (docs/spec.md section 15)
  double a1 = 1.0;  ///< > 0
  double a2 = 1.0;  ///< > 0
  double b1 = 1.0;  ///< > 0
  double b2 = 1.0;  ///< > 0
  ObserverModel model = ObserverModel::kDesign;

  bool IsValid(std::string* error) const;
  /// Poles of the linearised error dynamics, 1/s.
  std::vector<std::complex<double>> LinearPoles() const;
};

/// d_hat' given the observer error x2_hat - x2 and d_hat.
double ObserverDhatDot(const ObserverParams& p, double x2_err, double d_hat);

/// "design" or "estimated" ("true" is read as "design"); throws InputError naming
/// observer.model and the valid names otherwise.
ObserverModel ObserverModelFromString(const std::string& s);

}  // namespace smctune
