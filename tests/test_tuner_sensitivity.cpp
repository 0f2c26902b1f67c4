// Sensitivity analysis (issue 12): local normalised sensitivities and Morris screening on
// functions with known answers, on a simulated case against a finer step, reproducibility by
// seed and thread count, and the command line (bad input exits 2 and creates nothing).
// Over the ~400-line guide: the math, the simulated cases and the CLI are one feature's tests.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "cli/cli_sensitivity.hpp"
#include "cli_test_util.hpp"
#include "core/math.hpp"
#include "core/scenario.hpp"
#include "objectives/sensitivity_math.hpp"
#include "results/json_io.hpp"
#include "results/sensitivity_report.hpp"
#include "tuner/sensitivity.hpp"
#include "tuner/tuning_problem.hpp"

namespace smctune {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

PointValue Ok(std::vector<double> v) { return {true, "", std::move(v)}; }

// ------------------------------------------------------------------------------------------
// Local sensitivities on known functions

TEST(SensitivityLocal, PowerLawGivesTheExponentsExactly) {
  // m1 = 3 theta1^2 theta2^-0.5, m2 = theta1^-1 theta2^3: ln m is linear in ln theta, so every
  // stencil is exact up to rounding (ln m ~ 1, rounding 1e-16, divided by h = 0.01: 1e-14).
  const LocalDesign d = MakeLocalDesign({{"t1", 1.7, 1.0, {}}, {"t2", 0.3, 1.0, {}}});
  const LocalResult r = ComputeLocal(d, [](const std::vector<double>& t) {
    return Ok({3 * t[0] * t[0] / std::sqrt(t[1]), std::pow(t[1], 3) / t[0]});
  });
  const double want[2][2] = {{2.0, -1.0}, {-0.5, 3.0}};
  for (int a = 0; a < 2; ++a)
    for (int o = 0; o < 2; ++o) {
      const LocalEntry& e = r.entries[a][o];
      ASSERT_EQ(e.outcome, LocalOutcome::kOk);
      EXPECT_NEAR(e.s_h, want[a][o], 1e-12);
      EXPECT_NEAR(e.s_h2, want[a][o], 1e-12);
      EXPECT_LT(e.error, 1e-12);
    }
  EXPECT_EQ(d.stencils[0], Stencil::kCentral);
  EXPECT_EQ(d.points.size(), 1u + 2 * 4);  // base + 4 points per parameter
  EXPECT_DOUBLE_EQ(r.base[0], 3 * 1.7 * 1.7 / std::sqrt(0.3));
}

TEST(SensitivityLocal, SmoothFunctionErrorEstimateBoundsTheTrueError) {
  // m = exp(sin(ln theta)): S = cos(ln theta). Central differences err by S''' h^2 / 6, so the
  // error of S(h/2) is ~1/3 of |S(h) - S(h/2)|: the estimate must bound it, and both must be
  // of the order h^2.
  for (double theta : {0.5, 2.0, 7.0}) {
    const LocalDesign d = MakeLocalDesign({{"t", theta, 1.0, {}}}, 0.1);
    const LocalResult r = ComputeLocal(
        d, [](const std::vector<double>& t) { return Ok({std::exp(std::sin(std::log(t[0])))}); });
    const LocalEntry& e = r.entries[0][0];
    const double exact = std::cos(std::log(theta));
    EXPECT_LE(std::abs(e.s_h2 - exact), e.error) << theta;
    EXPECT_NEAR(std::abs(e.s_h2 - exact), e.error / 3, 0.2 * e.error / 3 + 1e-12) << theta;
    EXPECT_LT(e.error, 0.1 * 0.1);
  }
}

TEST(SensitivityLocal, ZeroValueUsesTheSemiElasticityOverTheRange) {
  // theta = 0 (e.g. r1 = 0 on a linear scale): d ln m / d (theta / R) = c R for m = exp(c theta).
  const double c = 0.7, R = 20.0;
  const LocalDesign d = MakeLocalDesign({{"r1", 0.0, R, {}}});
  EXPECT_EQ(d.axes[0].kind(), LocalKind::kSemiElasticity);
  EXPECT_DOUBLE_EQ(d.points[2].theta, d.step * R);  // +h of the central stencil, in units of R
  const LocalResult r =
      ComputeLocal(d, [&](const std::vector<double>& t) { return Ok({std::exp(c * t[0])}); });
  EXPECT_NEAR(r.entries[0][0].s_h2, c * R, 1e-9);
  EXPECT_NEAR(r.entries[0][0].s_h, c * R, 1e-9);
}

TEST(SensitivityLocal, DomainEdgeTakesAOneSidedStencil) {
  // Domain 0 < theta < 1 at theta = 0.99: +h leaves it, so the backward stencil (exact on a
  // power law, like the central one).
  auto below_one = [](double v) { return v > 0.0 && v < 1.0; };
  const LocalDesign d = MakeLocalDesign({{"c2", 0.99, 0.9, below_one}});
  ASSERT_EQ(d.stencils[0], Stencil::kBackward);
  for (const LocalPoint& p : d.points)
    if (&p != &d.points[0]) {
      EXPECT_TRUE(below_one(p.theta)) << p.theta;
    }
  const LocalResult r =
      ComputeLocal(d, [](const std::vector<double>& t) { return Ok({std::pow(t[0], -1.5)}); });
  EXPECT_NEAR(r.entries[0][0].s_h2, -1.5, 1e-10);
  EXPECT_NEAR(r.entries[0][0].s_h, -1.5, 1e-10);
  // theta = 1.01 with theta > 1 (c3): -h leaves the domain -> forward.
  const LocalDesign f = MakeLocalDesign({{"c3", 1.01, 2.0, [](double v) { return v > 1.0; }}});
  EXPECT_EQ(f.stencils[0], Stencil::kForward);
  const LocalResult rf =
      ComputeLocal(f, [](const std::vector<double>& t) { return Ok({std::pow(t[0], 2.5)}); });
  EXPECT_NEAR(rf.entries[0][0].s_h2, 2.5, 1e-10);
  // No stencil fits: named.
  try {
    MakeLocalDesign({{"q", 1.0001, 1.0, [](double v) { return v > 1.0 && v < 1.0002; }}});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("parameter q = 1.0001: no stencil of step 0.04"));
  }
}

