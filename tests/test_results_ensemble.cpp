// Uncertainty ensembles (results/ensemble.hpp): counter-based reproducibility, the moments and
// frequencies of every distribution, truncation bounds, the design-model copy, bad input.
//
// Statistical tolerances: every moment check allows 5 standard errors, the standard error being
// computed from the draws themselves (sd / sqrt(n) for a mean, sqrt((m4 - s^4) / n) for a
// variance, sqrt(n p (1 - p)) for a count). A correct sampler fails one such check with
// probability below 6e-7; the draws are deterministic, so a pass is reproducible, and a wrong
// formula (wrong scale, a missing factor 2, clamping instead of truncating) moves the statistic
// by tens of standard errors at n = 20000.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <vector>

#include "core/math.hpp"
#include "results/ensemble.hpp"
#include "temp_dir.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;

constexpr int kN = 20000;
constexpr double kSigmas = 5.0;

struct Moments {
  double mean = 0, var = 0, m4 = 0;
};

Moments MomentsOf(const std::vector<double>& x) {
  Moments m;
  for (double v : x) m.mean += v;
  m.mean /= static_cast<double>(x.size());
  for (double v : x) {
    const double d = v - m.mean;
    m.var += d * d;
    m.m4 += d * d * d * d;
  }
  m.var /= static_cast<double>(x.size() - 1);
  m.m4 /= static_cast<double>(x.size());
  return m;
}

/// Checks mean and variance of x against the exact values within kSigmas standard errors.
void ExpectMoments(const std::vector<double>& x, double mean, double var) {
  const Moments m = MomentsOf(x);
  const double n = static_cast<double>(x.size());
  EXPECT_NEAR(m.mean, mean, kSigmas * std::sqrt(m.var / n)) << "mean";
  EXPECT_NEAR(m.var, var, kSigmas * std::sqrt((m.m4 - m.var * m.var) / n)) << "variance";
}

Json EnsembleJson(const Json& uncertain, std::uint64_t seed = 1) {
  return Json{{"base", "paper-4.1"}, {"uncertain", uncertain}, {"seed", seed}};
}

std::vector<double> DrawsOf(const Ensemble& e, const std::string& path, int n = kN,
                            std::uint64_t first = 0) {
  std::vector<double> out;
  for (int i = 0; i < n; ++i)
    out.push_back(DrawSample(e, first + static_cast<std::uint64_t>(i)).drawn[path].get<double>());
  return out;
}

