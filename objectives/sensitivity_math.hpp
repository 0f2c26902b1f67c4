#pragma once
// Sensitivity analysis as pure math over point values: a design (the points to evaluate) and
// the assembly of the values into sensitivities. Evaluating the points is the caller's (the
// tuner simulates them, tuner/sensitivity.hpp; tests use analytic functions), so the numbers
// here depend only on the design and the values, never on where or in which order points ran.
//
// Local normalised sensitivity of an output m > 0 to a parameter theta:
//   elasticity        (theta > 0)   S = d ln m / d ln theta,  coordinate z = ln theta,
//                                   point theta(z0 + dz) = theta exp(dz)
//   semi-elasticity   (theta <= 0)  S = d ln m / d (theta / R), z = theta / R with R the width
//                                   hi - lo of the parameter's tuning bounds,
//                                   point theta + dz R
// (ln theta does not exist at theta <= 0, e.g. an adaptation gain r1 = 0: the semi-elasticity
// is the relative change of m per full tuning range, the same unit-free scale.)
// With g(z) = ln m at z0 + dz and step h (default kDefaultLocalStep), both S(h) and S(h/2) are
// computed with one stencil, chosen per parameter:
//   central   S(h) = (g(h) - g(-h)) / (2h)                     error O(h^2)
//   forward   S(h) = (-3 g(0) + 4 g(h) - g(2h)) / (2h)         error O(h^2); used when theta(-h)
//   backward  S(h) = (3 g(0) - 4 g(-h) + g(-2h)) / (2h)         leaves the domain (forward) or
//                                                                theta(+h) does (backward)
// The reported value is S(h/2); the error estimate is |S(h) - S(h/2)|. For a smooth g the error
// of S(h/2) is about |S(h) - S(h/2)| / 3 (both errors scale with h^2), so the estimate bounds it
// with margin; for a power law m = a theta^p it is 0 (g is linear in z). For a metric that
// jitters at the step's scale (tv_u, a switching input's total variation) it is the order of
// the error, not a bound (against h/4: within twice the sum of both estimates, tested in
// tests/test_tuner_sensitivity.cpp). A point that fails (a
// typed failure of the evaluation) or gives m <= 0 makes the entry a typed outcome, never NaN.
//
// Morris elementary effects (Morris 1991; Campolongo et al. 2007 for mu*), over the unit cube
// [0, 1]^k of the tuning coordinates:
//   levels      p (even, >= 2): the grid {0, 1/(p-1), ..., 1}; step Delta = p / (2 (p-1))
//               (p = 4: levels 0, 1/3, 2/3, 1 and Delta = 2/3)
//   trajectory  a base x from the levels <= 1 - Delta, a random direction d_i = +-1 per
//               coordinate (d_i = -1 starts at x_i + Delta) and a random order; k + 1 points,
//               each changing one coordinate by d_i Delta; r trajectories, k + 1 points each
//   effect      EE_i = (f(x + d_i Delta e_i) - f(x)) / (d_i Delta)   (units of f per unit of u)
//   statistics  over the effects that exist (both points evaluated): mu = mean EE, mu* = mean
//               |EE|, sigma = sample standard deviation (n - 1; none for fewer than 2 effects)
// The random draws come from a splitmix64 stream of the seed with integer mapping done here,
// so the same seed gives the same design on every platform.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace smctune {

/// Default step h of the local sensitivities, in ln theta (4% of theta; the reported S(h/2) uses
/// 2%). iae and effort are smooth in the gains, tv_u is not: the total variation of a switching
/// input jitters at small scales, so its |S(h) - S(h/2)| grows as h shrinks while a smooth
/// metric's truncation error shrinks (docs/sensitivity.md). Both h and h/2 are reported with
/// their difference, so a reader sees when a step is too coarse or too fine for a metric.
inline constexpr double kDefaultLocalStep = 0.04;

/// The value of one design point: the outputs, or why the point has none.
struct PointValue {
  bool ok = false;
  std::string failure;          ///< typed failure label when !ok ("diverged", "step_size_check")
  std::vector<double> outputs;  ///< one per output when ok
};

enum class LocalKind { kElasticity, kSemiElasticity };
enum class Stencil { kCentral, kForward, kBackward };
std::string ToString(LocalKind k);
std::string ToString(Stencil s);

