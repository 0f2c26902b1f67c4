// Closed-loop tests of core/simulator.hpp: Table 3 reproduction, integrator independence of every
// metric, determinism, typed outcomes, the reaching law in closed loop and the state layout.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "core/controller.hpp"
#include "core/math.hpp"
#include "core/plant.hpp"
#include "core/scenario.hpp"
#include "core/simulator.hpp"
#include "objectives/metrics.hpp"

namespace smctune {
namespace {

Metrics RunMetrics(const ControllerConfig& c, const Scenario& sc, const SimOptions& o,
                   SimResult* res_out = nullptr) {
  MetricAccumulator acc(sc, c.use_observer);
  const SimResult r = Simulate(c, sc, o, &acc);
  EXPECT_TRUE(r.ok()) << c.name << " on " << sc.name << ": " << ToString(r.outcome) << " "
                      << r.message;
  if (res_out) *res_out = r;
  return acc.Result();
}

// ---- docs/spec.md section 12, Table 3 -----------------------------------------------------------

TEST(CoreSimulator, ReproducesTable3OnPaper41) {
  struct Row {
    PaperController c;
    double ise, iae;
  };
  const Row table3[] = {{PaperController::kNtsm, 2.0317e-04, 0.0229},
                        {PaperController::kNftsm, 1.6484e-04, 0.0211},
                        {PaperController::kSpnftsm, 2.0334e-04, 0.0154},
                        {PaperController::kRbfspnftsm, 1.5577e-04, 0.0062},
                        {PaperController::kRbfdospnftsm, 1.5375e-04, 0.0050}};
  ASSERT_EQ(AllPaperControllers().size(), 5u);
  const Scenario sc = BuiltinScenario("paper-4.1");
  for (const Row& row : table3) {
    const Metrics m = RunMetrics(PaperPreset(row.c), sc, SimOptions{});
    // 2%: the paper prints IAE to 2 significant digits (0.0050 is +-1% by rounding alone) and
    // leaves simulation settings unstated (docs/spec.md section 15 lists the reconstructed ones).
    EXPECT_NEAR(m[MetricId::kIse], row.ise, 0.02 * row.ise) << ToString(row.c);
    EXPECT_NEAR(m[MetricId::kIae], row.iae, 0.02 * row.iae) << ToString(row.c);
    EXPECT_EQ(m.samples, 8000);  // T / Ts control instants, all in the window t0 = 0
  }
}

// ---- Integrator independence (docs/spec.md section 10: at most 0.1%) ----------------------------

TEST(CoreSimulator, EveryMetricIsIndependentOfTheIntegrator) {
  std::vector<SimOptions> refined(3);
  refined[0].integrator.substeps = 2;
  refined[1].integrator.substeps = 4;
  refined[2].integrator.kind = IntegratorKind::kDopri5;
  refined[2].integrator.rtol = 1e-10;
  refined[2].integrator.atol = 1e-13;
  int compared = 0;
  for (const std::string& name : {std::string("paper-4.1"), std::string("paper-4.2")}) {
    const Scenario sc = BuiltinScenario(name);
    for (ReferenceFilter f :
         {ReferenceFilter::kFd, ReferenceFilter::kAtd, ReferenceFilter::kNone}) {
      for (PaperController pc : AllPaperControllers()) {
        ControllerConfig c = PaperPreset(pc);
        c.reference_filter = f;
        const Metrics base = RunMetrics(c, sc, SimOptions{});
        for (std::size_t v = 0; v < refined.size(); ++v) {
          const Metrics m = RunMetrics(c, sc, refined[v]);
          for (const std::string& metric : MetricNames()) {
            if (!base.Has(metric)) continue;
            ASSERT_EQ(m.Has(metric), base.Has(metric)) << metric;
            EXPECT_EQ(m.Value(MetricId::kArrivalTime).has_value(),
                      base.Value(MetricId::kArrivalTime).has_value());
            const double a = base.Get(metric, sc.duration), b = m.Get(metric, sc.duration);
            // 0.1% relative: the bound of docs/spec.md section 10 for "a property of the
            // controller, not of the integrator" (RK4 at h = Ts already has local error
            // ~(lambda Ts)^5/120 < 1e-9).
            EXPECT_NEAR(b, a, 1e-3 * std::abs(a)) << metric << " " << ToString(pc) << " "
                                                  << ToString(f) << " " << name << " variant " << v;
            ++compared;
          }
        }
      }
    }
  }
  EXPECT_GE(compared, 2 * 3 * 5 * 3 * 9);
}

// ---- Determinism
// ---------------------------------------------------------------------------------

TEST(CoreSimulator, SameSeedIsBitIdenticalDifferentSeedDiffers) {
  Scenario sc = BuiltinScenario("paper-4.2");
  for (ReferenceFilter f : {ReferenceFilter::kFd, ReferenceFilter::kAtd}) {
    ControllerConfig c = PaperPreset(PaperController::kRbfdospnftsm);
    c.reference_filter = f;
    const Metrics a = RunMetrics(c, sc, SimOptions{});
    const Metrics b = RunMetrics(c, sc, SimOptions{});
    for (const std::string& m : MetricNames()) {
      if (!a.Has(m)) continue;
      EXPECT_EQ(a.Get(m, sc.duration), b.Get(m, sc.duration)) << m;  // bit for bit
    }
    Scenario other = sc;
    other.noise_seed = 2;
    const Metrics d = RunMetrics(c, other, SimOptions{});
    // The noise enters every control step (and is differentiated by fd): any metric built from
    // u or e1 changes in its low-order digits at least.
    EXPECT_NE(d[MetricId::kIse], a[MetricId::kIse]) << ToString(f);
    EXPECT_NE(d[MetricId::kIseGiven], a[MetricId::kIseGiven]) << ToString(f);
    EXPECT_NE(d[MetricId::kTvU], a[MetricId::kTvU]) << ToString(f);
    EXPECT_NE(d[MetricId::kEffort], a[MetricId::kEffort]) << ToString(f);
  }
}

// A Plant implemented outside the library: the generic (virtual) path must give exactly the
// devirtualised result, since it computes the same expressions.
class WrappedPendulum final : public Plant {
 public:
  explicit WrappedPendulum(const InvertedPendulum::Params& p) : inner_(p) {}
  PlantTerms Eval(double x1, double x2, double t) const override { return inner_.Eval(x1, x2, t); }
  std::string type() const override { return "wrapped"; }

