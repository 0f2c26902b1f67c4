#include "core/actuator.hpp"

#include <cmath>

#include "core/math.hpp"

namespace smctune {

namespace {
bool CheckLimit(std::string* error, const std::string& field, double v) {
  // infinity means "no limit" (JSON null); anything else must be a positive number.
  if (std::isnan(v) || !(v > 0.0))
    return Fail(error, field, v, field + " > 0 (or null for no limit)");
  return true;
}
}  // namespace

bool ActuatorSpec::IsValid(std::string* error) const {
  if (!CheckLimit(error, "scenario.actuator.u_limit", u_limit) ||
      !CheckLimit(error, "scenario.actuator.rate_limit", rate_limit))
    return false;
  if (delay < 0 || delay > kMaxDelay) {
    if (error)
      *error = "scenario.actuator.delay = " + std::to_string(delay) +
               " violates 0 <= delay <= " + std::to_string(kMaxDelay) + " (whole control periods)";
    return false;
  }
  return true;
}

bool ActuatorSpec::Active() const {
  return std::isfinite(u_limit) || std::isfinite(rate_limit) || delay > 0;
}

Actuator::Actuator(const ActuatorSpec& spec, double sample_time)
    : buffer_(static_cast<std::size_t>(spec.delay), 0.0),
      limit_rate_(std::isfinite(spec.rate_limit)),
      max_step_(spec.rate_limit * sample_time) {}

}  // namespace smctune