/// One parameter of a local study.
struct LocalAxis {
  std::string name;
  double value = 1.0;                      ///< theta at the base point
  double range = 1.0;                      ///< R (> 0), used by the semi-elasticity
  std::function<bool(double)> admissible;  ///< theta in the parameter's domain (empty: any)
  LocalKind kind() const {
    return value > 0.0 ? LocalKind::kElasticity : LocalKind::kSemiElasticity;
  }
  /// theta at z0 + dz.
  double At(double dz) const;
};

struct LocalPoint {
  std::size_t axis = 0;  ///< the parameter moved
  double dz = 0.0;       ///< offset in the coordinate z
  double theta = 0.0;    ///< the parameter's value at the point (others at the base)
};

/// Point 0 is the base (every parameter at its value, axis and dz unused); then per axis the
/// points of its stencil.
struct LocalDesign {
  std::vector<LocalAxis> axes;
  double step = kDefaultLocalStep;
  std::vector<Stencil> stencils;                   ///< per axis
  std::vector<std::vector<std::size_t>> point_of;  ///< per axis: indices of its offsets below
  std::vector<LocalPoint> points;
  /// Offsets of a stencil, in the order of point_of: central -h, +h, -h/2, +h/2; forward
  /// h/2, h, 2h; backward -h/2, -h, -2h.
  static std::vector<double> Offsets(Stencil s, double h);
};

/// Throws InputError if step is not in (0, 0.5], an axis's range is not > 0 or its value not
/// finite, or no stencil of an axis stays in its domain (naming the parameter).
LocalDesign MakeLocalDesign(std::vector<LocalAxis> axes, double step = kDefaultLocalStep);

enum class LocalOutcome { kOk, kFailed, kNonPositive };
std::string ToString(LocalOutcome o);

struct LocalEntry {
  LocalOutcome outcome = LocalOutcome::kOk;
  std::string failure;  ///< failure label (kFailed) or which value was <= 0 (kNonPositive)
  double s_h = 0.0;     ///< S(h)
  double s_h2 = 0.0;    ///< S(h/2), the value reported
  double error = 0.0;   ///< |S(h) - S(h/2)|
};

/// entries[axis][output]. values[i] is the value of design.points[i]; the base (point 0) must be
/// ok (throws InputError otherwise: the base is the gain set under study).
struct LocalResult {
  std::vector<std::vector<LocalEntry>> entries;
  std::vector<double> base;  ///< outputs at the base point
};
LocalResult AssembleLocal(const LocalDesign& design, const std::vector<PointValue>& values);

struct MorrisOptions {
  int trajectories = 10;  ///< r, in [2, 1000]
  int levels = 4;         ///< p, even, in [2, 100]
  std::uint64_t seed = 1;
  double delta() const { return levels / (2.0 * (levels - 1)); }
  /// Message names the field, the value and the rule.
  bool IsValid(std::string* error) const;
};

struct MorrisDesign {
  std::size_t dim = 0;
  MorrisOptions options;
  std::vector<std::vector<double>> points;  ///< r (k + 1) points in [0, 1]^k, trajectory-major
  /// Per trajectory and step j = 1..k: the coordinate changed from point j-1 to point j, and its
  /// direction (+1 or -1).
  std::vector<std::vector<std::size_t>> order;
  std::vector<std::vector<int>> direction;  ///< direction[t][i] of coordinate i
};

/// Throws InputError if the options are invalid or dim == 0.
MorrisDesign MakeMorrisDesign(std::size_t dim, const MorrisOptions& options);

struct MorrisEntry {
  long effects = 0;  ///< elementary effects that exist (both points ok)
  double mu = 0.0, mu_star = 0.0;
  std::optional<double> sigma;  ///< none for fewer than 2 effects
};

/// entries[coordinate][output]; failed_points counts the design points that were not ok.
struct MorrisResult {
  std::vector<std::vector<MorrisEntry>> entries;
  long failed_points = 0;
  std::vector<std::string> failures;  ///< distinct failure labels, first seen first
  std::vector<long> failure_counts;   ///< points failed with each label
};
MorrisResult AssembleMorris(const MorrisDesign& design, std::size_t outputs,
                            const std::vector<PointValue>& values);

/// Serial conveniences (tests, small studies): evaluate every point with f, then assemble.
LocalResult ComputeLocal(const LocalDesign& design,
                         const std::function<PointValue(const std::vector<double>& theta)>& f);
MorrisResult ComputeMorris(const MorrisDesign& design, std::size_t outputs,
                           const std::function<PointValue(const std::vector<double>& u)>& f);
/// The parameter vector of local point i (the base values with point i's theta on its axis).
std::vector<double> LocalPointValues(const LocalDesign& design, std::size_t i);

}  // namespace smctune
