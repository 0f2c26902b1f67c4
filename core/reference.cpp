#include "core/reference.hpp"

#include <cmath>
#include <numbers>

#include "core/math.hpp"

namespace smctune {

namespace {
constexpr double kPi = std::numbers::pi;

// Ramp of eq. 58 with direction dir = +1 or -1 and constant c: dir*(0.5 t - sin(2 pi t)/(4 pi)) +
// c.
RefSample Ramp(double t, double dir, double c) {
  const double w = 2.0 * kPi * t;
  return {dir * (0.5 * t - std::sin(w) / (4.0 * kPi)) + c, dir * 0.5 * (1.0 - std::cos(w)),
          dir * kPi * std::sin(w)};
}
}  // namespace

RefSample ReferenceSpec::Eval(double t) const {
  if (kind == ReferenceKind::kConstant) return {value, 0.0, 0.0};
  if (t < 0.0 || t >= 8.0) return {};
  if (t < 1.0) return Ramp(t, +1.0, 0.0);
  if (t < 2.0) return {0.5, 0.0, 0.0};
  if (t < 3.0) return Ramp(t, -1.0, 1.5);
  if (t < 4.0) return {};
  if (t < 5.0) return Ramp(t, -1.0, 2.0);
  if (t < 6.0) return {-0.5, 0.0, 0.0};
  if (t < 7.0) return Ramp(t, +1.0, -3.5);
  return {};
}

bool ReferenceSpec::IsValid(std::string* error) const {
  return CheckFinite(error, "reference.value", value);
}

double NoiseSource::Next() {
  return 2.0 * UnitFraction(SplitMixFinalise(state_ += kSplitMixGamma)) - 1.0;
}

}  // namespace smctune
