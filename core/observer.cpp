#include "core/observer.hpp"

#include "core/law_parts.hpp"
#include "core/math.hpp"
#include "core/parameter_table.hpp"

namespace smctune {

bool ObserverParams::IsValid(std::string* error) const {
  ControllerConfig c;
  c.use_observer = true;
  c.observer = *this;
  return ValidateParameters(c, error, Part::kObserver);  // rules: core/parameters.cpp
}

double ObserverDhatDot(const ObserverParams& p, double x2_err, double d_hat) {
  ControllerConfig c;
  c.use_observer = true;
  c.observer = p;
  const GainArray g = GainsOf(c);
  double dx2_hat, dd_hat;
  law::ObserverDerivative(g.data(), law::Derive(g.data()), x2_err, d_hat, 0.0, 0.0, 0.0, 0.0,
                          &dx2_hat, &dd_hat);
  return dd_hat;
}

std::vector<std::complex<double>> ObserverParams::LinearPoles() const {
  // lambda^2 + R a2 b2 lambda + R^2 a1 b1 = 0
  const std::complex<double> bq = R * a2 * b2;
  const std::complex<double> cq = R * R * a1 * b1;
  const std::complex<double> disc = std::sqrt(bq * bq - 4.0 * cq);
  return {(-bq + disc) / 2.0, (-bq - disc) / 2.0};
}

ObserverModel ObserverModelFromString(const std::string& s) {
  if (s == "true") return ObserverModel::kDesign;  // the name before design models existed
  return FromString<ObserverModel>(s, "observer.model");
}

}  // namespace smctune
