// Pareto fronts (tuner/pareto.hpp, results/pareto.hpp, cli/cli_pareto.hpp): dominance,
// hypervolume and knee on hand-made fronts with known answers, a tiny deterministic run (same
// seed same front, any thread count), replay of every front point through `simulate`, --pick,
// and bad input by message with exit code 2 and nothing created.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/cli_pareto.hpp"
#include "cli_test_util.hpp"
#include "results/json_io.hpp"
#include "results/pareto.hpp"
#include "results/run_io.hpp"
#include "tuner/pareto.hpp"
#include "tuner/tuning_problem.hpp"

#ifndef SMCTUNE_EXE
#error "SMCTUNE_EXE must name the smctune executable"
#endif

namespace smctune {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST(TunerPareto, DominanceIsStrictInOneAndWeakInAll) {
  EXPECT_TRUE(Dominates({1.0, 2.0}, {1.0, 3.0}));
  EXPECT_TRUE(Dominates({0.5, 0.5, 0.5}, {1.0, 1.0, 1.0}));
  EXPECT_FALSE(Dominates({1.0, 2.0}, {1.0, 2.0}));  // equal: neither dominates
  EXPECT_FALSE(Dominates({1.0, 3.0}, {2.0, 1.0}));  // incomparable, both ways
  EXPECT_FALSE(Dominates({2.0, 1.0}, {1.0, 3.0}));
  EXPECT_FALSE(Dominates({0.9, 1.0, 1.1}, {1.0, 1.0, 1.0}));
  // Non-dominated set: (3,3) is dominated by (2,2); the repeated (1,4) enters once (the first).
  const std::vector<std::vector<double>> f = {{1, 4}, {2, 2}, {3, 3}, {1, 4}, {4, 1}};
  EXPECT_EQ(NonDominated(f), (std::vector<std::size_t>{0, 1, 4}));
}

TEST(TunerPareto, HypervolumeOfA2dFrontByHand) {
  // Boxes to (1.1, 1.1): (0.5,1.0) gives 0.6 x 0.1, (1.0,0.5) gives 0.1 x 0.6, overlap 0.1 x 0.1:
  // 0.06 + 0.06 - 0.01 = 0.11. (1.2, 0.1) lies outside the reference box and adds nothing.
  long used = -1;
  EXPECT_NEAR(Hypervolume({{0.5, 1.0}, {1.0, 0.5}, {1.2, 0.1}}, {1.1, 1.1}, &used), 0.11, 1e-15);
  EXPECT_EQ(used, 2);
  // The paper's point alone: 0.1^2; a 3-D point at 0.5: 0.6^3.
  EXPECT_NEAR(Hypervolume({{1.0, 1.0}}, {1.1, 1.1}), 0.01, 1e-16);
  EXPECT_NEAR(Hypervolume({{0.5, 0.5, 0.5}}, {1.1, 1.1, 1.1}), 0.216, 1e-15);
  EXPECT_EQ(Hypervolume({{1.2, 0.1}}, {1.1, 1.1}, &used), 0.0);
  EXPECT_EQ(used, 0);
}

TEST(TunerPareto, KneeOfHandMadeFronts) {
  // 2-D: extremes (0,1) and (1,0), line x + y = 1; (0.2,0.2) is at (1 - 0.4)/sqrt(2) from it,
  // (0.5,0.1) at (1 - 0.6)/sqrt(2).
  KneeResult k = FindKnee({{0.5, 0.1}, {0.0, 1.0}, {0.2, 0.2}, {1.0, 0.0}});
  ASSERT_TRUE(k.index);
  EXPECT_EQ(*k.index, 2u);
  EXPECT_EQ(k.method, "hyperplane");
  EXPECT_NEAR(k.distance, 0.6 / std::sqrt(2.0), 1e-15);
  // 3-D: plane x + y + z = 1 through the unit extremes; (0.2,0.2,0.2) at 0.4/sqrt(3),
  // (0.1,0.3,0.3) at 0.3/sqrt(3).
  k = FindKnee({{0.1, 0.3, 0.3}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, 0.2}, {0, 0, 1}});
  ASSERT_TRUE(k.index);
  EXPECT_EQ(k.method, "hyperplane");
  EXPECT_EQ(*k.index, 3u);
  EXPECT_NEAR(k.distance, 0.4 / std::sqrt(3.0), 1e-15);
  // A straight front: every point on the line, the largest distance is 0 (to rounding).
  k = FindKnee({{0.5, 0.5}, {0.0, 1.0}, {1.0, 0.0}});
  ASSERT_TRUE(k.index);
  EXPECT_EQ(k.method, "hyperplane");
  EXPECT_NEAR(k.distance, 0.0, 1e-15);
}

