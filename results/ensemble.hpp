#pragma once
// Uncertainty ensembles: a base scenario and distributions over some of its fields. Sample i is
// a pure function of (seed, i), so a training range and a held-out range are disjoint index
// ranges, and any sample can be regenerated alone.
//
// Ensemble file:
//   {"base": "paper-4.1" | "FILE" | {scenario object},
//    "uncertain": {"plant.l": {"dist": "uniform", "low": 0.4, "high": 0.6}, ...},
//    "seed": 1}                                   // optional, default 1, unsigned 64-bit
// "base" is a built-in scenario name or scenario file (as --scenario reads it; a relative path
// resolves against the ensemble file's directory, not the working directory) or an inline
// scenario object (results/json_io.hpp; missing keys take the paper-4.1 values). It is resolved
// and written out in full (ScenarioToJson), and every key of "uncertain" is a dotted path to a
// number, string or null leaf of that full JSON; numeric components index arrays ("x0.0").
// A path that does not exist there is an error naming it.
//
// Design model: when some path starts with "plant." or "design_model." and the base has no
// "design_model", the base plant is copied into "design_model" first, so the controller keeps
// the nominal model while the simulated plant varies ("design_model.*" paths perturb the
// model itself).
//
// Distributions ("dist" and exactly the keys listed; anything else is an error):
//   uniform     low, high          x = low + (high - low) u
//   loguniform  low, high (> 0)    x = exp(ln low + (ln high - ln low) u)
//   normal      mean, sd (> 0), optional low and/or high: a normal truncated to [low, high]
//               (not clamped: no mass piles up at the bounds), drawn by inverse CDF,
//               x = mean + sd Phi^-1(Phi(a) + u (Phi(b) - Phi(a))), a, b the standardised
//               bounds (computed in the lower tail by symmetry, for precision).
//   integer     low, high integers  uniform on low..high inclusive: low + floor(h * n / 2^64)
//               with n = high - low + 1 (bias below n / 2^64)
//   choice      values: non-empty array of JSON values, each with probability 1/n
//   seed        (no keys) the 64-bit word h itself, for fields such as noise.seed
// with low <= high (normal: low < high), all numbers finite.
//
// Random words (counter-based; reproducible from this description alone):
//   splitmix64(z) = mix(z + 0x9e3779b97f4a7c15), mix(z): z ^= z >> 30; z *= 0xbf58476d1ce4e5b9;
//                   z ^= z >> 27; z *= 0x94d049bb133111eb; z ^= z >> 31
//   stream = FNV-1a 64 of the path text (so adding or reordering parameters leaves the draws
//            of the others unchanged)
//   h(seed, i, path) = splitmix64(splitmix64(splitmix64(seed) ^ i) ^ stream)
//   u = ((h >> 11) + 0.5) 2^-53, in the open interval (0, 1)
// For fixed seed and path, i -> h is a bijection: two samples never share a "seed" draw.
//
// Domain checks when the ensemble is read (messages name "uncertain.<path>"): the base with that
// one parameter at low, (low + high) / 2 and high (a choice: at every value; a seed: at 0 and
// 2^64 - 1) must pass ScenarioFromJson. An unclipped normal must pass at mean +- 40 sd (its mass
// beyond is below 1e-349; the sampler's u in [2^-54, 1 - 2^-54] never goes past 8.3 sd, so the
// rule is conservative): a field whose domain is bounded within 40 sd needs low/high. Every sample
// is validated again when drawn (a domain that is not an interval, or two parameters that only fail
// together, are reported with the sample index).

#include <cstdint>
#include <string>
#include <vector>

#include "core/enum_names.hpp"
#include "core/scenario.hpp"
#include "results/json_io.hpp"

namespace smctune {

enum class DistKind { kUniform, kLogUniform, kNormal, kInteger, kChoice, kSeed };
inline constexpr EnumName<DistKind> kDistKindNames[] = {
    {DistKind::kUniform, "uniform"}, {DistKind::kLogUniform, "loguniform"},
    {DistKind::kNormal, "normal"},   {DistKind::kInteger, "integer"},
    {DistKind::kChoice, "choice"},   {DistKind::kSeed, "seed"}};
constexpr EnumTable<DistKind> EnumNames(DistKind) { return kDistKindNames; }

struct Distribution {
  DistKind kind = DistKind::kUniform;
  double low = 0.0, high = 0.0;      ///< bounds (normal: truncation, +-inf when absent)
  double mean = 0.0, sd = 1.0;       ///< normal
  std::int64_t ilow = 0, ihigh = 0;  ///< integer
  std::vector<Json> values;          ///< choice
};

struct UncertainParameter {
  std::string path;  ///< dotted, as in the file
  std::uint64_t stream = 0;
  Distribution dist;
};

struct Ensemble {
  std::string base_name;  ///< the base scenario's name
  Json base;              ///< full base scenario JSON (with the design_model copy, if any)
  std::vector<UncertainParameter> parameters;  ///< in file order
  std::uint64_t seed = 1;
};

/// Reads and validates an ensemble object (see above). Throws InputError naming the path. dir:
/// where a relative path inside j resolves (a base file, a base's reference.file); empty: the
/// working directory. LoadEnsembleFile passes the ensemble file's own directory.
Ensemble EnsembleFromJson(const Json& j, const std::string& dir = {});
/// Reads an ensemble file; messages are prefixed with the file name.
Ensemble LoadEnsembleFile(const std::string& path);

struct EnsembleSample {
  std::uint64_t index = 0;
  Json drawn;         ///< {path: value}, in the ensemble's order
  Scenario scenario;  ///< validated; name "<base name>#<index>"
};

/// Draws sample i. Throws InputError ("ensemble sample I: ...") if the drawn scenario is invalid.
EnsembleSample DrawSample(const Ensemble& e, std::uint64_t index);
/// {"index": i, "scenario": {...full scenario...}, "drawn": {path: value}}
Json SampleToJson(const EnsembleSample& s);

/// The random word and uniform of the description above (exposed for tests).
std::uint64_t EnsembleWord(std::uint64_t seed, std::uint64_t index, std::uint64_t stream);
double WordToUniform(std::uint64_t h);
std::uint64_t PathStream(const std::string& path);
/// FNV-1a 64 of a text (PathStream) as 16 hex digits.
std::string Fnv1a64Hex(const std::string& text);
/// The identity of an ensemble: Fnv1a64Hex of the compact dump of its file's JSON (keys in
/// file order, no whitespace), what tune records as tuning.ensemble.fnv1a64 and validate
/// compares to tell the ensemble a set was tuned on from another. A "base" given as a file
/// name is hashed as that name, not as the file's contents.
std::string EnsembleContentHash(const Json& contents);
/// One draw of d from the word h (JSON: a double, an integer, or a choice value).
Json DrawValue(const Distribution& d, std::uint64_t h);

/// Standard normal CDF and its inverse (Acklam's rational approximation with one Halley step
/// on erfc). Measured: |Phi(x) - p| / p below 2e-14 for 1e-20 <= p <= 1/2 (the sampler's u is
/// at least 2^-54 = 5.6e-17), growing like x^2 eps - the conditioning of Phi, i.e. x within a
/// few ulp - to 3e-13 at p = 1e-300; in the upper half the same against 1 - p.
double StandardNormalCdf(double x);
double StandardNormalQuantile(double p);

}  // namespace smctune
