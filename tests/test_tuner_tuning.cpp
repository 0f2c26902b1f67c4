// Tests of the tuning problem: parameter space, cost normalisation, least-squares form,
// stiffness and validity checks, typed failures, determinism across thread counts, bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/math.hpp"
#include "input_error_util.hpp"
#include "objectives/checks.hpp"
#include "objectives/cost.hpp"
#include "tuner/parameter_space.hpp"
#include "tuner/tune.hpp"
#include "tuner/tuning_problem.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;

using testing_util::MessageOf;

ControllerConfig Rbfdo() { return PaperPreset(PaperController::kRbfdospnftsm); }

std::vector<FreeParameter> Defaults(const std::vector<std::string>& names) {
  std::vector<FreeParameter> out;
  for (const auto& n : names) out.push_back(ParameterSpace::DefaultBounds(n));
  return out;
}

Scenario Short(const std::string& name, double duration) {
  Scenario s = BuiltinScenario(name);
  s.duration = duration;
  return s;
}

CostSpec DefaultCost() {
  CostSpec c;
  c.terms = ParseObjective("iae=1,ise=1");
  for (const char* s : {"u_max<=50", "tv_u<=1x", "effort<=1x"})
    c.constraints.push_back(ParseConstraint(s));
  return c;
}

SimulationTuningProblem MakeProblem(ControllerConfig base, std::vector<std::string> free,
                                    std::vector<Scenario> sc, double margin = 0.5) {
  SimOptions sim;
  sim.fail_on_b_floor = true;
  TuningSetup setup{ParameterSpace(std::move(base), Defaults(free)),
                    std::move(sc),
                    sim,
                    DefaultCost(),
                    margin,
                    1,
                    1e3,
                    {}};
  return SimulationTuningProblem(std::move(setup));
}

TEST(TunerParameterSpace, RoundTripsAndStaysInsideBounds) {
  ControllerConfig base = Rbfdo();
  base.reference_filter = ReferenceFilter::kAtd;
  const std::vector<std::string> names = ParameterSpace::ApplicableNames(base);
  const ParameterSpace space(base, Defaults(names));
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> u(space.dim());
    for (double& x : u) x = U(gen);
    const ControllerConfig c = space.Decode(u);
    std::string err;
    // Structural constraints hold by construction for every point of the cube.
    ASSERT_TRUE(c.IsValid(&err)) << err;
    EXPECT_GT(c.surface.gamma, c.surface.q_over_p);
    const std::vector<double> back = space.Encode(c);
    for (std::size_t i = 0; i < u.size(); ++i) {
      // exp/log of the log scale loses a few ulps of the decade span: 1e-12 is generous.
      EXPECT_NEAR(back[i], u[i], 1e-12) << space.parameters()[i].name;
    }
    const std::vector<double> v = space.Values(c);
    for (std::size_t i = 0; i < v.size(); ++i) {
      const FreeParameter& p = space.parameters()[i];
      const double value = p.name == "gamma" ? v[i] - c.surface.q_over_p : v[i];
      EXPECT_GE(value, p.lo * (1 - 1e-12)) << p.name;
      EXPECT_LE(value, p.hi * (1 + 1e-12)) << p.name;
    }
  }
  // Corners map exactly to the bounds.
  const ControllerConfig lo = space.Decode(std::vector<double>(space.dim(), 0.0));
  EXPECT_DOUBLE_EQ(lo.reaching.k3, ParameterSpace::DefaultBounds("k3").lo);
  const ControllerConfig hi = space.Decode(std::vector<double>(space.dim(), 1.0));
  EXPECT_DOUBLE_EQ(hi.reaching.c2, ParameterSpace::DefaultBounds("c2").hi);
}

TEST(TunerParameterSpace, EncodesThePaperGainsInsideTheCube) {
  const ControllerConfig base = Rbfdo();
  const ParameterSpace space(base, Defaults(ParameterSpace::DefaultFree(base)));
  const ControllerConfig back = space.Decode(space.Encode(base));
  EXPECT_NEAR(back.reaching.k3, 100.0, 1e-10);
  EXPECT_NEAR(back.k, 0.291, 1e-13);
  EXPECT_NEAR(back.observer.R, 50.0, 1e-11);
}

