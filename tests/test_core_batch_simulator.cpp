// Lane-batched simulation (core/batch_simulator.hpp) against the scalar simulator: with
// LaneMath::kLibm every sample and every SimResult field is bit-identical for every kernel the CPU
// runs; with LaneMath::kSimd (vectorised exp and log, within 2 ulp of glibc's) outcomes and step
// counts agree exactly and metrics to the measured tolerances of SimdTolerance (1e-12 for the
// exact-model controllers but tv_u). The runs of one call differ
// in gains, plant and design parameters, x0, disturbance, noise seed, actuator and sensor, and
// include lanes that fail early (masked out from then on).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <tuple>

#include "core/batch_simulator.hpp"
#include "core/math.hpp"
#include "objectives/metrics.hpp"

namespace smctune {
namespace {

// W runs of one structure: each lane perturbs gains, plant, x0, disturbance and noise seed.
std::vector<LaneRun> MakeRuns(PaperController pc, const std::string& scenario,
                              ReferenceFilter filter, int n) {
  std::vector<LaneRun> runs;
  for (int i = 0; i < n; ++i) {
    LaneRun r{PaperPreset(pc), BuiltinScenario(scenario)};
    r.controller.reference_filter = filter;
    const double f = 1.0 + 0.07 * i;
    r.controller.reaching.k3 *= f;
    r.controller.reaching.k4 /= f;
    r.controller.surface.alpha1 *= 1.0 + 0.03 * i;
    r.controller.observer.R *= 1.0 - 0.02 * i;
    r.controller.rbf.r1 *= f;
    r.controller.rbf.widths[2] *= f;
    r.controller.differentiator.R *= 1.0 + 0.01 * i;
    auto& p = std::get<InvertedPendulum::Params>(r.scenario.plant);
    p.mp *= 1.0 + 0.05 * i;
    p.l *= 1.0 - 0.03 * i;
    if (i % 3 == 1) r.scenario.design_model = InvertedPendulum::Params{};  // nominal design
    r.scenario.x0[0] *= 1.0 - 0.1 * i;
    r.scenario.x0[1] = 0.01 * i;
    r.scenario.disturbance.amplitude *= 1.0 - 0.05 * i;
    r.scenario.disturbance.omega *= 1.0 + 0.1 * i;
    r.scenario.noise_seed = 7 + i;
    runs.push_back(std::move(r));
  }
  return runs;
}

std::vector<SimResult> Scalar(const std::vector<LaneRun>& runs, const SimOptions& opt,
                              std::vector<TrajectoryRecorder>* rec) {
  std::vector<SimResult> out;
  rec->assign(runs.size(), {});
  for (std::size_t i = 0; i < runs.size(); ++i)
    out.push_back(Simulate(runs[i].controller, runs[i].scenario, opt, &(*rec)[i]));
  return out;
}

std::vector<SimResult> Lanes(const std::vector<LaneRun>& runs, const SimOptions& opt, LaneMath math,
                             const std::string& isa, std::vector<TrajectoryRecorder>* rec) {
  rec->assign(runs.size(), {});
  std::vector<SampleSink*> sinks;
  for (auto& r : *rec) sinks.push_back(&r);
  return SimulateLanes(runs, opt, sinks, math, isa);
}

// Bitwise equality (NaN equals NaN, -0 differs from +0).
bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectSameSample(const Sample& a, const Sample& b, const std::string& where) {
  const std::pair<const char*, std::function<double(const Sample&)>> fields[] = {
      {"t", [](const Sample& s) { return s.t; }},
      {"x1", [](const Sample& s) { return s.x1; }},
      {"x2", [](const Sample& s) { return s.x2; }},
      {"x1_meas", [](const Sample& s) { return s.x1_meas; }},
      {"x2_meas", [](const Sample& s) { return s.x2_meas; }},
      {"r", [](const Sample& s) { return s.r; }},
      {"r_dot", [](const Sample& s) { return s.r_dot; }},
      {"v", [](const Sample& s) { return s.v; }},
      {"xd", [](const Sample& s) { return s.xd; }},
      {"xd_dot", [](const Sample& s) { return s.xd_dot; }},
      {"xd_ddot", [](const Sample& s) { return s.xd_ddot; }},
      {"e1", [](const Sample& s) { return s.e1; }},
      {"e2", [](const Sample& s) { return s.e2; }},
      {"u", [](const Sample& s) { return s.u; }},
      {"u_cmd", [](const Sample& s) { return s.u_cmd; }},
      {"s", [](const Sample& s) { return s.s; }},
      {"d", [](const Sample& s) { return s.d; }},
      {"d_hat", [](const Sample& s) { return s.d_hat; }},
      {"f_hat", [](const Sample& s) { return s.f_hat; }},
      {"b_hat", [](const Sample& s) { return s.b_hat; }}};
  for (const auto& [name, get] : fields)
    ASSERT_TRUE(Same(get(a), get(b)))
        << where << " field " << name << ": scalar " << get(a) << " lanes " << get(b);
  ASSERT_EQ(a.k, b.k) << where;
  ASSERT_EQ(a.b_floor_active, b.b_floor_active) << where;
  ASSERT_EQ(a.saturated, b.saturated) << where;
}

void ExpectSameResult(const SimResult& a, const SimResult& b, const std::string& where) {
  EXPECT_EQ(a.outcome, b.outcome) << where;
  EXPECT_EQ(a.message, b.message) << where;
  EXPECT_TRUE(Same(a.t_end, b.t_end)) << where;
  EXPECT_EQ(a.control_steps, b.control_steps) << where;
  EXPECT_EQ(a.b_floor_hits, b.b_floor_hits) << where;
  EXPECT_EQ(a.saturated_steps, b.saturated_steps) << where;
  EXPECT_EQ(a.integrator.accepted, b.integrator.accepted) << where;
  EXPECT_EQ(a.integrator.rhs_evals, b.integrator.rhs_evals) << where;
  EXPECT_TRUE(Same(a.integrator.h_smallest, b.integrator.h_smallest)) << where;
  EXPECT_TRUE(Same(a.integrator.h_largest, b.integrator.h_largest)) << where;
}

// Every kernel the CPU runs, kLibm: bit-identical samples and results.
void ExpectBitIdentical(const std::vector<LaneRun>& runs, const SimOptions& opt) {
  std::vector<TrajectoryRecorder> srec;
  const std::vector<SimResult> ref = Scalar(runs, opt, &srec);
  for (const std::string& isa : LaneIsas()) {
    std::vector<TrajectoryRecorder> lrec;
    const std::vector<SimResult> got = Lanes(runs, opt, LaneMath::kLibm, isa, &lrec);
    ASSERT_EQ(got.size(), runs.size());
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const std::string where = isa + " run " + std::to_string(i);
      ExpectSameResult(ref[i], got[i], where);
      ASSERT_EQ(srec[i].samples.size(), lrec[i].samples.size()) << where;
      for (std::size_t k = 0; k < srec[i].samples.size(); ++k)
        ExpectSameSample(srec[i].samples[k], lrec[i].samples[k],
                         where + " sample " + std::to_string(k));
    }
  }
}

Metrics MetricsOf(const LaneRun& r, const TrajectoryRecorder& rec) {
  MetricAccumulator acc(r.scenario.sample_time, r.scenario.metrics, r.controller.use_observer);
  for (const Sample& s : rec.samples) acc.OnSample(s);
  return acc.Result();
}

// Relative tolerances of kSimd against the scalar simulator, per structure: tv_u (the sum of
// |u_k - u_k-1|, chattering) apart, because sliding mode amplifies a 1-ulp difference of exp
// there most. Measured (largest over the runs of these tests; the kernel's exp and sincos,
// xsimd's log):
//   exact model (NTSM, NFTSM, SPNFTSM):  metrics <= 5.8e-15, tv_u <= 2.3e-11
//   RBFDOSPNFTSM:                        metrics <= 1.3e-12, tv_u <= 3.5e-9 (with the fused
//                                        multiply-adds of the AVX-512 exp; 6.2e-13 and 1.5e-9
//                                        without)
//   RBFSPNFTSM:                          metrics <= 6.2e-6,  tv_u <= 1.5e-3
// The scalar simulator itself moves as much when glibc's exp and log are perturbed by 1 ulp at
// random (README, "Lane-batched simulation": RBFSPNFTSM paper-4.1, tv_u 4.8e-6, effort 2.8e-9),
// so these are the sensitivity of the closed loop, not errors of the lanes; LaneMath::kLibm is
// the bit-identical mode. Tolerances: the measured value rounded up by 4x to 200x.
// RBFSPNFTSM's are weak on purpose: its perturbed-gain lanes chatter, and chattering is chaotic.
struct Tolerance {
  double metrics, tv_u;
};
Tolerance SimdTolerance(PaperController pc) {
  switch (pc) {
    case PaperController::kRbfdospnftsm:
      return {1e-11, 2e-8};
    case PaperController::kRbfspnftsm:
      return {1e-3, 1e-1};
    default:
      return {1e-12, 1e-10};
  }
}

// kSimd on every kernel the CPU runs (their exp and log round differently: FMA on AVX-512 only):
// metrics within tol, outcomes and counts exactly. Returns the largest relative differences
// seen (metrics but tv_u, tv_u).
Tolerance ExpectMetricsAgree(const std::vector<LaneRun>& runs, const SimOptions& opt,
                             Tolerance tol) {
  std::vector<TrajectoryRecorder> srec;
  const std::vector<SimResult> ref = Scalar(runs, opt, &srec);
  Tolerance worst{0.0, 0.0};
  for (const std::string& isa : LaneIsas()) {
    std::vector<TrajectoryRecorder> lrec;
    const std::vector<SimResult> got = Lanes(runs, opt, LaneMath::kSimd, isa, &lrec);
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const std::string where = isa + " run " + std::to_string(i);
      EXPECT_EQ(ref[i].outcome, got[i].outcome) << where;
      EXPECT_EQ(ref[i].control_steps, got[i].control_steps) << where;
      EXPECT_EQ(ref[i].b_floor_hits, got[i].b_floor_hits) << where;
      EXPECT_EQ(ref[i].integrator.accepted, got[i].integrator.accepted) << where;
      const Metrics a = MetricsOf(runs[i], srec[i]), b = MetricsOf(runs[i], lrec[i]);
      for (const MetricDef& d : kMetricTable) {
        const std::optional<double> va = a.Value(d.id), vb = b.Value(d.id);
        EXPECT_EQ(va.has_value(), vb.has_value()) << where << " " << d.name;
        if (!va || !vb) continue;
        const double rel = std::abs(*va - *vb) / std::max(std::abs(*va), 1e-300);
        double& w = d.id == MetricId::kTvU ? worst.tv_u : worst.metrics;
        w = std::max(w, *va == *vb ? 0.0 : rel);
        EXPECT_LE(rel, d.id == MetricId::kTvU ? tol.tv_u : tol.metrics)
            << where << " " << d.name << ": scalar " << *va << " lanes " << *vb;
      }
    }
  }
  return worst;
}