std::string ErrorOf(const Json& j) {
  try {
    (void)EnsembleFromJson(j);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ResultsEnsemble, NormalQuantileInvertsTheCdf) {
  for (double p : {1e-300, 1e-100, 1e-20, 1e-8, 0.001, 0.02425, 0.1, 0.3, 0.5, 0.7, 0.97575, 0.999,
                   1 - 1e-9, 1 - 1e-15}) {
    const double x = StandardNormalQuantile(p);
    // Compare in the tail where the probability is small, where double precision has room.
    const double got = x <= 0 ? StandardNormalCdf(x) : StandardNormalCdf(-x);
    const double want = x <= 0 ? p : 1.0 - p;
    // x^2 eps: the conditioning of Phi in the far tail (x = -37 at p = 1e-300).
    const double tol = std::max(2e-14, 4.0 * x * x * 0x1p-52);
    EXPECT_NEAR(got / want, 1.0, tol) << "p = " << p;
  }
  EXPECT_NEAR(StandardNormalQuantile(0.975), 1.959963984540054, 1e-14);
  EXPECT_EQ(StandardNormalQuantile(0.5), 0.0);
}

TEST(ResultsEnsemble, SampleDependsOnlyOnSeedAndIndex) {
  const Ensemble e = EnsembleFromJson(
      EnsembleJson({{"x0.0", {{"dist", "uniform"}, {"low", -0.15}, {"high", 0.15}}},
                    {"disturbance.amplitude", {{"dist", "normal"}, {"mean", 5}, {"sd", 0.5}}},
                    {"noise.seed", {{"dist", "seed"}}}}));
  const Json alone = SampleToJson(DrawSample(e, 7));
  std::vector<Json> range;
  for (std::uint64_t i = 0; i < 20; ++i) range.push_back(SampleToJson(DrawSample(e, i)));
  EXPECT_EQ(range[7], alone);
  EXPECT_EQ(alone["index"], 7);
  EXPECT_EQ(alone["scenario"]["name"], "paper-4.1#7");
  EXPECT_EQ(alone["scenario"]["x0"][0], alone["drawn"]["x0.0"]);
  EXPECT_EQ(alone["scenario"]["noise"]["seed"], alone["drawn"]["noise.seed"]);

  // Another seed gives other draws; adding a parameter leaves the others' draws unchanged.
  Json j2 = EnsembleJson({{"x0.0", {{"dist", "uniform"}, {"low", -0.15}, {"high", 0.15}}},
                          {"disturbance.amplitude", {{"dist", "normal"}, {"mean", 5}, {"sd", 0.5}}},
                          {"noise.seed", {{"dist", "seed"}}}},
                         2);
  EXPECT_NE(SampleToJson(DrawSample(EnsembleFromJson(j2), 7))["drawn"], alone["drawn"]);
  const Ensemble more = EnsembleFromJson(
      EnsembleJson({{"disturbance.omega", {{"dist", "uniform"}, {"low", 3}, {"high", 3.5}}},
                    {"x0.0", {{"dist", "uniform"}, {"low", -0.15}, {"high", 0.15}}}}));
  EXPECT_EQ(DrawSample(more, 7).drawn["x0.0"], alone["drawn"]["x0.0"]);
}

TEST(ResultsEnsemble, DisjointRangesShareNoDraw) {
  const Ensemble e = EnsembleFromJson(
      EnsembleJson({{"x0.0", {{"dist", "uniform"}, {"low", -0.15}, {"high", 0.15}}},
                    {"noise.seed", {{"dist", "seed"}}}}));
  std::set<double> train;
  std::set<std::uint64_t> seeds;
  for (std::uint64_t i = 0; i < 5000; ++i) {
    const EnsembleSample s = DrawSample(e, i);
    train.insert(s.drawn["x0.0"].get<double>());
    seeds.insert(s.drawn["noise.seed"].get<std::uint64_t>());
  }
  for (std::uint64_t i = 5000; i < 10000; ++i) {
    const EnsembleSample s = DrawSample(e, i);
    EXPECT_EQ(train.count(s.drawn["x0.0"].get<double>()), 0u) << i;
    seeds.insert(s.drawn["noise.seed"].get<std::uint64_t>());
  }
  EXPECT_EQ(seeds.size(), 10000u);  // i -> word is a bijection
}

TEST(ResultsEnsemble, UniformAndLogUniformMoments) {
  const Ensemble e = EnsembleFromJson(
      EnsembleJson({{"x0.0", {{"dist", "uniform"}, {"low", -0.15}, {"high", 0.1}}},
                    {"disturbance.omega", {{"dist", "loguniform"}, {"low", 0.5}, {"high", 8}}}}));
  const std::vector<double> x = DrawsOf(e, "x0.0");
  ExpectMoments(x, -0.025, 0.25 * 0.25 / 12.0);
  for (double v : x) ASSERT_TRUE(v >= -0.15 && v <= 0.1);
  // ln X is uniform on [ln 0.5, ln 8]; E X = (8 - 0.5) / ln 16.
  const std::vector<double> w = DrawsOf(e, "disturbance.omega");
  std::vector<double> lw;
  for (double v : w) lw.push_back(std::log(v));
  const double span = std::log(16.0);
  ExpectMoments(lw, 0.5 * (std::log(0.5) + std::log(8.0)), span * span / 12.0);
  const double ex = 7.5 / span, ex2 = (64.0 - 0.25) / (2.0 * span);
  ExpectMoments(w, ex, ex2 - ex * ex);
}

TEST(ResultsEnsemble, NormalMomentsAndTruncation) {
  const Ensemble e = EnsembleFromJson(
      EnsembleJson({{"disturbance.amplitude", {{"dist", "normal"}, {"mean", 5}, {"sd", 0.5}}},
                    {"disturbance.omega",
                     {{"dist", "normal"}, {"mean", 3}, {"sd", 1}, {"low", 2.5}, {"high", 5}}}}));
  ExpectMoments(DrawsOf(e, "disturbance.amplitude"), 5.0, 0.25);
  // Truncated to [mean - 0.5 sd, mean + 2 sd]: alpha = -0.5, beta = 2.
  const double al = -0.5, be = 2.0;
  auto phi = [](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2 * std::numbers::pi); };
  const double z = StandardNormalCdf(be) - StandardNormalCdf(al);
  const double r = (phi(al) - phi(be)) / z;
  const double var = 1.0 + (al * phi(al) - be * phi(be)) / z - r * r;
  const std::vector<double> w = DrawsOf(e, "disturbance.omega");
  ExpectMoments(w, 3.0 + r, var);
  double lo = 1e9, hi = -1e9;
  for (double v : w) lo = std::min(lo, v), hi = std::max(hi, v);
  EXPECT_GE(lo, 2.5);
  EXPECT_LE(hi, 5.0);
  // Truncation, not clamping: no draw sits on a bound (clamping would put 31% on 2.5).
  EXPECT_GT(lo, 2.5);
  EXPECT_LT(lo, 2.51);
  EXPECT_GT(hi, 4.9);
}