TEST(TunerParameterSpace, RejectsBadParametersAndBoundsByName) {
  const ControllerConfig base = Rbfdo();
  EXPECT_THAT(MessageOf([&] {
                ParameterSpace(base, {{"k9", 1, 2, Scale::kLinear}});
              }),
              HasSubstr("parameter \"k9\" is not one of"));
  EXPECT_THAT(MessageOf([&] {
                ParameterSpace(base, {{"beta", 1, 2, Scale::kLog}});
              }),
              HasSubstr("beta does not apply to RBFDOSPNFTSM"));
  EXPECT_THAT(MessageOf([&] {
                ParameterSpace(base, {{"c2", 0.1, 1.2, Scale::kLinear}});
              }),
              HasSubstr("violates 0 < c2 < 1"));
  EXPECT_THAT(MessageOf([&] {
                ParameterSpace(base, {{"q_over_p", 0.9, 1.5, Scale::kLinear}});
              }),
              HasSubstr("violates 1 < q_over_p < 2"));
  EXPECT_THAT(MessageOf([&] {
                ParameterSpace(base, {{"k3", 0.0, 10, Scale::kLog}});
              }),
              HasSubstr("lo = 0 violates lo > 0 (log scale)"));
  EXPECT_THAT(MessageOf([&] {
                ParameterSpace(base, {{"k3", 10, 1, Scale::kLog}});
              }),
              HasSubstr("violates lo < hi"));
  EXPECT_THAT(MessageOf([&] {
                ParameterSpace(base, {{"c3", 0.5, 2, Scale::kLinear}});
              }),
              HasSubstr("violates c3 > 1"));
  EXPECT_THAT(
      MessageOf([&] {
        ParameterSpace(base, {{"k3", 1, 10, Scale::kLog}, {"gains.k3", 1, 10, Scale::kLog}});
      }),
      HasSubstr("k3 is freed twice"));
}

TEST(TunerCost, PaperGainsCostTheSumOfTheWeights) {
  SimulationTuningProblem p =
      MakeProblem(Rbfdo(), ParameterSpace::DefaultFree(Rbfdo()), {Short("paper-4.1", 1.0)});
  // Each term is m / m_paper = 1 exactly at the paper point (same simulation, same sums).
  EXPECT_DOUBLE_EQ(p.paper_cost(), 2.0);
  const CandidateResult r = p.EvaluateConfig(Rbfdo());
  ASSERT_TRUE(r.eval.ok);
  EXPECT_DOUBLE_EQ(r.eval.cost, 2.0);
  // Relative constraints are exactly active (g = 0) at the paper point; u_max <= 50 holds.
  ASSERT_EQ(r.eval.constraints.size(), 3u);
  EXPECT_LT(r.eval.constraints[0], 0.0);
  EXPECT_DOUBLE_EQ(r.eval.constraints[1], 0.0);
  EXPECT_DOUBLE_EQ(r.eval.constraints[2], 0.0);
}

TEST(TunerCost, ResidualsSquareToTheCostAtAFeasiblePoint) {
  SimulationTuningProblem p = MakeProblem(Rbfdo(), ParameterSpace::DefaultFree(Rbfdo()),
                                          {Short("paper-4.1", 1.0), Short("paper-4.2", 1.0)});
  const std::vector<double> u = p.setup().space.Encode(Rbfdo());
  std::vector<double> r;
  ASSERT_TRUE(p.Residuals(u, &r));
  ASSERT_EQ(r.size(), p.num_residuals());
  double ss = 0.0;
  for (double v : r) ss += v * v;
  const ProblemEvaluation e = p.Evaluate(u);
  ASSERT_TRUE(e.ok);
  double pen = 0.0;
  for (double g : e.constraints) pen += 1e3 * std::max(0.0, g) * std::max(0.0, g);
  // Same samples summed in another order: agreement to a few ulps of the cost.
  EXPECT_NEAR(ss, e.cost + pen, 1e-9 * e.cost);
}