TEST(BatchSimulator, SpnftsmPaper41BitIdenticalWithLibmMath) {
  // 19 runs: groups of 16 + 3 (AVX-512 x2), 8 + 8 + 3 (AVX-512, AVX2 x2), 4 x 4 + 3 (AVX2),
  // 2 x 9 + 1 (SSE2) - partial groups padded.
  ExpectBitIdentical(MakeRuns(PaperController::kSpnftsm, "paper-4.1", ReferenceFilter::kFd, 19),
                     SimOptions{});
}

TEST(BatchSimulator, RbfdospnftsmAtdPaper42BitIdenticalWithLibmMath) {
  ExpectBitIdentical(
      MakeRuns(PaperController::kRbfdospnftsm, "paper-4.2", ReferenceFilter::kAtd, 9),
      SimOptions{});
}

TEST(BatchSimulator, EveryPartCombinationBitIdentical) {
  // Surfaces, reaching laws, models, observer models and filters beyond the two benchmark cases;
  // two RK4 substeps (the disturbance clock's uncached path), sensors and actuators on some lanes.
  SimOptions opt;
  opt.integrator.substeps = 2;
  for (PaperController pc : AllPaperControllers())
    for (ReferenceFilter f :
         {ReferenceFilter::kNone, ReferenceFilter::kFd, ReferenceFilter::kAtd}) {
      std::vector<LaneRun> runs = MakeRuns(pc, "paper-4.2", f, 5);
      runs[1].scenario.sensor.noise = {SensorNoiseKind::kUniform, 1e-4, 1e-3, 3};
      runs[2].scenario.sensor.resolution = 1e-4;
      runs[3].scenario.actuator.u_limit = 20.0;
      runs[3].scenario.actuator.delay = 1;
      runs[4].scenario.actuator.rate_limit = 2000.0;
      if (pc == PaperController::kRbfdospnftsm)
        for (auto& r : runs) r.controller.observer.model = ObserverModel::kEstimated;
      SCOPED_TRACE(ToString(pc) + "/" + ToString(f));
      ExpectBitIdentical(runs, opt);
    }
}