TEST(ResultsEnsemble, FarTailTruncationStaysInsideTheInterval) {
  // [mean + 10 sd, mean + 11 sd]: Phi(a) rounds to 1 in the upper half; the sampler works in
  // the lower tail by symmetry, so the draws keep the exact truncated mean.
  const Ensemble e = EnsembleFromJson(
      EnsembleJson({{"disturbance.omega",
                     {{"dist", "normal"}, {"mean", 1}, {"sd", 0.1}, {"low", 2}, {"high", 2.1}}}}));
  const std::vector<double> w = DrawsOf(e, "disturbance.omega", 2000);
  const Moments m = MomentsOf(w);
  for (double v : w) ASSERT_TRUE(v >= 2.0 && v <= 2.1);
  auto phi = [](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2 * std::numbers::pi); };
  const double z = StandardNormalCdf(-10.0) - StandardNormalCdf(-11.0);  // Phi(11) - Phi(10)
  const double mean = 1.0 + 0.1 * (phi(10.0) - phi(11.0)) / z;           // about 2.0098
  EXPECT_NEAR(m.mean, mean, kSigmas * std::sqrt(m.var / 2000.0));
  EXPECT_GT(std::abs(m.mean - 2.05), 0.03);  // far from a uniform on the interval
}

TEST(ResultsEnsemble, IntegerAndChoiceFrequencies) {
  const Ensemble e = EnsembleFromJson(
      EnsembleJson({{"noise.seed", {{"dist", "integer"}, {"low", 3}, {"high", 7}}},
                    {"disturbance.omega", {{"dist", "choice"}, {"values", {1.0, 2.0, 4.0}}}}}));
  std::vector<int> seeds(5, 0), omegas(3, 0);
  for (int i = 0; i < kN; ++i) {
    const EnsembleSample s = DrawSample(e, static_cast<std::uint64_t>(i));
    const Json& k = s.drawn["noise.seed"];
    ASSERT_TRUE(k.is_number_integer());
    const long v = k.get<long>();
    ASSERT_TRUE(v >= 3 && v <= 7) << v;
    ++seeds[static_cast<std::size_t>(v - 3)];
    const double w = s.drawn["disturbance.omega"].get<double>();
    ++omegas[w == 1.0 ? 0 : w == 2.0 ? 1 : 2];
    EXPECT_EQ(s.scenario.noise_seed, static_cast<std::uint64_t>(v));
  }
  for (int c : seeds) EXPECT_NEAR(c, kN / 5.0, kSigmas * std::sqrt(kN * 0.2 * 0.8));
  for (int c : omegas) EXPECT_NEAR(c, kN / 3.0, kSigmas * std::sqrt(kN * (2.0 / 9.0)));
}

TEST(ResultsEnsemble, IntegerDrawIsTheHighWordOfTheProduct) {
  Distribution d;
  d.kind = DistKind::kInteger;
  d.ilow = -2;
  d.ihigh = 2;  // n = 5
  EXPECT_EQ(DrawValue(d, 0), -2);
  EXPECT_EQ(DrawValue(d, ~std::uint64_t{0}), 2);
  // floor(h 5 / 2^64) steps up at h = ceil(k 2^64 / 5): 3689348814741910324 (k = 1),
  // 14757395258967641293 (k = 4).
  EXPECT_EQ(DrawValue(d, 3689348814741910323ULL), -2);
  EXPECT_EQ(DrawValue(d, 3689348814741910324ULL), -1);
  EXPECT_EQ(DrawValue(d, 14757395258967641292ULL), 1);
  EXPECT_EQ(DrawValue(d, 14757395258967641293ULL), 2);
}