TEST(TunerPareto, KneeDegenerateCases) {
  KneeResult k = FindKnee({});
  EXPECT_FALSE(k.index);
  EXPECT_EQ(k.method, "none");
  k = FindKnee({{0.7, 0.9}});
  EXPECT_EQ(*k.index, 0u);
  EXPECT_EQ(k.method, "single");
  // 3 objectives, 2 points: point 1 is the extreme of objectives 1 and 2, so no plane; the
  // nearest to the ideal point (0,0,0) in range-scaled objectives: point 0 at sqrt(2), point 1
  // at 1.
  k = FindKnee({{0.0, 1.0, 1.0}, {1.0, 0.0, 0.0}});
  EXPECT_EQ(k.method, "ideal-distance");
  EXPECT_EQ(*k.index, 1u);
  EXPECT_NEAR(k.distance, 1.0, 1e-15);
}

TEST(TunerPareto, BadOptionsAndObjectivesByMessage) {
  EXPECT_THAT([] { ParseParetoObjectives("iae,foo"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("\"foo\" is not a metric")));
  EXPECT_THAT([] { ParseParetoObjectives("iae"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("at least 2")));
  EXPECT_THAT([] { ParseParetoObjectives("iae,iae"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("iae twice")));
  ParetoOptions o;
  std::string err;
  o.algorithm = "pagmo:cmaes";
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_THAT(err, HasSubstr("pagmo:nsga2"));
  o = ParetoOptions{};
  o.population = 10;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_THAT(err, HasSubstr("multiple of 4"));
  o = ParetoOptions{};
  o.budget = 100;
  o.population = 64;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_THAT(err, HasSubstr("budget >= 2 x population"));
  o = ParetoOptions{};
  EXPECT_EQ(o.Population(), 56);  // ceil(sqrt(3000)) = 55 -> 56
  o.budget = 48;
  EXPECT_EQ(o.Population(), 8);
}

// A tiny problem: RBFDOSPNFTSM on paper-4.1 shortened to 0.5 s.
ParetoArgs TinyArgs() {
  ParetoArgs a;
  a.problem.scenarios = {"paper-4.1"};
  a.problem.run.duration = 0.5;
  a.budget = 48;
  a.seed = 3;
  return a;
}

TEST(TunerPareto, TinyRunIsDeterministicAndIndependentOfThreads) {
  ParetoArgs a = TinyArgs();
  const SimulationTuningProblem problem = MakeParetoProblem(a);
  a.threads = 1;
  const ParetoFront f1 = RunPareto(problem, MakeParetoOptions(a));
  a.threads = 2;
  const ParetoFront f2 = RunPareto(problem, MakeParetoOptions(a));
  const ParetoFront f3 = RunPareto(problem, MakeParetoOptions(a));
  EXPECT_EQ(f1.run.evaluations, 48);  // 8 initial + 5 generations of 8
  EXPECT_EQ(f1.run.generations, 5);
  ASSERT_FALSE(f1.points.empty());
  for (const ParetoFront* g : {&f2, &f3}) {
    ASSERT_EQ(g->points.size(), f1.points.size());
    for (std::size_t i = 0; i < f1.points.size(); ++i) {
      EXPECT_EQ(g->points[i].evaluation, f1.points[i].evaluation);
      EXPECT_EQ(g->points[i].ratio, f1.points[i].ratio);  // bit for bit
      EXPECT_EQ(g->points[i].free_values, f1.points[i].free_values);
    }
    EXPECT_EQ(g->hypervolume, f1.hypervolume);
    EXPECT_EQ(g->knee, f1.knee);
  }
  // A different seed searches elsewhere.
  a.seed = 4;
  const ParetoFront f4 = RunPareto(problem, MakeParetoOptions(a));
  EXPECT_NE(ParetoFrontCsv(f4), ParetoFrontCsv(f1));
  // Every point is feasible and non-dominated; the paper's gains (evaluation 0) are ratio 1.
  for (const ParetoPoint& p : f1.points) {
    for (const ParetoConstraintValue& c : p.constraints) EXPECT_LE(c.g, kConstraintTol);
    for (const ParetoPoint& q : f1.points) EXPECT_FALSE(Dominates(q.ratio, p.ratio));
    EXPECT_EQ(p.dominates_paper, Dominates(p.ratio, std::vector<double>(3, 1.0)));
  }
  // The knee lies in the reference box when any point does (tuner/pareto.hpp).
  bool any_in_box = false;
  for (const ParetoPoint& p : f1.points)
    any_in_box = any_in_box || *std::max_element(p.ratio.begin(), p.ratio.end()) < 1.1;
  EXPECT_EQ(f1.knee_region, any_in_box ? "reference box" : "whole front");
  ASSERT_TRUE(f1.knee);
  if (any_in_box) {
    for (double r : f1.points[*f1.knee].ratio) EXPECT_LT(r, 1.1);
  }
  EXPECT_EQ(f1.objectives, (std::vector<std::string>{"iae", "effort", "tv_u"}));
  EXPECT_EQ(f1.constraints, (std::vector<std::string>{ParseConstraint("u_max<=50").ToString()}));
}

using cli_test::CmdResult;
using cli_test::Slurp;

class ParetoCli : public cli_test::TempDirTest {
 protected:
  ParetoCli() : TempDirTest("smctune_pareto_") {}
  CmdResult Run(const std::string& args) { return cli_test::Smctune(args, tmp_); }
  void ExpectBadInput(const std::string& args, const std::string& needle, const fs::path& out) {
    const CmdResult r = Run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr(needle)) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
    EXPECT_FALSE(fs::exists(out.string() + ".partial")) << args;
  }
};

TEST_F(ParetoCli, FrontPointsReplayWithSimulateAndPickWritesAGainSet) {
  const std::string dir = (tmp_ / "front").string();
  const CmdResult r =
      Run("pareto --scenario paper-4.1 --duration 0.5 --budget 48 --seed 3 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("**Verdict.**"));
  for (const char* f : {"front.json", "front.csv", "report.md", "plots/front.dat",
                        "plots/front_iae_vs_effort.gp", "plots/gains_parallel.gp"})
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  EXPECT_EQ(Slurp(dir + "/report.md").rfind("# Pareto front: iae, effort, tv_u\n\n**Verdict.**", 0),
            0u);
  const Json front = ParseJsonText(Slurp(dir + "/front.json"), "front.json");
  const Json& points = front.at("points");
  ASSERT_GE(points.size(), 1u);
  EXPECT_EQ(Slurp(dir + "/front.csv").substr(0, 26), "index,iae,effort,tv_u,gain");
  // Every point replays: its gain set through `simulate` gives its raw metrics to 1e-12.
  for (std::size_t i = 0; i < points.size(); ++i) {
    const fs::path g = tmp_ / ("p" + std::to_string(i) + ".json");
    std::ofstream(g) << points[i].at("gains").dump(2);
    const std::string sim = (tmp_ / ("sim" + std::to_string(i))).string();
    const CmdResult s =
        Run("simulate --gains " + g.string() + " --scenario paper-4.1 --duration 0.5 --out " + sim);
    ASSERT_EQ(s.code, 0) << s.err;
    const Json summary = ParseJsonText(Slurp(sim + "/summary.json"), "summary.json");
    for (const char* m : {"iae", "effort", "tv_u"}) {
      const double want = points[i].at("raw").at(m).get<double>();
      EXPECT_NEAR(summary.at("metrics").at(m).get<double>(), want, 1e-12 * std::abs(want))
          << "point " << i << " " << m;
    }
  }
  // --pick knee writes the knee's gain set, which loads as the same gains.
  const std::string picked = (tmp_ / "picked").string();
  const CmdResult p = Run("pareto --pick knee --from " + dir + " --out " + picked);
  ASSERT_EQ(p.code, 0) << p.err;
  const std::size_t knee = front.at("knee").at("index").get<std::size_t>();
  const ControllerConfig c = LoadGainSetFile(picked + "/gains.json");
  EXPECT_EQ(GainSetToJson(c), points[knee].at("gains"));
  const Json pj = ParseJsonText(Slurp(picked + "/gains.json"), "gains.json");
  EXPECT_EQ(pj.at("tuning").at("pareto").at("index").get<std::size_t>(), knee);
  // Bad --pick: by message, exit 2, nothing created.
  const fs::path none = tmp_ / "none";
  ExpectBadInput("pareto --pick middle --from " + dir + " --out " + none.string(),
                 "must read knee or index:I", none);
  ExpectBadInput("pareto --pick index:" + std::to_string(points.size()) + " --from " + dir +
                     " --out " + none.string(),
                 "has " + std::to_string(points.size()) + " points", none);
  ExpectBadInput(
      "pareto --pick knee --from " + (tmp_ / "missing").string() + " --out " + none.string(),
      "cannot open", none);
  ExpectBadInput("pareto --pick knee --out " + none.string(), "--pick needs --from", none);
  // A non-empty --out is refused without --force (the front is left as it was).
  const CmdResult again = Run("pareto --pick knee --from " + dir + " --out " + dir);
  EXPECT_EQ(again.code, 2);
  EXPECT_THAT(again.err, HasSubstr("is not empty: pass --force to replace it"));
  EXPECT_TRUE(fs::exists(dir + "/front.json"));
}

TEST_F(ParetoCli, BadInputByMessageCreatesNothing) {
  const fs::path out = tmp_ / "out";
  const std::string o = " --scenario paper-4.1 --duration 0.5 --budget 48 --out " + out.string();
  ExpectBadInput("pareto --objectives iae,bogus" + o, "\"bogus\" is not a metric", out);
  ExpectBadInput("pareto --objectives iae" + o, "a Pareto front needs at least 2", out);
  ExpectBadInput("pareto --objectives iae,effort --algorithm pagmo:cmaes" + o,
                 "not a multi-objective algorithm", out);
  ExpectBadInput("pareto --budget 10 --scenario paper-4.1 --out " + out.string(),
                 "budget >= 2 x population", out);
  ExpectBadInput("pareto --constraint 'tv_u<=0'" + o, "limit must be a finite number > 0", out);
  ExpectBadInput("pareto --seed -1" + o, "violates seed >= 0", out);
}

}  // namespace
}  // namespace smctune