// Lanes that stop early: one falls over, one diverges through max_input, one saturates with
// fail_on_saturation; the others run to the end, all as in the scalar simulator.
std::vector<LaneRun> RunsWithFailures(PaperController pc, const std::string& sc,
                                      ReferenceFilter f) {
  std::vector<LaneRun> runs = MakeRuns(pc, sc, f, 6);
  runs[1].controller.reaching.k3 = 1e-3;  // too weak: the pendulum falls over
  runs[1].controller.reaching.k4 = 1e-3;
  runs[1].controller.surface.alpha2 = 5.0;
  runs[1].scenario.x0 = {1.2, 2.0};
  runs[3].controller.reaching.k3 = 1e7;  // huge first command: |u| > max_input below
  runs[4].scenario.actuator.u_limit = 1.0;
  return runs;
}

TEST(BatchSimulator, EarlyFailuresMaskedOutAndEqualToScalar) {
  SimOptions opt;
  opt.max_input = 1e4;
  opt.fail_on_saturation = false;
  for (auto [pc, sc, f] :
       {std::tuple{PaperController::kSpnftsm, "paper-4.1", ReferenceFilter::kFd},
        std::tuple{PaperController::kRbfdospnftsm, "paper-4.2", ReferenceFilter::kAtd}}) {
    const std::vector<LaneRun> runs = RunsWithFailures(pc, sc, f);
    std::vector<TrajectoryRecorder> rec;
    const std::vector<SimResult> ref = Scalar(runs, opt, &rec);
    // The test covers what it claims: runs 1 and 3 stop early in the scalar simulator.
    ASSERT_FALSE(ref[1].ok()) << ToString(pc);
    ASSERT_FALSE(ref[3].ok()) << ToString(pc);
    ASSERT_TRUE(ref[0].ok()) << ref[0].message;
    ExpectBitIdentical(runs, opt);
    const Tolerance w = ExpectMetricsAgree(runs, opt, SimdTolerance(pc));
    RecordProperty(ToString(pc),
                   FormatNumber("%.2g", w.metrics) + " " + FormatNumber("%.2g", w.tv_u));
  }
  opt.fail_on_saturation = true;
  const std::vector<LaneRun> runs =
      RunsWithFailures(PaperController::kSpnftsm, "paper-4.1", ReferenceFilter::kFd);
  EXPECT_EQ(Simulate(runs[4].controller, runs[4].scenario, opt).outcome, Outcome::kSaturated);
  ExpectBitIdentical(runs, opt);
}