TEST(TunerCost, ResidualsSquareToTheCostForEveryMetricAndWeight) {
  // Each metric alone, with two weights, away from the paper point (m / P != 1), on two
  // scenarios (the 1/S normalisation): the Ceres residuals must square-sum to the cost the other
  // back-ends minimise. A broken residual of any one metric fails here.
  ControllerConfig base = Rbfdo();
  base.reference_filter = ReferenceFilter::kAtd;
  for (const std::string& metric : MetricNames()) {
    for (double w : {0.5, 2.0}) {
      SimOptions sim;
      CostSpec cost;
      cost.terms = {{metric, w}};
      TuningSetup setup{ParameterSpace(base, Defaults(ParameterSpace::DefaultFree(base))),
                        {Short("paper-4.1", 1.0), Short("paper-4.2", 1.0)},
                        sim,
                        cost,
                        0.5,
                        1,
                        1e3,
                        {}};
      const SimulationTuningProblem p(std::move(setup));
      std::vector<double> u = p.setup().space.Encode(base);
      for (std::size_t i = 0; i < u.size(); ++i) u[i] = 0.9 * u[i] + 0.1 * (i % 2 ? 0.3 : 0.7);
      std::vector<double> r;
      ASSERT_TRUE(p.Residuals(u, &r)) << metric;
      ASSERT_EQ(r.size(), p.num_residuals());
      double ss = 0.0;
      for (double v : r) ss += v * v;
      const ProblemEvaluation e = p.Evaluate(u);
      ASSERT_TRUE(e.ok) << metric << ": " << e.failure;
      // (2 n + 8) eps relative (objectives residual test): n <= 2000 residuals, under 1e-12;
      // 1e-11 leaves room for the two scenarios' different sum orders.
      EXPECT_NEAR(ss, e.cost, 1e-11 * e.cost) << metric << " w = " << w;
      EXPECT_GT(std::abs(e.cost / w - 1.0), 1e-4) << metric << ": the point is the paper's";
    }
  }
}

TEST(TunerChecks, StiffObserverIsRejectedAPriori) {
  ControllerConfig c = Rbfdo();
  c.observer.R = 5000.0;  // poles ~ R: |lambda h| = 5 at h = 1e-3 > 2.785
  const StiffnessReport s = CheckStiffness(c, 1e-3, IntegratorOptions{}, 0.5);
  EXPECT_FALSE(s.pass);
  EXPECT_NEAR(s.observer_lambda_h, 5.0, 1e-9);  // |lambda| = R sqrt(a1 b1) for a1 = b1 = 1
  const StiffnessReport paper = CheckStiffness(Rbfdo(), 1e-3, IntegratorOptions{}, 0.5);
  EXPECT_TRUE(paper.pass);
  EXPECT_NEAR(paper.observer_lambda_h, 0.05, 1e-12);

  // Through the problem: the candidate is a typed failure, never simulated.
  SimulationTuningProblem p = MakeProblem(Rbfdo(), {"observer.R"}, {Short("paper-4.1", 0.5)});
  const ProblemEvaluation e = p.Evaluate({1.0});  // R = 500: |lambda h| = 0.5 -> passes
  EXPECT_TRUE(e.ok);
  ControllerConfig stiff = Rbfdo();
  stiff.observer.R = 5000.0;
  const CandidateResult r = p.EvaluateConfig(stiff);
  EXPECT_FALSE(r.eval.ok);
  EXPECT_EQ(r.eval.failure, "step_size_check");
  EXPECT_TRUE(r.runs.empty());
}