TEST(SensitivityLocal, FailuresAndNonPositiveValuesAreTypedNeverNaN) {
  const LocalDesign d = MakeLocalDesign({{"a", 1.0, 1.0, {}}, {"b", 1.0, 1.0, {}}});
  const LocalResult r = ComputeLocal(d, [](const std::vector<double>& t) {
    if (t[0] > 1.0) return PointValue{false, "diverged", {}};
    return Ok({t[1], t[1] - 1.0});  // output 1 is 0 at the base
  });
  EXPECT_EQ(r.entries[0][0].outcome, LocalOutcome::kFailed);
  EXPECT_THAT(r.entries[0][0].failure, HasSubstr("diverged at a = "));
  EXPECT_EQ(r.entries[1][0].outcome, LocalOutcome::kOk);
  EXPECT_NEAR(r.entries[1][0].s_h2, 1.0, 1e-12);
  EXPECT_EQ(r.entries[1][1].outcome, LocalOutcome::kNonPositive);
  EXPECT_THAT(r.entries[1][1].failure, HasSubstr("base value 0 <= 0"));
  // A failing base is an error, not a table of failures.
  EXPECT_THROW(ComputeLocal(d,
                            [](const std::vector<double>&) {
                              return PointValue{false, "fell_over", {}};
                            }),
               InputError);
  EXPECT_THROW(MakeLocalDesign({{"a", 1.0, 1.0, {}}}, 0.0), InputError);
  EXPECT_THROW(MakeLocalDesign({{"a", 1.0, 0.0, {}}}), InputError);
}

// ------------------------------------------------------------------------------------------
// Morris screening on known functions

