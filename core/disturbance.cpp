#include "core/disturbance.hpp"

#include <cmath>

#include "core/math.hpp"

namespace smctune {

bool Disturbance::IsValid(std::string* error) const {
  return CheckFinite(error, "disturbance.state_gain", state_gain) &&
         CheckFinite(error, "disturbance.amplitude", amplitude) &&
         CheckFinite(error, "disturbance.omega", omega) &&
         CheckFinite(error, "disturbance.offset", offset);
}

}  // namespace smctune