TEST(ResultsEnsemble, SeedDrawsAreUniformWords) {
  const Ensemble e = EnsembleFromJson(EnsembleJson({{"noise.seed", {{"dist", "seed"}}}}));
  std::vector<double> u;
  for (int i = 0; i < kN; ++i)
    u.push_back(WordToUniform(
        DrawSample(e, static_cast<std::uint64_t>(i)).drawn["noise.seed"].get<std::uint64_t>()));
  ExpectMoments(u, 0.5, 1.0 / 12.0);
}

TEST(ResultsEnsemble, InlineBaseAndFullPaths) {
  const Json base = {{"name", "mine"}, {"duration", 2.0}, {"reference", {{"type", "paper-eq58"}}}};
  const Ensemble e = EnsembleFromJson(
      {{"base", base},
       {"uncertain",
        {{"metrics.arrival_band", {{"dist", "uniform"}, {"low", 1e-3}, {"high", 2e-3}}}}}});
  const EnsembleSample s = DrawSample(e, 3);
  EXPECT_EQ(s.scenario.name, "mine#3");
  EXPECT_EQ(s.scenario.duration, 2.0);
  EXPECT_EQ(s.scenario.metrics.arrival_band, s.drawn["metrics.arrival_band"].get<double>());
  EXPECT_FALSE(e.base.contains("design_model"));  // no plant path: no copy
}

// A base file and a base's reference file resolve against the ensemble file's directory, not
// the working directory; a draw can move a step reference's time.
TEST(ResultsEnsemble, RelativePathsResolveAgainstTheEnsembleFile) {
  namespace fs = std::filesystem;
  const test_util::TempDir tmp("smctune_ens_paths_");
  const fs::path& dir = tmp.path();
  fs::create_directories(dir / "studies");
  std::ofstream(dir / "studies" / "base.json") << R"({"name": "stepped", "duration": 2,
             "reference": {"type": "step", "time": 0.5, "size": 0.1}})";
  std::ofstream(dir / "studies" / "ref.csv") << "0,0\n1,0.2\n";
  std::ofstream(dir / "studies" / "e.json") << R"({"base": "base.json",
             "uncertain": {"reference.time": {"dist": "uniform", "low": 0.2, "high": 0.8}}})";
  std::ofstream(dir / "studies" / "inline.json")
      << R"({"base": {"duration": 2, "reference": {"type": "table", "file": "ref.csv"}},
             "uncertain": {"x0.0": {"dist": "uniform", "low": 0, "high": 0.01}}})";
  const Ensemble e = LoadEnsembleFile((dir / "studies" / "e.json").string());
  EXPECT_EQ(e.base_name, "stepped");
  const EnsembleSample s = DrawSample(e, 1);
  EXPECT_EQ(s.scenario.reference.kind, ReferenceKind::kStep);
  EXPECT_EQ(s.scenario.reference.time, s.drawn["reference.time"].get<double>());
  EXPECT_NE(s.scenario.reference.time, 0.5);
  const Ensemble t = LoadEnsembleFile((dir / "studies" / "inline.json").string());
  EXPECT_EQ(DrawSample(t, 0).scenario.reference.points.size(), 2u);
  // The same base named from another directory is not found there, and the message says where
  // it looked.
  std::ofstream(dir / "e2.json") << R"({"base": "base.json", "uncertain": {}})";
  try {
    LoadEnsembleFile((dir / "e2.json").string());
    ADD_FAILURE() << "no throw";
  } catch (const InputError& err) {
    EXPECT_THAT(err.what(),
                ::testing::HasSubstr((dir / "base.json").string() + "\" is neither a built-in"));
  }
}