TEST(SensitivityMorris, DesignIsOnTheGridAndMovesOneCoordinateByDelta) {
  const MorrisOptions o{12, 4, 7};
  const MorrisDesign d = MakeMorrisDesign(5, o);
  ASSERT_EQ(d.points.size(), 12u * 6u);
  EXPECT_DOUBLE_EQ(o.delta(), 2.0 / 3.0);
  for (const auto& x : d.points)
    for (double v : x) {
      EXPECT_GE(v, 0.0);
      EXPECT_LE(v, 1.0);
      EXPECT_NEAR(v * 3, std::round(v * 3), 1e-12);  // on the levels 0, 1/3, 2/3, 1
    }
  for (std::size_t t = 0; t < 12; ++t) {
    std::set<std::size_t> seen(d.order[t].begin(), d.order[t].end());
    EXPECT_EQ(seen.size(), 5u);  // a permutation
    for (std::size_t j = 0; j < 5; ++j) {
      const auto& a = d.points[t * 6 + j];
      const auto& b = d.points[t * 6 + j + 1];
      for (std::size_t i = 0; i < 5; ++i)
        if (i == d.order[t][j])
          EXPECT_NEAR(b[i] - a[i], d.direction[t][i] * o.delta(), 1e-12);
        else
          EXPECT_EQ(b[i], a[i]);
    }
  }
}

TEST(SensitivityMorris, LinearFunctionGivesCoefficientTimesRangeAndZeroSigma) {
  // f = 2 theta1 + 0 theta2 - 5 theta3, theta1 in [1, 3], theta2 in [0, 10] (inert), theta3 in
  // [-1, 1], linear scales theta = lo + u (hi - lo): EE_i = c_i (hi_i - lo_i) for every step.
  const double lo[3] = {1, 0, -1}, hi[3] = {3, 10, 1}, c[3] = {2, 0, -5};
  const MorrisDesign d = MakeMorrisDesign(3, {10, 4, 1});
  const MorrisResult r = ComputeMorris(d, 1, [&](const std::vector<double>& u) {
    double f = 0.0;
    for (int i = 0; i < 3; ++i) f += c[i] * (lo[i] + u[i] * (hi[i] - lo[i]));
    return Ok({f});
  });
  for (int i = 0; i < 3; ++i) {
    const MorrisEntry& e = r.entries[i][0];
    EXPECT_EQ(e.effects, 10);
    EXPECT_NEAR(e.mu_star, std::abs(c[i]) * (hi[i] - lo[i]), 1e-12);
    EXPECT_NEAR(e.mu, c[i] * (hi[i] - lo[i]), 1e-12);
    ASSERT_TRUE(e.sigma.has_value());
    EXPECT_LT(*e.sigma, 1e-12);
  }
  EXPECT_EQ(r.entries[1][0].mu_star, 0.0);  // inert: exactly zero
  EXPECT_EQ(r.failed_points, 0);
}

TEST(SensitivityMorris, InteractionGivesSigmaAndFailuresDropTheirEffects) {
  // f = u1 u2: EE_1 = u2 at the step, which takes two values over the levels -> sigma > 0.
  const MorrisDesign d = MakeMorrisDesign(2, {20, 4, 3});
  const MorrisResult r =
      ComputeMorris(d, 1, [](const std::vector<double>& u) { return Ok({u[0] * u[1]}); });
  EXPECT_GT(*r.entries[0][0].sigma, 0.1);
  // Points with u1 > 0.9 fail: the effects touching them are dropped and counted.
  const MorrisResult rf = ComputeMorris(d, 1, [](const std::vector<double>& u) {
    return u[0] > 0.9 ? PointValue{false, "diverged", {}} : Ok({u[0] + u[1]});
  });
  EXPECT_GT(rf.failed_points, 0);
  EXPECT_EQ(rf.failures, std::vector<std::string>{"diverged"});
  EXPECT_LT(rf.entries[0][0].effects + rf.entries[1][0].effects, 40);
  EXPECT_NEAR(rf.entries[1][0].mu_star, 1.0, 1e-12);  // the surviving effects are exact
}

TEST(SensitivityMorris, SameSeedSameDesignOtherSeedOtherDesign) {
  const MorrisDesign a = MakeMorrisDesign(6, {10, 4, 42});
  const MorrisDesign b = MakeMorrisDesign(6, {10, 4, 42});
  const MorrisDesign c = MakeMorrisDesign(6, {10, 4, 43});
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.order, b.order);
  EXPECT_NE(a.points, c.points);
  std::string err;
  EXPECT_FALSE((MorrisOptions{10, 3, 1}.IsValid(&err)));
  EXPECT_EQ(err, "morris levels = 3 violates 2 <= levels <= 100, levels even");
  EXPECT_FALSE((MorrisOptions{1, 4, 1}.IsValid(&err)));
  EXPECT_EQ(err, "morris trajectories = 1 violates 2 <= trajectories <= 1000");
}

