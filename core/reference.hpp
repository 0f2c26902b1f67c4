#pragma once
// Reference signals x_d(t) with analytic first and second derivatives (docs/spec.md section 9,
// docs/studies.md "References").
//
// kConstant:  x_d = value.
// kPaperEq58: the piecewise trajectory of paper eq. 58 on [0, 8) s (zero outside), in rad:
//   0<=t<1:  0.5 t - sin(2 pi t)/(4 pi)         1<=t<2: 0.5
//   2<=t<3: -0.5 t + 1.5 + sin(2 pi t)/(4 pi)   3<=t<4: 0
//   4<=t<5: -0.5 t + 2   + sin(2 pi t)/(4 pi)   5<=t<6: -0.5
//   6<=t<7:  0.5 t - 3.5 - sin(2 pi t)/(4 pi)   7<=t<8: 0
// Each ramp has x_d' = +-0.5 (1 - cos 2 pi t) and x_d'' = +-pi sin 2 pi t, both zero at the
// segment ends, so the trajectory is C^2.
// kStep:  x_d = value for t < time, value + size from t = time on; x_d' = x_d'' = 0 (the jump
//         has no derivative a controller could use: a reference filter smooths it).
// kRamp:  x_d = value + slope max(0, t - time); x_d' = slope from t = time on, 0 before.
// kSine:  x_d = value + sum_i a_i sin(2 pi f_i t + phi_i) (amplitude a_i, frequency f_i in Hz,
//         phase phi_i in rad), with its exact derivatives.
// kTable: piecewise-linear through points (t_j, x_j), t strictly increasing, held at the first
//         and last value outside [t_0, t_n]; x_d' = the slope of the segment [t_j, t_j+1) that
//         holds t, x_d'' = 0. A table may come from a CSV file (results/json_io.hpp); the
//         scenario always carries the points themselves, so a summary replays without the file.
// kExpression: x_d = an expression in t (the vocabulary of expression plants,
//         core/plant_expression.hpp); x_d' and x_d'' are the expressions `dot` and `ddot` where
//         given, otherwise central differences of x_d with the step kReferenceDiffStep
//         (truncation error h^2/6 |x_d'''| and h^2/12 |x_d''''|, rounding about 1e-12 |x_d| and
//         1e-8 |x_d| per unit of x1).
//
// Measurement noise (paper section 4.2): the controller is given v_k = x_d(t_k) + eta n_k with
// n_k uniform in [-1, 1], one draw per control step from a seeded generator (NoiseSource), held
// over the step.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/enum_names.hpp"

namespace smctune {

/// Value and first two time derivatives of a reference: x1's unit, per s, per s^2.
struct RefSample {
  double r = 0.0;
  double r_dot = 0.0;
  double r_ddot = 0.0;
};

enum class ReferenceKind { kConstant, kPaperEq58, kStep, kRamp, kSine, kTable, kExpression };
inline constexpr EnumName<ReferenceKind> kReferenceKindNames[] = {
    {ReferenceKind::kConstant, "constant"},
    {ReferenceKind::kPaperEq58, "paper-eq58"},
    {ReferenceKind::kStep, "step"},
    {ReferenceKind::kRamp, "ramp"},
    {ReferenceKind::kSine, "sine"},
    {ReferenceKind::kTable, "table"},
    {ReferenceKind::kExpression, "expression"}};
constexpr EnumTable<ReferenceKind> EnumNames(ReferenceKind) { return kReferenceKindNames; }

/// One sine term of a kSine reference.
struct SineTerm {
  double amplitude = 0.0;  ///< x1's unit
  double frequency = 0.0;  ///< Hz, > 0
  double phase = 0.0;      ///< rad
  bool operator==(const SineTerm&) const = default;
};

/// Largest number of sine terms and table points a reference may hold.
inline constexpr std::size_t kMaxSineTerms = 64;
inline constexpr std::size_t kMaxTablePoints = 1000000;
/// The central-difference step of a kExpression reference without `dot` or `ddot`, s (2^-13).
inline constexpr double kReferenceDiffStep = 1.0 / 8192.0;

struct ExpressionProgram;
/// The compiled program of a kExpression reference's texts: a function of them, so it takes no
/// part in a reference's equality (two compilations of the same texts compare equal).
struct ReferenceProgram {
  std::shared_ptr<const ExpressionProgram> program;
  bool operator==(const ReferenceProgram&) const { return true; }
};

struct ReferenceSpec {
  ReferenceKind kind = ReferenceKind::kConstant;
  double value = 0.0;           ///< constant, initial value (step, ramp) or offset (sine)
  double time = 0.0;            ///< s, >= 0: when the step or the ramp starts
  double size = 0.0;            ///< the step's height
  double slope = 0.0;           ///< the ramp's slope, per s
  std::vector<SineTerm> sines;  ///< kSine: at least one
  std::vector<std::array<double, 2>> points;  ///< kTable: (t, x), at least one
  std::string expression, dot, ddot;  ///< kExpression: x_d(t) and, optionally, its derivatives
  ReferenceProgram compiled;          ///< kExpression: the three texts' program (SetExpression)
  /// Makes this a kExpression reference and compiles its texts (dot, ddot: empty for central
  /// differences); throws InputError naming "<path>.expression" (".dot", ".ddot"), also for an
  /// expression that reads x1 or x2.
  void SetExpression(std::string x, std::string x_dot = "", std::string x_ddot = "",
                     const std::string& path = "scenario.reference");
  RefSample Eval(double t) const;
  bool IsValid(std::string* error) const;
  bool operator==(const ReferenceSpec&) const = default;
};

/// The keys of a scenario's "reference" object besides "type", and the kinds each applies to
/// (a bit per kind): the one table the JSON reader, the writer and the docs use.
constexpr unsigned KindBit(ReferenceKind k) { return 1u << static_cast<unsigned>(k); }
struct ReferenceKey {
  std::string_view key;
  unsigned kinds;
};
inline constexpr ReferenceKey kReferenceKeys[] = {
    {"value", KindBit(ReferenceKind::kConstant) | KindBit(ReferenceKind::kStep) |
                  KindBit(ReferenceKind::kRamp) | KindBit(ReferenceKind::kSine)},
    {"time", KindBit(ReferenceKind::kStep) | KindBit(ReferenceKind::kRamp)},
    {"size", KindBit(ReferenceKind::kStep)},
    {"slope", KindBit(ReferenceKind::kRamp)},
    {"sines", KindBit(ReferenceKind::kSine)},
    {"points", KindBit(ReferenceKind::kTable)},
    {"file", KindBit(ReferenceKind::kTable)},
    {"expression", KindBit(ReferenceKind::kExpression)},
    {"dot", KindBit(ReferenceKind::kExpression)},
    {"ddot", KindBit(ReferenceKind::kExpression)},
};
/// True if the reference key applies to kind.
bool ReferenceKeyApplies(std::string_view key, ReferenceKind kind);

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