TEST(ResultsEnsemble, PlantDrawsKeepTheDesignModelAtTheBase) {
  const Ensemble e = EnsembleFromJson(EnsembleJson(
      {{"plant.l", {{"dist", "uniform"}, {"low", 0.4}, {"high", 0.6}}},
       {"plant.mp",
        {{"dist", "normal"}, {"mean", 0.1}, {"sd", 0.01}, {"low", 0.05}, {"high", 0.15}}}}));
  ASSERT_TRUE(e.base.contains("design_model"));
  EXPECT_EQ(e.base["design_model"], e.base["plant"]);
  const Json s = SampleToJson(DrawSample(e, 11));
  EXPECT_EQ(s["scenario"]["plant"]["l"], s["drawn"]["plant.l"]);
  EXPECT_EQ(s["scenario"]["plant"]["mp"], s["drawn"]["plant.mp"]);
  EXPECT_NE(s["scenario"]["plant"]["l"], 0.5);
  EXPECT_EQ(s["scenario"]["design_model"]["l"], 0.5);  // the base values
  EXPECT_EQ(s["scenario"]["design_model"]["mp"], 0.1);
  // A base with its own design model keeps it; design_model.* paths perturb the model.
  const Ensemble own = EnsembleFromJson(
      {{"base", {{"design_model", {{"l", 0.55}}}}},
       {"uncertain", {{"plant.l", {{"dist", "uniform"}, {"low", 0.4}, {"high", 0.6}}}}}});
  EXPECT_EQ(SampleToJson(DrawSample(own, 2))["scenario"]["design_model"]["l"], 0.55);
  const Ensemble model = EnsembleFromJson(
      EnsembleJson({{"design_model.l", {{"dist", "uniform"}, {"low", 0.45}, {"high", 0.55}}}}));
  const Json m = SampleToJson(DrawSample(model, 4));
  EXPECT_EQ(m["scenario"]["plant"]["l"], 0.5);
  EXPECT_EQ(m["scenario"]["design_model"]["l"], m["drawn"]["design_model.l"]);
  // mp > 0: an unclipped normal is refused, naming the rule.
  EXPECT_THAT(
      ErrorOf(EnsembleJson({{"plant.mp", {{"dist", "normal"}, {"mean", 0.1}, {"sd", 0.01}}}})),
      HasSubstr("uncertain.plant.mp: normal at its mean - 40 sd (unclipped normal) "
                "(-0.30000000000000004) "
                "leaves the scenario's domain: scenario.plant.mp = -0.30000000000000004 "
                "violates scenario.plant.mp > 0"));
}

TEST(ResultsEnsemble, BadInputNamesThePath) {
  const Json u01 = {{"dist", "uniform"}, {"low", 0.0}, {"high", 0.1}};
  EXPECT_THAT(ErrorOf(EnsembleJson({{"plant.q", u01}})),
              HasSubstr("uncertain.plant.q: the base scenario has no field plant.q (plant has: "
                        "type, mc, mp, l, g)"));
  EXPECT_THAT(
      ErrorOf(EnsembleJson({{"x0.2", u01}})),
      HasSubstr("uncertain.x0.2: the base scenario has no field x0.2 (x0 has: indices 0..1)"));
  EXPECT_THAT(ErrorOf(EnsembleJson({{"disturbance", u01}})),
              HasSubstr("uncertain.disturbance: disturbance is an object"));
  EXPECT_THAT(ErrorOf(EnsembleJson({{"x0.0", {{"dist", "uniform"}, {"low", 0.1}, {"high", 0.0}}}})),
              HasSubstr("uncertain.x0.0.low = 0.1 and high = 0 violate low <= high"));
  EXPECT_THAT(ErrorOf(EnsembleJson({{"x0.0", {{"dist", "gamma"}}}})),
              HasSubstr("uncertain.x0.0.dist = \"gamma\" is not one of: uniform"));
  EXPECT_THAT(
      ErrorOf(EnsembleJson({{"x0.0", {{"dist", "uniform"}, {"low", 0}, {"high", 1}, {"sd", 1}}}})),
      HasSubstr("uncertain.x0.0.sd is not a key of uniform (valid: dist, low, high)"));
  EXPECT_THAT(ErrorOf(EnsembleJson(
                  {{"disturbance.omega", {{"dist", "loguniform"}, {"low", 0}, {"high", 1}}}})),
              HasSubstr("uncertain.disturbance.omega.low = 0 violates low > 0 (loguniform)"));
  EXPECT_THAT(ErrorOf(EnsembleJson({{"x0.0", {{"dist", "normal"}, {"mean", 0}, {"sd", 0}}}})),
              HasSubstr("uncertain.x0.0.sd = 0 violates sd > 0"));
  EXPECT_THAT(
      ErrorOf(EnsembleJson({{"noise.seed", {{"dist", "integer"}, {"low", 0.5}, {"high", 3}}}})),
      HasSubstr("uncertain.noise.seed.low = 0.5 must be an integer"));
  EXPECT_THAT(ErrorOf(EnsembleJson({{"x0.0", {{"dist", "choice"}, {"values", Json::array()}}}})),
              HasSubstr("uncertain.x0.0.values must be a non-empty array"));
  // Leaving the domain: at the bounds, and an unclipped normal on a bounded field.
  EXPECT_THAT(ErrorOf(EnsembleJson({{"x0.0", {{"dist", "uniform"}, {"low", 0}, {"high", 2}}}})),
              HasSubstr("uncertain.x0.0: uniform at its high (2) leaves the scenario's domain: "
                        "scenario.x0[0] = 2 violates |x0[0]| < pi/2"));
  EXPECT_THAT(ErrorOf(EnsembleJson(
                  {{"metrics.arrival_band", {{"dist", "normal"}, {"mean", 1e-3}, {"sd", 1e-4}}}})),
              HasSubstr("uncertain.metrics.arrival_band: normal at its mean - 40 sd (unclipped "
                        "normal) (-0.003) leaves the scenario's domain"));
  EXPECT_THAT(ErrorOf(EnsembleJson({{"disturbance.omega", {{"dist", "seed"}}}})),
              HasSubstr("uncertain.disturbance.omega: seed draws a 64-bit unsigned integer; "
                        "disturbance.omega = 3.141592653589793 in the base scenario is not one"));
  EXPECT_THAT(ErrorOf(EnsembleJson({{"name", {{"dist", "uniform"}, {"low", 0}, {"high", 1}}}})),
              HasSubstr("uncertain.name: uniform at its low (0) leaves the scenario's domain: "
                        "scenario.name must be a string"));
  EXPECT_THAT(ErrorOf({{"base", "paper-4.1"}, {"uncertain", Json::object()}}),
              HasSubstr("uncertain must be a non-empty object"));
  EXPECT_THAT(ErrorOf({{"base", "paper-9"}, {"uncertain", {{"x0.0", u01}}}}),
              HasSubstr("scenario \"paper-9\" is neither a built-in"));
  EXPECT_THAT(ErrorOf({{"base", "paper-4.1"}, {"uncertain", {{"x0.0", u01}}}, {"seeds", 1}}),
              HasSubstr("seeds is not a known key of an ensemble (valid: base, uncertain, seed)"));
  EXPECT_THAT(ErrorOf({{"base", "paper-4.1"}, {"uncertain", {{"x0.0", u01}}}, {"seed", -1}}),
              HasSubstr("seed must be a non-negative 64-bit integer, got -1"));
  EXPECT_THAT(ErrorOf({{"base", {{"duration", -1}}}, {"uncertain", {{"x0.0", u01}}}}),
              HasSubstr("base: scenario.duration = -1 violates"));
}