// ------------------------------------------------------------------------------------------
// Simulated cases

SimulationTuningProblem PaperProblem(const std::vector<std::string>& free, double duration) {
  std::vector<FreeParameter> fp;
  for (const std::string& n : free) fp.push_back(ParameterSpace::DefaultBounds(n));
  Scenario sc = BuiltinScenario("paper-4.1");
  sc.duration = duration;
  CostSpec cost;
  cost.terms = ParseObjective("iae=1,effort=1,tv_u=1");
  TuningSetup setup{ParameterSpace(PaperPreset(PaperController::kRbfdospnftsm), fp),
                    {sc},
                    SimOptions{},
                    cost,
                    0.5,
                    1,
                    1e3,
                    {}};
  return SimulationTuningProblem(std::move(setup));
}

TEST(SensitivitySimulated, AgreesWithAFinerStepWithinTheErrorEstimates) {
  // RBFDOSPNFTSM on the full 8 s paper-4.1, default step h against h/4. iae is smooth in the
  // gains: the finer value must agree within the coarse estimate e = |S(h) - S(h/2)| alone
  // (the O(h^2) error of S(h/2) is ~e/3 and shrinks 16-fold at h/4), to 1e-4. For every metric,
  // including tv_u whose jitter makes e the order of the error rather than a bound (its
  // estimates grow as h shrinks, objectives/sensitivity_math.hpp), the two values must differ
  // by at most twice the sum of their estimates (measured worst: 1.004 times the sum, alpha2 on
  // tv_u), plus 1e-3 for the last digits of a slope of order 1.
  const SimulationTuningProblem p = PaperProblem({"k3", "alpha2", "observer.R", "c2"}, 8.0);
  SensitivityOptions o;
  o.morris = false;
  const auto ev = MakeBatchEvaluator(2);
  const SensitivityStudy coarse = RunSensitivity(p, o, *ev);
  o.step = kDefaultLocalStep / 4;
  const SensitivityStudy fine = RunSensitivity(p, o, *ev);
  for (std::size_t a = 0; a < coarse.parameters.size(); ++a)
    for (std::size_t m = 0; m < coarse.outputs.size(); ++m) {
      const LocalEntry& c = coarse.local.entries[a][m];
      const LocalEntry& f = fine.local.entries[a][m];
      ASSERT_EQ(c.outcome, LocalOutcome::kOk) << c.failure;
      ASSERT_EQ(f.outcome, LocalOutcome::kOk) << f.failure;
      const std::string what = coarse.parameters[a].name + " / " + coarse.outputs[m].label;
      EXPECT_LE(std::abs(c.s_h2 - f.s_h2), 2 * (c.error + f.error) + 1e-3)
          << what << ": " << c.s_h2 << " vs " << f.s_h2;
      if (coarse.outputs[m].metric == "iae") {
        EXPECT_LE(std::abs(c.s_h2 - f.s_h2), c.error + 1e-4) << what;
      }
    }
  // k3 lowers iae (-0.98 measured): the sign and size of the main effect, not just consistency.
  EXPECT_NEAR(coarse.local.entries[0][0].s_h2, -0.98, 0.01);
  EXPECT_EQ(coarse.simulations, 1 + 4 * 4);
}

TEST(SensitivitySimulated, ResultDoesNotDependOnTheThreadCount) {
  const SimulationTuningProblem p = PaperProblem({"k3", "k4", "gamma"}, 1.0);
  SensitivityOptions o;
  o.morris_options = {3, 4, 5};
  const SensitivityStudy one = RunSensitivity(p, o, *MakeBatchEvaluator(1));
  const SensitivityStudy two = RunSensitivity(p, o, *MakeBatchEvaluator(2));
  EXPECT_EQ(SensitivityJson(one).dump(), SensitivityJson(two).dump());
  // gamma is perturbed as gamma - q_over_p (> 0 at every point).
  EXPECT_TRUE(one.parameters[2].offset);
  EXPECT_EQ(one.parameters[2].searched,
            one.parameters[2].value - p.setup().space.base().surface.q_over_p);
  EXPECT_GT(one.parameters[2].searched, 0.0);
  EXPECT_EQ(one.simulations, 1 + 3 * 4 + 3 * 4);
  EXPECT_EQ(SensitivityJson(one)["ranking"].size(), 3u);
}