TEST(BatchSimulator, SimdMathMetricsAgreeOnTheBenchmarkCases) {
  const Tolerance w1 =
      ExpectMetricsAgree(MakeRuns(PaperController::kSpnftsm, "paper-4.1", ReferenceFilter::kFd, 8),
                         SimOptions{}, SimdTolerance(PaperController::kSpnftsm));
  const Tolerance w2 = ExpectMetricsAgree(
      MakeRuns(PaperController::kRbfdospnftsm, "paper-4.2", ReferenceFilter::kAtd, 8), SimOptions{},
      SimdTolerance(PaperController::kRbfdospnftsm));
  RecordProperty("spnftsm", FormatNumber("%.2g", w1.metrics) + " " + FormatNumber("%.2g", w1.tv_u));
  RecordProperty("rbfdospnftsm",
                 FormatNumber("%.2g", w2.metrics) + " " + FormatNumber("%.2g", w2.tv_u));
}

TEST(BatchSimulator, SimdMathEveryControllerAgrees) {
  for (PaperController pc : AllPaperControllers())
    for (const char* sc : {"paper-4.1", "paper-4.2"}) {
      SCOPED_TRACE(ToString(pc) + "/" + sc);
      const Tolerance w = ExpectMetricsAgree(MakeRuns(pc, sc, ReferenceFilter::kFd, 4),
                                             SimOptions{}, SimdTolerance(pc));
      RecordProperty(ToString(pc) + "/" + sc,
                     FormatNumber("%.2g", w.metrics) + " " + FormatNumber("%.2g", w.tv_u));
    }
}

TEST(BatchSimulator, NoSinksAndEmptyInput) {
  const std::vector<LaneRun> runs =
      MakeRuns(PaperController::kSpnftsm, "paper-4.1", ReferenceFilter::kFd, 3);
  const std::vector<SimResult> a = SimulateLanes(runs, SimOptions{}, {}, LaneMath::kLibm);
  std::vector<TrajectoryRecorder> rec;
  const std::vector<SimResult> b = Scalar(runs, SimOptions{}, &rec);
  for (std::size_t i = 0; i < runs.size(); ++i) ExpectSameResult(b[i], a[i], std::to_string(i));
  EXPECT_TRUE(SimulateLanes({}, SimOptions{}).empty());
  EXPECT_GE(LaneWidth(), 2);
  EXPECT_EQ(LaneIsaName(), LaneIsas().front());
}

