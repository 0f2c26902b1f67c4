#include "core/observer.hpp"

#include "core/math.hpp"

namespace smctune {

bool ObserverParams::IsValid(std::string* error) const {
  return CheckPositive(error, "observer.R", R) && CheckPositive(error, "observer.a1", a1) &&
         CheckPositive(error, "observer.a2", a2) && CheckPositive(error, "observer.b1", b1) &&
         CheckPositive(error, "observer.b2", b2);
}

std::vector<std::complex<double>> ObserverParams::LinearPoles() const {
  // lambda^2 + R a2 b2 lambda + R^2 a1 b1 = 0
  const std::complex<double> bq = R * a2 * b2;
  const std::complex<double> cq = R * R * a1 * b1;
  const std::complex<double> disc = std::sqrt(bq * bq - 4.0 * cq);
  return {(-bq + disc) / 2.0, (-bq - disc) / 2.0};
}

std::string ToString(ObserverModel m) { return m == ObserverModel::kTrue ? "true" : "estimated"; }

ObserverModel ObserverModelFromString(const std::string& s) {
  if (s == "true") return ObserverModel::kTrue;
  if (s == "estimated") return ObserverModel::kEstimated;
  throw InputError("observer.model = \"" + s + "\" is not one of: true, estimated");
}

}  // namespace smctune
