#pragma once
// Sensor between the plant state and the controller (scenario field "sensor"). Off by default,
// and off it passes the state through unchanged (bit for bit).
//
// At each control instant t_k the controller is given the measured state
//
//   x1_m,k = Q(x1(t_k) + n1_k),   Q(x) = q round(x / q)   (q = resolution, rad; q = 0: Q(x) = x)
//   x2_m,k = x2(t_k) + n2_k
//
// i.e. the angle is read by an encoder of resolution q (the noise, if any, is on the signal the
// encoder quantises, so x1_m is always a whole multiple of q), the rate is measured directly.
// Noise (one draw per channel per control instant, independent across instants and channels):
//   none:     n = 0
//   uniform:  n uniform on [-a, a] with a = noise.x1 (rad) or noise.x2 (rad/s); variance a^2/3
//   gaussian: n normal with mean 0 and standard deviation noise.x1 (rad) or noise.x2 (rad/s)
//             (Box-Muller: the pair (n1, n2) comes from one pair of uniforms)
// The draws are counter-based: the pair of instant k is a pure function of (seed, k), from a
// splitmix64 finaliser over a key derived from the seed, so the sensor stream never shares
// values with the reference-noise stream (reference.hpp) and does not depend on how many
// draws anything else made.

#include <cstdint>
#include <string>

namespace smctune {

enum class SensorNoiseKind { kNone, kUniform, kGaussian };
std::string ToString(SensorNoiseKind k);
/// "none", "uniform" or "gaussian"; throws InputError naming scenario.sensor.noise.type.
SensorNoiseKind SensorNoiseKindFromString(const std::string& s);

struct SensorNoise {
  SensorNoiseKind type = SensorNoiseKind::kNone;
  double x1 = 0.0;  ///< rad, >= 0: half-width (uniform) or standard deviation (gaussian)
  double x2 = 0.0;  ///< rad/s, >= 0: likewise
  std::uint64_t seed = 1;
};

struct SensorSpec {
  SensorNoise noise;
  double resolution = 0.0;  ///< angle quantisation step q, rad, >= 0 (0: none)

  bool IsValid(std::string* error) const;
  bool Active() const;  ///< noise or quantisation on
};

struct Measurement {
  double x1 = 0.0, x2 = 0.0;
};

class Sensor {
 public:
  explicit Sensor(const SensorSpec& spec);
  /// The measured state at control instant k given the true state there.
  Measurement Measure(long k, double x1, double x2) const;
  /// The noise pair (n1, n2) of instant k (before quantisation).
  Measurement Noise(long k) const;

 private:
  SensorSpec spec_;
  std::uint64_t key_;
};

}  // namespace smctune