TEST(TunerChecks, CoarseIntegratorArtefactFailsTheValidityCheck) {
  // A differentiator at R = 250 on paper-4.2: its fastest linearised pole is 250 * 4.73 = 1182
  // 1/s, so |lambda h| = 1.18 at h = 1e-3 - inside RK4's stability region and within the
  // a-priori margin (0.5 * 2.785), so the run is finite and the cheap check lets it through.
  // But RK4 resolves the filter so poorly that the chattering metric looks about 5% better
  // with one substep than it really is (measured: tv_u 79713 at 1 substep, 83595 at 2): a tuner
  // minimising tv_u would be fooled. The validity check must catch it.
  ControllerConfig c = Rbfdo();
  c.reference_filter = ReferenceFilter::kAtd;
  c.differentiator.R = 250.0;
  ASSERT_TRUE(CheckStiffness(c, 1e-3, IntegratorOptions{}, 0.5).pass);
  const Evaluation coarse = Evaluate(c, BuiltinScenario("paper-4.2"), SimOptions{});
  SimOptions two;
  two.integrator.substeps = 2;
  const Evaluation fine = Evaluate(c, BuiltinScenario("paper-4.2"), two);
  EXPECT_LT(coarse.metrics[MetricId::kTvU],
            0.97 * fine.metrics[MetricId::kTvU]);  // looks better than it is
  const ValidityReport v = CheckIntegratorValidity(c, {BuiltinScenario("paper-4.2")}, SimOptions{},
                                                   {"iae", "tv_u"}, 0.01);
  EXPECT_FALSE(v.pass);
  EXPECT_GT(v.max_rel_dev, 0.03);
  EXPECT_THAT(v.failure, HasSubstr("paper-4.2"));
  // The paper's differentiator (R = 25) passes with a wide margin.
  ControllerConfig paper = Rbfdo();
  paper.reference_filter = ReferenceFilter::kAtd;
  const ValidityReport ok = CheckIntegratorValidity(paper, {Short("paper-4.2", 2.0)}, SimOptions{},
                                                    {"ise", "iae", "tv_u"}, 0.01);
  EXPECT_TRUE(ok.pass) << ok.failure;
  EXPECT_LT(ok.max_rel_dev, 1e-3);
}

ControllerConfig UnstableNtsm() {
  // beta = 1, w = 1e4: w Ts = 10, far outside the range where the sampled exponential reaching
  // law is stable; the pendulum falls within a few milliseconds.
  ControllerConfig c = PaperPreset(PaperController::kNtsm);
  c.surface.beta = 1.0;
  c.reaching.w = 1e4;
  return c;
}

TEST(TunerProblem, DivergingCandidateIsClassifiedNotThrown) {
  SimulationTuningProblem p =
      MakeProblem(PaperPreset(PaperController::kNtsm), {"beta", "w"}, {Short("paper-4.1", 1.0)});
  const ProblemEvaluation e = p.Evaluate({0.0, 1.0});  // beta = 1, w = 1e4
  EXPECT_FALSE(e.ok);
  EXPECT_THAT(std::vector<std::string>({"diverged", "fell_over", "non_finite"}),
              ::testing::Contains(e.failure));
  EXPECT_TRUE(p.Evaluate(p.setup().space.Encode(PaperPreset(PaperController::kNtsm))).ok);
}

TEST(TunerProblem, BaseGainsThatFailCannotNormalise) {
  EXPECT_THAT(MessageOf([&] { MakeProblem(UnstableNtsm(), {"w"}, {Short("paper-4.1", 1.0)}); }),
              HasSubstr("the paper's gains fail on scenario paper-4.1: fell_over"));
}