TEST(ResultsEnsemble, SampleOutsideAJointDomainNamesTheIndex) {
  // Each parameter alone is valid at its extremes; together t0 can exceed the duration.
  const Ensemble e = EnsembleFromJson(
      EnsembleJson({{"duration", {{"dist", "choice"}, {"values", {1.0, 8.0}}}},
                    {"metrics.t0", {{"dist", "choice"}, {"values", {0.0, 2.0}}}}}));
  int failures = 0;
  for (std::uint64_t i = 0; i < 40; ++i) {
    try {
      (void)DrawSample(e, i);
    } catch (const InputError& err) {
      ++failures;
      EXPECT_THAT(err.what(), HasSubstr("ensemble sample " + std::to_string(i) + " (drawn "));
      EXPECT_THAT(err.what(), HasSubstr("scenario.metrics.t0 = 2 violates t0 < duration"));
    }
  }
  EXPECT_GT(failures, 0);
  EXPECT_LT(failures, 40);
}

}  // namespace
}  // namespace smctune

namespace smctune {
namespace {

// FNV-1a 64 (the published test vectors) and the ensemble's identity built on it: the compact
// dump, so whitespace does not change it and any value does.
TEST(ResultsEnsemble, ContentHashIsFnv1a64OfTheCompactJson) {
  EXPECT_EQ(Fnv1a64Hex(""), "cbf29ce484222325");
  EXPECT_EQ(Fnv1a64Hex("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(Fnv1a64Hex("foobar"), "85944171f73967e8");
  const Json a = Json::parse(R"({"base": "paper-4.1", "seed": 3})");
  const Json b = Json::parse("{\n  \"base\" :  \"paper-4.1\",\n  \"seed\": 3\n}");
  EXPECT_EQ(EnsembleContentHash(a), EnsembleContentHash(b));
  EXPECT_EQ(EnsembleContentHash(a), Fnv1a64Hex(R"({"base":"paper-4.1","seed":3})"));
  EXPECT_NE(EnsembleContentHash(a), EnsembleContentHash(Json::parse(R"({"base": "paper-4.1",
                                                                       "seed": 4})")));
}

}  // namespace
}  // namespace smctune
