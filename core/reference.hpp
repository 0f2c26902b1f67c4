#pragma once
// Reference signals x_d(t) with analytic first and second derivatives (docs/spec.md section 9).
//
// kConstant:  x_d = value.
// kPaperEq58: the piecewise trajectory of paper eq. 58 on [0, 8) s (zero outside), in rad:
//   0<=t<1:  0.5 t - sin(2 pi t)/(4 pi)         1<=t<2: 0.5
//   2<=t<3: -0.5 t + 1.5 + sin(2 pi t)/(4 pi)   3<=t<4: 0
//   4<=t<5: -0.5 t + 2   + sin(2 pi t)/(4 pi)   5<=t<6: -0.5
//   6<=t<7:  0.5 t - 3.5 - sin(2 pi t)/(4 pi)   7<=t<8: 0
// Each ramp has x_d' = +-0.5 (1 - cos 2 pi t) and x_d'' = +-pi sin 2 pi t, both zero at the
// segment ends, so the trajectory is C^2.
//
// Measurement noise (paper section 4.2): the controller is given v_k = x_d(t_k) + eta n_k with
// n_k uniform in [-1, 1], one draw per control step from a seeded generator (NoiseSource), held
// over the step.

#include <cstdint>
#include <string>

#include "core/enum_names.hpp"

namespace smctune {

/// Value and first two time derivatives of a reference: rad, rad/s, rad/s^2.
struct RefSample {
  double r = 0.0;
  double r_dot = 0.0;
  double r_ddot = 0.0;
};

enum class ReferenceKind { kConstant, kPaperEq58 };
inline constexpr EnumName<ReferenceKind> kReferenceKindNames[] = {
    {ReferenceKind::kConstant, "constant"}, {ReferenceKind::kPaperEq58, "paper-eq58"}};
constexpr EnumTable<ReferenceKind> EnumNames(ReferenceKind) { return kReferenceKindNames; }

struct ReferenceSpec {
  ReferenceKind kind = ReferenceKind::kConstant;
  double value = 0.0;  ///< the constant, rad (kConstant only)
  RefSample Eval(double t) const;
  bool IsValid(std::string* error) const;
};

/// FromString for the field reference.type (results/json_io.cpp calls it by this name).
inline ReferenceKind ReferenceKindFromString(const std::string& s) {
  return FromString<ReferenceKind>(s, "reference.type");
}

/// Deterministic uniform noise in [-1, 1]: splitmix64 stream, so that a seed gives the same
/// sequence on every platform and standard library (std::uniform_real_distribution does not).
class NoiseSource {
 public:
  explicit NoiseSource(std::uint64_t seed) : state_(seed) {}
  /// Next sample, uniform in [-1, 1).
  double Next();

 private:
  std::uint64_t state_;
};

}  // namespace smctune