// ------------------------------------------------------------------------------------------
// Command line

using Cmd = cli_test::CmdResult;

Cmd SmctuneRun(const std::string& args, const fs::path& tmp) {
  return cli_test::Smctune(args, tmp);
}

class SensitivityCli : public cli_test::TempDirTest {
 protected:
  SensitivityCli() : TempDirTest("smctune_sens_") {}
  void SetUp() override {
    TempDirTest::SetUp();
    Write("short.json", R"({"name": "short-4.1", "duration": 0.5})");
  }
  std::string Base() const {
    return "sensitivity --gains " + std::string(SMCTUNE_SOURCE_DIR) +
           "/results/gains/rbfdospnftsm-paper-4.1.json --scenario " +
           (tmp_ / "short.json").string();
  }
};

TEST_F(SensitivityCli, BadInputExitsTwoWithOneLineAndCreatesNothing) {
  const std::string out = (tmp_ / "out").string();
  const std::string b = Base() + " --out " + out;
  auto bad = [&](const std::string& args, const std::string& needle) {
    const Cmd r = SmctuneRun(args, tmp_);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr(needle)) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
    EXPECT_FALSE(fs::exists(out + ".partial")) << args;
  };
  bad(b + " --objectives iae,bogus", "objectives: \"bogus\" is not one of: ise, iae");
  bad(b + " --objectives iae,iae", "objectives: iae is given twice");
  bad(b + " --morris-levels 3", "morris levels = 3 violates 2 <= levels <= 100, levels even");
  bad(b + " --morris-trajectories 1", "morris trajectories = 1 violates 2 <= trajectories");
  bad(b + " --step 0", "step = 0 violates 0 < step <= 0.5");
  bad(b + " --threads 0", "threads = 0 violates 1 <= threads <= 256");
  bad(b + " --seed -1", "--seed");
  bad("sensitivity --gains nowhere.json --out " + out, "nowhere.json");
  bad("sensitivity --out " + out, "--gains is required");
  bad(b + " --scenario nowhere.json", "scenario \"nowhere.json\"");
  // An occupied --out is refused without --force.
  fs::create_directories(out);
  std::ofstream(out + "/x") << "x";
  const Cmd r = SmctuneRun(b, tmp_);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("is not empty: pass --force to replace it"));
}