 private:
  InvertedPendulum inner_;
};

TEST(CoreSimulator, SwappablePlantThroughInterfaceMatchesBuiltIn) {
  const Scenario sc = BuiltinScenario("paper-4.1");
  const WrappedPendulum wrapped(std::get<InvertedPendulum::Params>(sc.plant));
  for (PaperController pc : {PaperController::kSpnftsm, PaperController::kRbfdospnftsm}) {
    const ControllerConfig c = PaperPreset(pc);
    MetricAccumulator a(sc, c.use_observer), b(sc, c.use_observer);
    Simulate(c, sc, SimOptions{}, &a);
    Simulate(wrapped, c, sc, SimOptions{}, &b);
    EXPECT_EQ(a.Result()[MetricId::kIse], b.Result()[MetricId::kIse]) << ToString(pc);
    EXPECT_EQ(a.Result()[MetricId::kTvU], b.Result()[MetricId::kTvU]) << ToString(pc);
  }
}

// ---- Typed outcomes
// ------------------------------------------------------------------------------

bool IsFailure(Outcome o) {
  return o == Outcome::kFellOver || o == Outcome::kDiverged || o == Outcome::kNonFinite;
}

TEST(CoreSimulator, NumericalFailuresAreTypedOutcomesNotExceptions) {
  Scenario sc = BuiltinScenario("paper-4.1");
  SimResult r;
  {
    // Near-horizontal start with negligible reaching gains: the pendulum falls.
    ControllerConfig c = PaperPreset(PaperController::kSpnftsm);
    c.reaching.k3 = 1e-3;
    c.reaching.k4 = 1e-3;
    Scenario s2 = sc;
    s2.x0 = {1.5, 0.0};
    EXPECT_NO_THROW(r = Simulate(c, s2, SimOptions{}));
    EXPECT_TRUE(IsFailure(r.outcome)) << ToString(r.outcome);
    EXPECT_FALSE(r.ok());
    EXPECT_FALSE(r.message.empty());
    EXPECT_LT(r.t_end, s2.duration);
  }
  {
    // Absurd exponential gain: |u| ~ 1e13 at the first instant exceeds max_input.
    ControllerConfig c = PaperPreset(PaperController::kNtsm);
    c.reaching.w = 1e15;
    EXPECT_NO_THROW(r = Simulate(c, sc, SimOptions{}));
    EXPECT_TRUE(IsFailure(r.outcome)) << ToString(r.outcome);
    EXPECT_EQ(r.control_steps, 1);
  }
  {
    // Absurd adaptation gain: the RBF weights run away.
    ControllerConfig c = PaperPreset(PaperController::kRbfspnftsm);
    c.rbf.r1 = 1e9;
    EXPECT_NO_THROW(r = Simulate(c, sc, SimOptions{}));
    EXPECT_TRUE(IsFailure(r.outcome)) << ToString(r.outcome);
  }
}

void ExpectInputErrorNaming(const ControllerConfig& c, const Scenario& sc, const SimOptions& o,
                            const std::string& field) {
  try {
    Simulate(c, sc, o);
    ADD_FAILURE() << "no InputError for " << field;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(CoreSimulator, InvalidConfigurationThrowsInputErrorNamingTheField) {
  const Scenario sc = BuiltinScenario("paper-4.1");
  ControllerConfig c = PaperPreset(PaperController::kSpnftsm);
  c.reaching.k3 = -1.0;
  ExpectInputErrorNaming(c, sc, SimOptions{}, "gains.k3");
  c = PaperPreset(PaperController::kNftsm);
  c.surface.gamma = 1.0;
  ExpectInputErrorNaming(c, sc, SimOptions{}, "gains.gamma");
  c = PaperPreset(PaperController::kRbfdospnftsm);
  c.k = 0.0;
  ExpectInputErrorNaming(c, sc, SimOptions{}, "gains.k");
  c = PaperPreset(PaperController::kRbfdospnftsm);
  c.observer.R = 0.0;
  ExpectInputErrorNaming(c, sc, SimOptions{}, "observer.R");
  Scenario s2 = sc;
  s2.x0 = {2.0, 0.0};
  ExpectInputErrorNaming(PaperPreset(PaperController::kNtsm), s2, SimOptions{}, "scenario.x0[0]");
  s2 = sc;
  s2.sample_time = 0.0;
  ExpectInputErrorNaming(PaperPreset(PaperController::kNtsm), s2, SimOptions{},
                         "scenario.sample_time");
  SimOptions o;
  o.integrator.substeps = 0;
  ExpectInputErrorNaming(PaperPreset(PaperController::kNtsm), sc, o, "integrator.substeps");
  s2 = sc;
  s2.actuator.u_limit = 0.0;
  ExpectInputErrorNaming(PaperPreset(PaperController::kNtsm), s2, SimOptions{},
                         "scenario.actuator.u_limit");
}

TEST(CoreSimulator, BHatFloorIsReportedOrFails) {
  const Scenario sc = BuiltinScenario("paper-4.1");
  ControllerConfig c = PaperPreset(PaperController::kRbfspnftsm);
  c.rbf.b_floor = 100.0;  // V^T h <= 5 * 0.1 at the start: the floor acts at once
  SimOptions o;
  o.fail_on_b_floor = true;
  SimResult r = Simulate(c, sc, o);
  EXPECT_EQ(r.outcome, Outcome::kBHatFloor) << ToString(r.outcome);
  EXPECT_EQ(r.control_steps, 1);
  EXPECT_EQ(r.b_floor_hits, 1);
  // Without fail_on_b_floor the floor is applied and counted, and visible in the samples.
  o.fail_on_b_floor = false;
  TrajectoryRecorder rec;
  r = Simulate(c, sc, o, &rec);
  EXPECT_GT(r.b_floor_hits, 0);
  long flagged = 0;
  for (const Sample& s : rec.samples) {
    if (s.b_floor_active) {
      ++flagged;
      EXPECT_EQ(s.b_hat, 100.0);
    }
  }
  EXPECT_EQ(flagged, r.b_floor_hits);
}

TEST(CoreSimulator, ActuatorLimitClipsOrFails) {
  Scenario sc = BuiltinScenario("paper-4.1");
  const ControllerConfig c = PaperPreset(PaperController::kSpnftsm);
  SimOptions o;
  sc.actuator.u_limit = 10.0;  // the unconstrained run needs more during the first ~10 ms
  o.fail_on_saturation = true;
  SimResult r = Simulate(c, sc, o);
  EXPECT_EQ(r.outcome, Outcome::kSaturated) << ToString(r.outcome);
  EXPECT_LT(r.t_end, sc.duration);
  o.fail_on_saturation = false;
  TrajectoryRecorder rec;
  r = Simulate(c, sc, o, &rec);
  EXPECT_TRUE(r.ok()) << r.message;
  EXPECT_GT(r.saturated_steps, 0);
  long flagged = 0;
  for (const Sample& s : rec.samples) {
    EXPECT_LE(std::abs(s.u), sc.actuator.u_limit) << "t = " << s.t;
    EXPECT_EQ(s.u, s.u_cmd);  // no delay or rate limit: the command is applied as it is
    flagged += s.saturated;
    if (s.saturated) {
      EXPECT_EQ(std::abs(s.u), sc.actuator.u_limit);
    }
  }
  EXPECT_EQ(flagged, r.saturated_steps);
}

TEST(CoreSimulator, JacobianProbeRecordsSpectralRadius) {
  const Scenario sc = BuiltinScenario("paper-4.1");
  SimOptions o;
  o.jacobian_probe_every = 100;
  {
    ControllerConfig c = PaperPreset(PaperController::kRbfdospnftsm);
    c.reference_filter = ReferenceFilter::kAtd;
    const SimResult r = Simulate(c, sc, o);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.jacobian_probes, 80);  // k = 0, 100, ..., 7900
    // On paper-4.1 v = 0, so the differentiator stays at its origin and its Jacobian block is
    // exactly the linearisation: radius = max |LinearPoles()| = 118.22 (the observer's is 50, the
    // plant's ~5). FD Jacobian (h = 1e-6, tanh''' bounded) and eigen-solver: < 1e-6 relative.
    double expected = 0.0;
    for (const auto& p : c.differentiator.LinearPoles()) expected = std::max(expected, std::abs(p));
    EXPECT_NEAR(r.max_jacobian_radius, expected, 1e-6 * expected);
  }
  {
    const ControllerConfig c = PaperPreset(PaperController::kRbfdospnftsm);
    const SimResult r = Simulate(c, sc, o);
    // Observer pair: |lambda|^2 = R^2 a1 b1 sech^2(b1 e) with a tiny observer error e: just
    // below 50 (the plant block's ~5 is smaller).
    EXPECT_GT(r.max_jacobian_radius, 49.0);
    EXPECT_LE(r.max_jacobian_radius, 50.0 * (1 + 1e-6));
  }
  {
    const SimResult r = Simulate(PaperPreset(PaperController::kNtsm), sc, SimOptions{});
    EXPECT_EQ(r.jacobian_probes, 0);
    EXPECT_EQ(r.max_jacobian_radius, 0.0);
  }
}

TEST(CoreSimulator, AugmentedStateSizePerPreset) {
  // 2 plant states + RBF 2m + observer 2 + differentiator 5.
  EXPECT_EQ(AugmentedStateSize(PaperPreset(PaperController::kNtsm)), 2u);
  EXPECT_EQ(AugmentedStateSize(PaperPreset(PaperController::kRbfspnftsm)), 12u);
  EXPECT_EQ(AugmentedStateSize(PaperPreset(PaperController::kRbfdospnftsm)), 14u);
  ControllerConfig c = PaperPreset(PaperController::kRbfdospnftsm);
  c.reference_filter = ReferenceFilter::kAtd;
  EXPECT_EQ(AugmentedStateSize(c), 19u);
  c.rbf.centres.push_back({2.0, 2.0});
  c.rbf.widths.push_back(1.0);
  EXPECT_EQ(AugmentedStateSize(c), 21u);
  c = PaperPreset(PaperController::kSpnftsm);
  c.reference_filter = ReferenceFilter::kAtd;
  EXPECT_EQ(AugmentedStateSize(c), 7u);
}

// ---- The reaching law in closed loop ----------------------------------------------------------

// With the exact model and no disturbance, at each instant t_k the control makes
// ds/dt(t_k+) = G_k (e2' + N) = -G_k R(s_k) exactly (CoreControlLaw). Over the period u is held, so
//   s_{k+1} - s_k = -Ts G_k R(s_k) + (Ts^2/2) s''(t_k+) + O(Ts^3),
// where s''(t_k+) is the derivative of phi(x) = G(e)(f(x) + b(x) u_k + N(e)) along the flow with
// u_k held. The test computes that second-order term independently (central difference of phi
// along x' = (x2, f + b u_k)) and requires the simulated increment to match the two-term
// expansion to a small fraction of the Ts^2 term: this checks both the reaching law (first order)
// and that the only deviation is the hold error (second order).
TEST(CoreSimulator, ExactModelFollowsReachingLawToHoldAccuracy) {
  Scenario sc = BuiltinScenario("paper-4.1");
  sc.disturbance = Disturbance::None();
  const ControllerConfig c = PaperPreset(PaperController::kSpnftsm);
  const InvertedPendulum plant(std::get<InvertedPendulum::Params>(sc.plant));
  TrajectoryRecorder rec;
  const SimResult r = Simulate(c, sc, SimOptions{}, &rec);
  ASSERT_TRUE(r.ok()) << r.message;
  const std::vector<Sample>& S = rec.samples;
  ASSERT_EQ(S.size(), 8000u);
  const double ts = sc.sample_time;

  auto phi = [&](double x1, double x2, double u) {
    const SurfaceEval se = EvalSurface(c.surface, x1, x2, true);  // x_d = 0: e = x
    const PlantTerms pt = plant.Eval(x1, x2, 0.0);
    return se.g * (pt.f + pt.b * u + se.n);
  };
  std::vector<double> second(S.size(), 0.0);  // (Ts^2/2) s''(t_k+)
  for (std::size_t k = 0; k < S.size(); ++k) {
    const double x1 = S[k].x1, x2 = S[k].x2, u = S[k].u;
    const PlantTerms pt = plant.Eval(x1, x2, 0.0);
    const double v1 = x2, v2 = pt.f + pt.b * u, eps = 1e-7;
    second[k] = 0.5 * ts * ts *
                (phi(x1 + eps * v1, x2 + eps * v2, u) - phi(x1 - eps * v1, x2 - eps * v2, u)) /
                (2 * eps);
    // At the instant itself the identity holds to rounding (terms ~|N| + |R| <= ~100, times G).
    const SurfaceEval se = EvalSurface(c.surface, x1, x2, false);
    EXPECT_NEAR(phi(x1, x2, u), -se.g * ReachingTerm(c.reaching, S[k].s), 1e-13) << k;
    EXPECT_EQ(S[k].s, se.s);
  }
  int checked = 0;
  for (std::size_t k = 1; k + 2 < S.size(); ++k) {
    const double x2dot =
        plant.Eval(S[k].x1, S[k].x2, 0.0).f + plant.Eval(S[k].x1, S[k].x2, 0.0).b * S[k].u;
    // Expansion valid where G ~ |e2|^{q/p-1} is smooth over the step: e2 changes by < 5% in Ts.
    // Then the Ts^3 remainder is < ~5% of the Ts^2 term (its ratio is Ts times the relative rate
    // of change of s'', <= (2 - q/p)/20 from G plus Ts * closed-loop rates <= ~0.1/s * Ts).
    if (std::abs(S[k].x2) < 20 * ts * std::abs(x2dot)) continue;
    if (std::abs(S[k].s) < 1e-5) continue;  // reaching phase only (sliding band is ~1e-7)
    const SurfaceEval se = EvalSurface(c.surface, S[k].x1, S[k].x2, false);
    const double first = -ts * se.g * ReachingTerm(c.reaching, S[k].s);
    const double ds = S[k + 1].s - S[k].s;
    const double t2 =
        std::max({std::abs(second[k - 1]), std::abs(second[k]), std::abs(second[k + 1])});
    // 10% of the largest neighbouring Ts^2 term (the max covers zero crossings of s''), plus the
    // RK4 error ~(lambda Ts)^5/120 |s| < 1e-13.
    EXPECT_NEAR(ds, first + second[k], 0.1 * t2 + 1e-13) << "k = " << k;
    // And hence the first-order reaching law to O(Ts^2).
    EXPECT_NEAR(ds, first, 1.1 * t2 + 1e-13) << "k = " << k;
    ++checked;
  }
  EXPECT_GT(checked, 200);  // most of the ~250-step reaching phase qualifies
}

TEST(CoreSimulator, WithoutDisturbanceAbsSDecreasesMonotonically) {
  Scenario sc = BuiltinScenario("paper-4.1");
  sc.disturbance = Disturbance::None();
  const ControllerConfig c = PaperPreset(PaperController::kSpnftsm);
  TrajectoryRecorder rec;
  ASSERT_TRUE(Simulate(c, sc, SimOptions{}, &rec).ok());
  const std::vector<Sample>& S = rec.samples;
  int checked = 0;
  for (std::size_t k = 0; k + 1 < S.size(); ++k) {
    const double g = EvalSurface(c.surface, S[k].e1, S[k].e2, false).g;
    // "Not tiny": the discrete reaching step Ts G k3 sqrt|s| overshoots to -s (2-cycle) at
    // |s| = (Ts G k3 / 2)^2; require 4x that so the step is at most half of 2|s|.
    const double band = 4 * std::pow(sc.sample_time * g * c.reaching.k3 / 2, 2);
    if (std::abs(S[k].s) <= band) continue;
    EXPECT_LE(std::abs(S[k + 1].s), std::abs(S[k].s)) << "k = " << k << " s = " << S[k].s;
    ++checked;
  }
  EXPECT_GT(checked, 200);
  // It does reach the band: |s| at the end is within the 2-cycle amplitude scale (~1e-7 here).
  EXPECT_LT(std::abs(S.back().s), 1e-6);
}

}  // namespace
}  // namespace smctune
