// Tests of the discrete realisation (core/discrete_realisation.hpp): the controller's states
// advance by one RK4 step of Ts from the sampled data only, so their sequence is a function of
// the samples (recomputed here from a run's samples with the parts' derivative functions), it
// does not depend on the plant's integrator, a controller without state is the continuous one
// bit for bit, the lane kernel refuses the realisation and the stiffness check uses h = Ts.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "core/batch_simulator.hpp"
#include "core/controller.hpp"
#include "core/differentiator.hpp"
#include "core/observer.hpp"
#include "core/scenario.hpp"
#include "core/simulator.hpp"
#include "objectives/checks.hpp"
#include "objectives/evaluate.hpp"

namespace smctune {
namespace {

ControllerConfig Discrete(PaperController p, ReferenceFilter f = ReferenceFilter::kFd) {
  ControllerConfig c = PaperPreset(p);
  c.reference_filter = f;
  c.realisation = Realisation::kDiscrete;
  return c;
}

std::vector<Sample> Simulated(const ControllerConfig& c, const Scenario& sc,
                              const SimOptions& o = {}) {
  TrajectoryRecorder rec;
  const SimResult r = Simulate(c, sc, o, &rec);
  EXPECT_TRUE(r.ok()) << ToString(r.outcome) << " " << r.message;
  return rec.samples;
}

// One classical RK4 step of length h of z' = f(z) (the scheme the header states).
template <std::size_t N, class F>
std::array<double, N> Rk4(const std::array<double, N>& z, double h, F f) {
  std::array<double, N> k1{}, k2{}, k3{}, k4{}, t{};
  f(z.data(), k1.data());
  for (std::size_t i = 0; i < N; ++i) t[i] = z[i] + 0.5 * h * k1[i];
  f(t.data(), k2.data());
  for (std::size_t i = 0; i < N; ++i) t[i] = z[i] + 0.5 * h * k2[i];
  f(t.data(), k3.data());
  for (std::size_t i = 0; i < N; ++i) t[i] = z[i] + h * k3[i];
  f(t.data(), k4.data());
  std::array<double, N> out = z;
  for (std::size_t i = 0; i < N; ++i) out[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
  return out;
}

TEST(DiscreteRealisation, DifferentiatorStatesFollowFromTheReferenceSamplesAlone) {
  // paper-4.2 with the ATD: z_{k+1} = RK4(z_k; v_k held). The outputs x_d, x_d', x_d'' at every
  // instant are z1, z2, z3 of that recursion, whatever integrates the plant (dopri5 here).
  const Scenario sc = BuiltinScenario("paper-4.2");
  const ControllerConfig c = Discrete(PaperController::kSpnftsm, ReferenceFilter::kAtd);
  SimOptions dopri;
  dopri.integrator.kind = IntegratorKind::kDopri5;
  const std::vector<Sample> s = Simulated(c, sc, dopri);
  ASSERT_EQ(s.size(), 8000u);
  std::array<double, 5> z{};  // z0..z3, I start at 0
  double worst = 0.0;
  for (const Sample& smp : s) {
    worst = std::max({worst, std::abs(smp.xd - z[1]), std::abs(smp.xd_dot - z[2]),
                      std::abs(smp.xd_ddot - z[3])});
    z = Rk4(z, sc.sample_time, [&](const double* y, double* dy) {
      DifferentiatorDerivative(c.differentiator, y, smp.v, dy);
    });
  }
  // The same operations in the same order: equal to the last bit (FMA contraction is off on
  // x86-64 without -march flags).
  EXPECT_EQ(worst, 0.0);
}

TEST(DiscreteRealisation, ObserverStatesFollowFromTheSampledDataAlone) {
  // RBFDOSPNFTSM with the design-model observer, sensor noise and an input delay: d_hat_{k+1} is
  // the RK4 step of eq. 36 with x2m_k, u_k (the command, not the delayed input) and the design
  // plant's f, b at the measurement held; x2_hat(0) = x2(0).
  Scenario sc = BuiltinScenario("paper-4.1");
  sc.sensor.noise = {SensorNoiseKind::kUniform, 1e-4, 1e-3, 7};
  sc.actuator.delay = 2;
  const ControllerConfig c = Discrete(PaperController::kRbfdospnftsm);
  const std::vector<Sample> s = Simulated(c, sc);
  const auto design = sc.MakeDesignPlant();
  std::array<double, 2> z = {sc.x0[1], 0.0};
  double worst = 0.0, scale = 0.0;
  for (const Sample& smp : s) {
    worst = std::max(worst, std::abs(smp.d_hat - z[1]));
    scale = std::max(scale, std::abs(smp.d_hat));
    const PlantTerms m = design->Eval(smp.x1_meas, smp.x2_meas, 0.0);
    z = Rk4(z, sc.sample_time, [&](const double* y, double* dy) {
      dy[0] = m.f + m.b * smp.u_cmd + y[1];
      dy[1] = ObserverDhatDot(c.observer, y[0] - smp.x2_meas, y[1]);
    });
  }
  EXPECT_GT(scale, 1.0);  // the observer does follow the 5 rad/s^2 disturbance
  EXPECT_EQ(worst, 0.0);
}

TEST(DiscreteRealisation, StatelessControllerIsTheContinuousOneBitForBit) {
  // SPNFTSM with fd has no controller ODE state: both realisations are one computation.
  for (const char* name : {"paper-4.1", "paper-4.2"}) {
    const Scenario sc = BuiltinScenario(name);
    ControllerConfig cont = PaperPreset(PaperController::kSpnftsm);
    const std::vector<Sample> a = Simulated(cont, sc),
                              b = Simulated(Discrete(PaperController::kSpnftsm), sc);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k].u, b[k].u) << name << " " << k;
  }
}

TEST(DiscreteRealisation, ControllerSequenceIsIndependentOfThePlantIntegratorGivenItsInputs) {
  // The realisations differ where the controller has state; with the discrete one the plant's
  // integrator moves the measurements (by its own accuracy), not the law applied to them. The
  // two runs' metrics agree to the integrator's accuracy.
  const Scenario sc = BuiltinScenario("paper-4.1");
  for (PaperController p : {PaperController::kRbfspnftsm, PaperController::kRbfdospnftsm}) {
    const ControllerConfig c = Discrete(p);
    SimOptions fine;
    fine.integrator.substeps = 4;
    const std::vector<Sample> a = Simulated(c, sc), b = Simulated(c, sc, fine);
    double iae_a = 0.0, iae_b = 0.0;
    for (const Sample& x : a) iae_a += std::abs(x.e1) * sc.sample_time;
    for (const Sample& x : b) iae_b += std::abs(x.e1) * sc.sample_time;
    EXPECT_NEAR(iae_b / iae_a, 1.0, 1e-3) << ToString(p);  // spec section 10: 0.1%
    // ...and differ from the continuous realisation (the states see sampled data only).
    const std::vector<Sample> cont = Simulated(PaperPreset(p), sc);
    bool differs = false;
    for (std::size_t k = 0; k < a.size() && !differs; ++k) differs = a[k].u != cont[k].u;
    EXPECT_TRUE(differs) << ToString(p);
  }
}

TEST(DiscreteRealisation, LaneKernelRefusesItAndBatchesFallBackToTheScalarPath) {
  LaneRun run{Discrete(PaperController::kRbfdospnftsm), BuiltinScenario("paper-4.1")};
  const SimOptions opt;
  EXPECT_EQ(LaneStructureError(run, run, opt),
            "realisation: lane-batched runs simulate the continuous realisation only");
  std::vector<LaneRun> runs(3, run);
  runs[1].scenario.x0[0] = 0.02;
  long laned = -1;
  const std::vector<Evaluation> ev = EvaluateRuns(runs, opt, 4, &laned);
  EXPECT_EQ(laned, 0);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Evaluation one = Evaluate(runs[i].controller, runs[i].scenario, opt);
    EXPECT_EQ(ev[i].metrics[MetricId::kIae], one.metrics[MetricId::kIae]) << i;
  }
}