// The kSimd exp against glibc: within 3 ulp (measured: 2) over its whole finite range (both of
// its 2^n paths: |x| <= 708 and beyond, subnormal results included), +inf above 709.78, +0 below
// -745.8, NaN for NaN (every kernel the CPU runs).
TEST(BatchSimulator, SimdExpWithinThreeUlpOfLibm) {
  std::vector<double> x;
  for (int i = 0; i <= 200000; ++i) x.push_back(-745.0 + i * (709.7 + 745.0) / 200000);
  for (int i = 0; i <= 20000; ++i) x.push_back(-1.0 + i * 1e-4);  // the RBF and tanh range
  x.insert(x.end(),
           {0.0, -0.0, 1e-300, -1e-300, 709.8, 800.0, -746.0, -1e4, -745.5, -745.9, -708.2, 708.5,
            709.78, std::numeric_limits<double>::infinity(),
            -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()});
  for (const std::string& isa : LaneIsas()) {
    const std::vector<double> got = LaneExp(x, isa);
    double worst = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double want = std::exp(x[i]);
      if (std::isnan(want)) {
        EXPECT_TRUE(std::isnan(got[i])) << isa;
        continue;
      }
      if (!std::isfinite(want) || want == 0.0) {
        EXPECT_EQ(got[i], want) << isa << " x = " << x[i];
        continue;
      }
      const double ulp = std::nextafter(want, INFINITY) - want;
      worst = std::max(worst, std::abs(got[i] - want) / ulp);
    }
    EXPECT_LE(worst, 3.0) << isa;
    RecordProperty("worst_ulp_" + isa, std::to_string(worst));
  }
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(BatchSimulator, BadInputNamesTheField) {
  std::vector<LaneRun> runs =
      MakeRuns(PaperController::kSpnftsm, "paper-4.1", ReferenceFilter::kFd, 3);
  auto run = [&](const SimOptions& opt) { SimulateLanes(runs, opt); };
  SimOptions dopri;
  dopri.integrator.kind = IntegratorKind::kDopri5;
  EXPECT_EQ(ErrorOf([&] { run(dopri); }),
            "runs[0]: options.integrator.kind: lane-batched runs integrate with rk4 only");
  SimOptions probe;
  probe.jacobian_probe_every = 10;
  EXPECT_NE(ErrorOf([&] { run(probe); }).find("options.jacobian_probe_every"), std::string::npos);
  runs[2].controller.reaching.kind = ReachingKind::kExponential;
  EXPECT_EQ(ErrorOf([&] { run(SimOptions{}); }),
            "runs[2]: reaching_law: the kind differs from runs[0]");
  runs[2] = runs[0];
  runs[1].scenario.sample_time = 2e-3;
  EXPECT_EQ(ErrorOf([&] { run(SimOptions{}); }),
            "runs[1]: scenario.sample_time differs from runs[0]");
  runs[1] = runs[0];
  runs[1].controller.reaching.c2 = 1.2;
  EXPECT_EQ(ErrorOf([&] { run(SimOptions{}); }).rfind("runs[1]: ", 0), 0u);
  EXPECT_NE(ErrorOf([&] { run(SimOptions{}); }).find("c2"), std::string::npos);
  runs[1] = runs[0];
  ExpressionPlantSpec linear;
  linear.f = "-x2";
  linear.b = "1";
  runs[1].scenario.plant = linear;
  EXPECT_NE(ErrorOf([&] { run(SimOptions{}); }).find("inverted_pendulum"), std::string::npos);
  runs[1] = runs[0];
  std::vector<SampleSink*> two(2, nullptr);
  EXPECT_EQ(ErrorOf([&] { SimulateLanes(runs, SimOptions{}, two); }),
            "sinks: 2 sinks for 3 runs; give none or one per run");
  EXPECT_NE(ErrorOf([&] {
              SimulateLanes(runs, SimOptions{}, {}, LaneMath::kSimd, "neon");
            }).find("lane instruction set \"neon\""),
            std::string::npos);
}

}  // namespace
}  // namespace smctune
