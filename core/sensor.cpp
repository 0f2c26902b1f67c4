#include "core/sensor.hpp"

#include <cmath>
#include <numbers>

#include "core/math.hpp"

namespace smctune {

namespace {

// Stream constant: the key is mixed from seed ^ this, so it is unrelated to the reference
// noise stream's seed + i * kSplitMixGamma states.
constexpr std::uint64_t kSensorStream = 0x5E4502D5E4502D5EULL;

// Uniform in [0, 1) from draw i of the stream with key.
double Uniform01(std::uint64_t key, std::uint64_t i) {
  return UnitFraction(SplitMixFinalise(key + (i + 1) * kSplitMixGamma));
}

}  // namespace

std::string ToString(SensorNoiseKind k) {
  switch (k) {
    case SensorNoiseKind::kNone:
      return "none";
    case SensorNoiseKind::kUniform:
      return "uniform";
    case SensorNoiseKind::kGaussian:
      return "gaussian";
  }
  return "?";
}

SensorNoiseKind SensorNoiseKindFromString(const std::string& s) {
  if (s == "none") return SensorNoiseKind::kNone;
  if (s == "uniform") return SensorNoiseKind::kUniform;
  if (s == "gaussian") return SensorNoiseKind::kGaussian;
  throw InputError("scenario.sensor.noise.type = \"" + s +
                   "\" is not one of: none, uniform, gaussian");
}

bool SensorSpec::IsValid(std::string* error) const {
  return CheckNonNegative(error, "scenario.sensor.noise.x1", noise.x1) &&
         CheckNonNegative(error, "scenario.sensor.noise.x2", noise.x2) &&
         CheckNonNegative(error, "scenario.sensor.resolution", resolution);
}

bool SensorSpec::Active() const {
  return resolution > 0.0 ||
         (noise.type != SensorNoiseKind::kNone && (noise.x1 > 0.0 || noise.x2 > 0.0));
}

Sensor::Sensor(const SensorSpec& spec)
    : spec_(spec), key_(SplitMixFinalise(spec.noise.seed ^ kSensorStream)) {}

Measurement Sensor::Noise(long k) const {
  const std::uint64_t i = 2 * static_cast<std::uint64_t>(k);
  switch (spec_.noise.type) {
    case SensorNoiseKind::kNone:
      return {0.0, 0.0};
    case SensorNoiseKind::kUniform:
      return {spec_.noise.x1 * (2.0 * Uniform01(key_, i) - 1.0),
              spec_.noise.x2 * (2.0 * Uniform01(key_, i + 1) - 1.0)};
    case SensorNoiseKind::kGaussian: {
      // Box-Muller: 1 - u in (0, 1], so the log is finite.
      const double r = std::sqrt(-2.0 * std::log(1.0 - Uniform01(key_, i)));
      const double a = 2.0 * std::numbers::pi * Uniform01(key_, i + 1);
      return {spec_.noise.x1 * r * std::cos(a), spec_.noise.x2 * r * std::sin(a)};
    }
  }
  return {0.0, 0.0};
}

Measurement Sensor::Measure(long k, double x1, double x2) const {
  Measurement m{x1, x2};
  if (spec_.noise.type != SensorNoiseKind::kNone) {
    const Measurement n = Noise(k);
    m.x1 += n.x1;
    m.x2 += n.x2;
  }
  if (spec_.resolution > 0.0) m.x1 = spec_.resolution * std::round(m.x1 / spec_.resolution);
  return m;
}

}  // namespace smctune