TEST(TunerRun, AcceptedBestIsTheCheapestPointThatPassesTheValidityCheck) {
  // Minimising IAE over the differentiator's R draws the optimiser to large R, where one RK4
  // substep no longer resolves the filter (the artefact of the test above: IAE moves by more
  // than 1% with two substeps above R = 260 or so). The validity check runs once per stage on
  // the stage's points in ascending cost: the accepted best must be the cheapest feasible point
  // that passes, and every cheaper one must fail.
  ControllerConfig base = Rbfdo();
  base.reference_filter = ReferenceFilter::kAtd;
  SimOptions sim;
  sim.fail_on_b_floor = true;
  CostSpec cost;
  cost.terms = ParseObjective("iae=1");
  const std::vector<Scenario> sc = {Short("paper-4.2", 2.0)};
  TuningSetup setup{ParameterSpace(base, {{"differentiator.R", 20.0, 300.0, Scale::kLinear}}),
                    sc,
                    sim,
                    cost,
                    0.5,
                    1,
                    1e3,
                    {}};
  const SimulationTuningProblem p(std::move(setup));
  TuneOptions o;
  o.pipeline = ParsePipeline("GN_CRS2_LM");
  o.budget = 40;
  o.starts = 1;
  o.seed = 3;
  const TuneResult r = RunTune(p, o);
  ASSERT_TRUE(r.found);
  EXPECT_TRUE(r.validity.pass) << r.validity.failure;
  EXPECT_GT(r.artefacts, 0) << "the test needs an artefact cheaper than the accepted best";
  double best = std::numeric_limits<double>::infinity();
  for (const HistoryRow& h : r.history)
    if (h.accepted_best) best = std::min(best, h.eval.cost);
  ASSERT_TRUE(std::isfinite(best));
  EXPECT_EQ(best, r.starts[0].best_cost);
  const std::vector<std::string> metrics = p.objective_metrics();
  for (const HistoryRow& h : r.history) {
    if (!h.eval.ok || !h.eval.Feasible(kConstraintTol) || !(h.eval.cost < best)) continue;
    const ValidityReport v = CheckIntegratorValidity(p.setup().space.WithSearched(h.values), sc,
                                                     sim, metrics, o.validity_tol);
    EXPECT_FALSE(v.pass) << "row " << h.index << " (cost " << h.eval.cost
                         << ") passes and is cheaper than the accepted best " << best;
    EXPECT_TRUE(h.artefact) << "row " << h.index;
  }
}

TEST(TunerRun, SameSeedSameResultForAnyThreadCount) {
  SimulationTuningProblem p =
      MakeProblem(Rbfdo(), {"alpha1", "k3", "k4", "k"}, {Short("paper-4.1", 1.0)});
  TuneOptions o;
  o.pipeline = ParsePipeline("GN_CRS2_LM,LN_BOBYQA");
  o.budget = 120;
  o.starts = 2;
  o.seed = 11;
  o.threads = 1;
  const TuneResult a = RunTune(p, o);
  o.threads = 2;
  const TuneResult b = RunTune(p, o);
  ASSERT_TRUE(a.found);
  EXPECT_EQ(a.evaluations, b.evaluations);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t i = 0; i < a.history.size(); ++i) {
    EXPECT_EQ(a.history[i].values, b.history[i].values) << i;  // bit-identical
    EXPECT_EQ(a.history[i].eval.cost, b.history[i].eval.cost) << i;
    EXPECT_EQ(a.history[i].eval.failure, b.history[i].eval.failure) << i;
  }
  EXPECT_EQ(p.setup().space.Values(a.best), p.setup().space.Values(b.best));
  // The tuned set improves on the paper's cost and satisfies every constraint.
  EXPECT_LT(a.tuned.eval.cost, p.paper_cost());
  EXPECT_TRUE(a.tuned.eval.Feasible(1e-9));
  EXPECT_TRUE(a.validity.pass);
  // A different seed explores differently.
  o.seed = 12;
  const TuneResult c = RunTune(p, o);
  EXPECT_NE(a.history.back().values, c.history.back().values);
}

TEST(TunerRun, StopFlagEndsTheRunWithTheBestSoFar) {
  SimulationTuningProblem p = MakeProblem(Rbfdo(), {"k3", "k4"}, {Short("paper-4.1", 0.5)});
  TuneOptions o;
  o.pipeline = ParsePipeline("LN_BOBYQA");
  o.budget = 1000;
  o.starts = 1;
  std::atomic<bool> stop{true};  // already requested: stages stop at their first check
  const TuneResult r = RunTune(p, o, &stop);
  EXPECT_TRUE(r.interrupted);
  EXPECT_LT(r.evaluations, 10);
}

}  // namespace
}  // namespace smctune
