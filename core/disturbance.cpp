#include "core/disturbance.hpp"

#include <cmath>

#include "core/math.hpp"

namespace smctune {

double Disturbance::operator()(double t, double x1) const {
  double d = offset;
  if (state_gain != 0.0) d += state_gain * std::sin(x1);
  if (amplitude != 0.0) d += amplitude * std::sin(omega * t);
  return d;
}

bool Disturbance::IsValid(std::string* error) const {
  return CheckFinite(error, "disturbance.state_gain", state_gain) &&
         CheckFinite(error, "disturbance.amplitude", amplitude) &&
         CheckFinite(error, "disturbance.omega", omega) &&
         CheckFinite(error, "disturbance.offset", offset);
}

}  // namespace smctune