TEST_F(SensitivityCli, WritesTheStudyAndTheSameSeedGivesTheSameNumbers) {
  const std::string a = (tmp_ / "a").string(), b = (tmp_ / "b").string();
  const std::string opts = " --morris-trajectories 2 --seed 3";
  const Cmd ra = SmctuneRun(Base() + opts + " --threads 1 --out " + a, tmp_);
  ASSERT_EQ(ra.code, 0) << ra.err;
  const Cmd rb = SmctuneRun(Base() + opts + " --threads 2 --out " + b, tmp_);
  ASSERT_EQ(rb.code, 0) << rb.err;
  EXPECT_THAT(ra.out, HasSubstr("## Verdict"));
  EXPECT_THAT(ra.out, HasSubstr("wall time"));
  for (const char* f : {"sensitivity.json", "report.md", "plots/local_iae.gp",
                        "plots/local_iae.dat", "plots/morris_tv_u.gp"})
    EXPECT_TRUE(fs::exists(a + "/" + std::string(f))) << f;
  EXPECT_FALSE(fs::exists(a + ".partial"));
  Json ja = ReadJsonFile(a + "/sensitivity.json"), jb = ReadJsonFile(b + "/sensitivity.json");
  ja.erase("provenance");
  jb.erase("provenance");
  EXPECT_EQ(ja.dump(), jb.dump());
  // The set's recorded free list: the 12 parameters of its tune.
  EXPECT_EQ(ja["parameters"].size(), 12u);
  EXPECT_EQ(ja["morris"]["points"], 2 * 13);
  // report.md is rendered from the JSON: verdict first, then the local table.
  std::ifstream in(a + "/report.md");
  std::stringstream md;
  md << in.rdbuf();
  EXPECT_EQ(md.str(), SensitivityReportMarkdown(ReadJsonFile(a + "/sensitivity.json")));
  EXPECT_LT(md.str().find("## Verdict"), md.str().find("## Local sensitivities"));
  // Rankings on fewer than half the r = 2 requested effects (failed points on these bounds
  // leave some parameters none) are warned of on stderr, one line per parameter, as listed.
  std::vector<std::string> expected;
  for (const Json& par : ja["parameters"]) {
    long fewest = 2;
    for (const Json& e : ja["morris"]["entries"])
      if (e["parameter"] == par["name"]) fewest = std::min(fewest, e["effects_log"].get<long>());
    if (fewest < 1) expected.push_back(par["name"].get<std::string>());
  }
  ASSERT_FALSE(expected.empty()) << "seed 3 on these bounds leaves some parameter no effect";
  const std::vector<std::string> warned = MorrisThinWarnings(ja);
  ASSERT_EQ(warned.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(warned[i], "the Morris ranking of " + expected[i] +
                             " rests on 0 of 2 elementary effects (fewer than half: failed points "
                             "drop the effects they end or start)");
    EXPECT_THAT(ra.err, HasSubstr("[sensitivity] warning: " + warned[i] + "\n"));
  }
  // Half (1 of 2) is enough; with every effect there is no warning at all.
  Json thin = ja;
  for (Json& e : thin["morris"]["entries"]) e["effects_log"] = 1;
  EXPECT_TRUE(MorrisThinWarnings(thin).empty());
  EXPECT_THAT(SensitivityReportMarkdown(thin), Not(HasSubstr("**Warning**")));
  const std::string p0 = thin["parameters"][0]["name"].get<std::string>();
  for (Json& e : thin["morris"]["entries"])
    if (e["parameter"] == p0) e["effects_log"] = 0;
  ASSERT_EQ(MorrisThinWarnings(thin).size(), 1u);
  const std::string tmd = SensitivityReportMarkdown(thin);
  EXPECT_LT(tmd.find("**Warning**: the Morris ranking of " + p0 + " rests on 0 of 2"),
            tmd.find("## Local"));
  // --force replaces the study.
  EXPECT_EQ(SmctuneRun(Base() + opts + " --no-morris --force --out " + a, tmp_).code, 0);
  EXPECT_TRUE(ReadJsonFile(a + "/sensitivity.json")["morris"].is_null());
}

TEST_F(SensitivityCli, CompareRendersTheLocalTableOfEachSet) {
  // A set whose recorded free list is malformed: compare still runs, its section says why.
  const std::string bad = (tmp_ / "bad-annotation.json").string();
  std::ofstream(bad) << R"({"controller": "RBFDOSPNFTSM", "tuning": {"free_parameters": 3}})";
  const std::string why = "tuning.free_parameters must be a non-empty array";
  const Cmd rb =
      SmctuneRun("sensitivity --gains " + bad + " --out " + (tmp_ / "never").string(), tmp_);
  EXPECT_EQ(rb.code, 2);
  EXPECT_THAT(rb.err, HasSubstr(why));
  EXPECT_FALSE(fs::exists(tmp_ / "never"));
  const std::string out = (tmp_ / "cmp").string();
  const Cmd r =
      SmctuneRun("compare --gains " + std::string(SMCTUNE_SOURCE_DIR) +
                     "/results/gains/rbfdospnftsm-paper-4.1.json --gains " + bad + " --scenario " +
                     (tmp_ / "short.json").string() + " --sensitivity --out " + out,
                 tmp_);
  ASSERT_LE(r.code, 1) << r.err;  // 1 only if gnuplot failed on a figure
  std::ifstream in(out + "/report.md");
  std::stringstream md;
  md << in.rdbuf();
  EXPECT_THAT(md.str(), HasSubstr("## Local sensitivities on " + (tmp_ / "short.json").string()));
  EXPECT_THAT(md.str(), HasSubstr("### paper (RBFDOSPNFTSM)"));
  EXPECT_THAT(md.str(), HasSubstr("| k3 = "));
  const Json j = ReadJsonFile(out + "/comparison.json");
  EXPECT_EQ(j["sensitivity"]["sets"].size(), 3u);
  EXPECT_THAT(md.str(), HasSubstr("not computed: " + bad + ": " + why));
}

}  // namespace
}  // namespace smctune
