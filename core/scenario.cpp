#include "core/scenario.hpp"

#include <cmath>
#include <numbers>

#include "core/math.hpp"

namespace smctune {

long Scenario::Steps() const { return std::lround(duration / sample_time); }

bool Scenario::IsValid(std::string* error) const {
  if (!plant.IsValid(error) || !disturbance.IsValid(error) || !reference.IsValid(error))
    return false;
  if (!CheckFinite(error, "scenario.x0[0]", x0[0]) || !CheckFinite(error, "scenario.x0[1]", x0[1]))
    return false;
  if (!(std::abs(x0[0]) < std::numbers::pi / 2))
    return Fail(error, "scenario.x0[0]", x0[0], "|x0[0]| < pi/2 (the pendulum starts upright)");
  if (!CheckPositive(error, "scenario.duration", duration) ||
      !CheckPositive(error, "scenario.sample_time", sample_time) ||
      !CheckNonNegative(error, "scenario.noise.eta", noise_eta))
    return false;
  if (sample_time > duration)
    return Fail(error, "scenario.sample_time", sample_time,
                "sample_time <= duration (= " + FormatValue(duration) + ")");
  const double ratio = duration / sample_time;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio)
    return Fail(error, "scenario.duration", duration,
                "duration must be a whole number of sample periods (sample_time = " +
                    FormatValue(sample_time) + ")");
  if (!CheckNonNegative(error, "scenario.metrics.t0", metrics.t0) ||
      !CheckPositive(error, "scenario.metrics.arrival_band", metrics.arrival_band))
    return false;
  if (metrics.t0 >= duration)
    return Fail(error, "scenario.metrics.t0", metrics.t0,
                "t0 < duration (= " + FormatValue(duration) + ")");
  return actuator.IsValid(error) && sensor.IsValid(error);
}

std::shared_ptr<const Plant> Scenario::MakePlant() const {
  return std::make_shared<InvertedPendulum>(plant);
}

std::shared_ptr<const Plant> Scenario::MakeDesignPlant() const { return MakePlant(); }

const std::vector<std::string>& BuiltinScenarioNames() {
  static const std::vector<std::string> names = {"paper-4.1", "paper-4.2"};
  return names;
}

Scenario BuiltinScenario(const std::string& name) {
  Scenario s;
  s.name = name;
  s.x0 = {std::numbers::pi / 60.0, 0.0};  // section 4.1
  s.duration = 8.0;
  s.sample_time = 1e-3;
  s.disturbance = Disturbance{};  // sin x1 + 5 sin(pi t), section 4.1
  if (name == "paper-4.1") {
    s.reference = {ReferenceKind::kConstant, 0.0};
    return s;
  }
  if (name == "paper-4.2") {
    s.reference = {ReferenceKind::kPaperEq58, 0.0};
    s.noise_eta = 1e-4;  // section 4.2
    s.noise_seed = 1;
    return s;
  }
  throw InputError("scenario \"" + name + "\" is not a built-in (paper-4.1, paper-4.2) or a file");
}

}  // namespace smctune