TEST(DiscreteRealisation, StiffnessCheckUsesTheControllersOwnStep) {
  // Observer poles R (a2 b2 +- sqrt(a2^2 b2^2 - 4 a1 b1)) / 2 = 50 e^{+-i 2pi/3}: |lambda| = 50.
  ControllerConfig c = PaperPreset(PaperController::kRbfdospnftsm);
  IntegratorOptions four;
  four.substeps = 4;
  EXPECT_NEAR(CheckStiffness(c, 1e-3, four, 0.5).observer_lambda_h, 50.0 * 0.25e-3, 1e-12);
  c.realisation = Realisation::kDiscrete;
  EXPECT_NEAR(CheckStiffness(c, 1e-3, four, 0.5).observer_lambda_h, 50.0 * 1e-3, 1e-12);
  IntegratorOptions dopri;
  dopri.kind = IntegratorKind::kDopri5;
  EXPECT_TRUE(CheckStiffness(c, 1e-3, dopri, 0.5).applies);
  c.observer.R = 2000.0;  // |lambda Ts| = 2 > 0.5 x 2.785
  EXPECT_FALSE(CheckStiffness(c, 1e-3, dopri, 0.5).pass);
}

TEST(DiscreteRealisation, NameReadsAndRejects) {
  EXPECT_EQ(RealisationFromString("discrete"), Realisation::kDiscrete);
  EXPECT_EQ(ToString(Realisation::kContinuous), "continuous");
  try {
    RealisationFromString("sampled");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "realisation = \"sampled\" is not one of: continuous, discrete");
  }
}

}  // namespace
}  // namespace smctune
