// Lane-batched simulation (core/batch_simulator.hpp) against the scalar simulator: every sample
// and every SimResult field is bit-identical on every kernel the CPU runs, for every paper
// preset, every structure kind of the enum tables, and runs that differ in every gain of the
// parameter table, plant and design parameters, x0, disturbance, noise seed, actuator and
// sensor, including lanes that fail early (masked out from then on). The law's math functions
// give the scalar instantiation's bits on every kernel.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <tuple>

#include "core/batch_simulator.hpp"
#include "core/law_math.hpp"
#include "core/math.hpp"
#include "core/parameters.hpp"
#include "core/plant_expression.hpp"
#include "core/scenario.hpp"
#include "objectives/metrics.hpp"
#include "results/run_io.hpp"

namespace smctune {
namespace {

// Run i's value of a gain: v scaled by 1 + 0.013 i (alternating sign of the change per gain),
// or v itself where that leaves the gain's domain.
double Perturbed(const ParameterInfo& p, double v, int i, std::size_t row) {
  const double f = 1.0 + (row % 2 ? 0.013 : -0.011) * i;
  return CheckDomain(p, v * f, nullptr) ? v * f : v;
}

// n runs of one structure: run i perturbs every gain of the parameter table, the RBF widths,
// the plant, x0, the disturbance and the noise seed; every third run has the nominal design
// model.
std::vector<LaneRun> MakeRuns(const ControllerConfig& base, const std::string& scenario,
                              ReferenceFilter filter, int n) {
  std::vector<LaneRun> runs;
  for (int i = 0; i < n; ++i) {
    LaneRun r{base, BuiltinScenario(scenario)};
    ControllerConfig& c = r.controller;
    c.reference_filter = filter;
    const std::span<const ParameterInfo> table = GainParameters();
    for (std::size_t row = 0; row < table.size(); ++row)
      table[row].Set(c, Perturbed(table[row], table[row].Get(base), i, row));
    if (!(c.surface.gamma > c.surface.q_over_p)) c.surface.gamma = base.surface.gamma;
    for (double& w : c.rbf.widths) w *= 1.0 + 0.02 * i;
    std::string err;
    EXPECT_TRUE(c.IsValid(&err)) << err;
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
std::vector<LaneRun> MakeRuns(PaperController pc, const std::string& scenario,
                              ReferenceFilter filter, int n) {
  return MakeRuns(PaperPreset(pc), scenario, filter, n);
}

std::vector<SimResult> Scalar(const std::vector<LaneRun>& runs, const SimOptions& opt,
                              std::vector<TrajectoryRecorder>* rec) {
  std::vector<SimResult> out;
  rec->assign(runs.size(), {});
  for (std::size_t i = 0; i < runs.size(); ++i)
    out.push_back(Simulate(runs[i].controller, runs[i].scenario, opt, &(*rec)[i]));
  return out;
}

std::vector<SimResult> Lanes(const std::vector<LaneRun>& runs, const SimOptions& opt,
                             const std::string& isa, std::vector<TrajectoryRecorder>* rec) {
  rec->assign(runs.size(), {});
  std::vector<SampleSink*> sinks;
  for (auto& r : *rec) sinks.push_back(&r);
  return SimulateLanes(runs, opt, sinks, isa);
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

// Every kernel the CPU runs: bit-identical samples and results.
void ExpectBitIdentical(const std::vector<LaneRun>& runs, const SimOptions& opt) {
  std::vector<TrajectoryRecorder> srec;
  const std::vector<SimResult> ref = Scalar(runs, opt, &srec);
  for (const std::string& isa : LaneIsas()) {
    std::vector<TrajectoryRecorder> lrec;
    const std::vector<SimResult> got = Lanes(runs, opt, isa, &lrec);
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

TEST(BatchSimulator, SpnftsmPaper41BitIdentical) {
  // 19 runs: groups of 16 + 3 (AVX-512 x2), 8 + 8 + 3 (AVX-512, AVX2 x2), 4 x 4 + 3 (AVX2),
  // 2 x 9 + 1 (SSE2) - partial groups padded.
  ExpectBitIdentical(MakeRuns(PaperController::kSpnftsm, "paper-4.1", ReferenceFilter::kFd, 19),
                     SimOptions{});
}

TEST(BatchSimulator, RbfdospnftsmAtdPaper42BitIdentical) {
  ExpectBitIdentical(
      MakeRuns(PaperController::kRbfdospnftsm, "paper-4.2", ReferenceFilter::kAtd, 9),
      SimOptions{});
}

// Every structure the tables name: each paper preset with each reference filter, and every
// surface kind x reaching-law kind x model kind x observer (off, design, estimated) on top of
// SPNFTSM's gains; two RK4 substeps (the disturbance clock's uncached path), sensors and
// actuators on some lanes. One test per reference filter, so that each stays within CTest's
// timeout under the sanitizers (the three together took over 600 s there).
void EveryPartCombination(ReferenceFilter f) {
  SimOptions opt;
  opt.integrator.substeps = 2;
  auto check = [&](const ControllerConfig& c, const std::string& what) {
    std::vector<LaneRun> runs = MakeRuns(c, "paper-4.2", f, 5);
    for (LaneRun& r : runs) r.scenario.duration = 3.0;  // 29 structures: the first 3 s of each
    runs[1].scenario.sensor.noise = {SensorNoiseKind::kUniform, 1e-4, 1e-3, 3};
    runs[2].scenario.sensor.resolution = 1e-4;
    runs[3].scenario.actuator.u_limit = 20.0;
    runs[3].scenario.actuator.delay = 1;
    runs[4].scenario.actuator.rate_limit = 2000.0;
    SCOPED_TRACE(what + "/" + ToString(f));
    ExpectBitIdentical(runs, opt);
  };
  int cases = 0;
  for (PaperController pc : AllPaperControllers()) {
    check(PaperPreset(pc), ToString(pc));
    ++cases;
  }
  for (const auto& sk : kSurfaceKindNames)
    for (const auto& rk : kReachingKindNames)
      for (const auto& mk : kModelKindNames)
        for (int obs = 0; obs < 3; ++obs) {
          ControllerConfig c = PaperPreset(PaperController::kSpnftsm);
          c.surface.kind = sk.value;
          c.reaching.kind = rk.value;
          c.model = mk.value;
          c.use_observer = obs > 0;
          c.observer.model = obs == 2 ? ObserverModel::kEstimated : ObserverModel::kDesign;
          check(c, std::string(sk.name) + "/" + std::string(rk.name) + "/" + std::string(mk.name) +
                       "/obs" + std::to_string(obs));
          ++cases;
        }
  EXPECT_EQ(cases,
            static_cast<int>(AllPaperControllers().size()) +
                static_cast<int>(std::size(kSurfaceKindNames) * std::size(kReachingKindNames) *
                                 std::size(kModelKindNames)) *
                    3);
}

TEST(BatchSimulator, EveryPartCombinationBitIdenticalWithoutFilter) {
  EveryPartCombination(ReferenceFilter::kNone);
}
TEST(BatchSimulator, EveryPartCombinationBitIdenticalWithFd) {
  EveryPartCombination(ReferenceFilter::kFd);
}
TEST(BatchSimulator, EveryPartCombinationBitIdenticalWithAtd) {
  EveryPartCombination(ReferenceFilter::kAtd);
}

TEST(BatchSimulator, EveryReferenceFilterHasItsCombinationTest) {
  // The three tests above name the filters one by one: a new filter must get its own.
  EXPECT_EQ(std::size(kReferenceFilterNames), 3u);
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

// Expression plants (examples/plants/) on the lanes: runs whose parameters differ (as an
// ensemble's plant.* uncertainties do), with x0, noise seeds, sensors, delays and an expression
// design model that differ per run, bit-identical to the scalar expression runs for every paper
// controller; on the DC motor the RBF controllers leave the valid region within milliseconds,
// on the pendulum weak gains let it leave |x1| < pi/2 (masked out, the scalar outcome).
std::vector<LaneRun> ExpressionRuns(const std::string& file, const ControllerConfig& c,
                                    ReferenceFilter rf, int n) {
  const Scenario base = LoadScenario(std::string(SMCTUNE_SOURCE_DIR) + "/examples/plants/" + file);
  std::vector<LaneRun> runs;
  for (int i = 0; i < n; ++i) {
    LaneRun r{c, base};
    r.controller.reference_filter = rf;
    Scenario& sc = r.scenario;
    auto& spec = std::get<ExpressionPlantSpec>(sc.plant);
    for (std::size_t j = 0; j < spec.parameters.size(); ++j)
      spec.parameters[j].second *= 1.0 + 0.02 * static_cast<double>((i + j) % 5) - 0.04;
    if (i % 3 == 1) sc.design_model = base.plant;  // the nominal expression as design model
    sc.x0[0] = base.x0[0] * (1.0 - 0.1 * i);
    sc.noise_seed = 7 + i;
    if (i % 2 == 1)
      sc.sensor.noise = {SensorNoiseKind::kUniform, 1e-4, 1e-3, static_cast<std::uint64_t>(3 + i)};
    if (i % 4 == 2) sc.actuator.delay = 1;
    runs.push_back(std::move(r));
  }
  return runs;
}

// Every reference kind, shared by the lanes of a group (evaluated once per instant) or one per
// lane, gives the scalar run's bits.
TEST(BatchSimulator, EveryReferenceKindBitIdentical) {
  std::vector<ReferenceSpec> refs(6);
  refs[0].kind = ReferenceKind::kStep;
  refs[0].time = 1.0;
  refs[0].size = 0.1;
  refs[1].kind = ReferenceKind::kRamp;
  refs[1].time = 0.5;
  refs[1].slope = 0.03;
  refs[2].kind = ReferenceKind::kSine;
  refs[2].sines = {{0.1, 0.5, 0.0}, {0.02, 2.0, 1.0}};
  refs[3].kind = ReferenceKind::kTable;
  refs[3].points = {{0.0, 0.0}, {1.0, 0.1}, {3.0, -0.1}, {5.0, 0.0}};
  refs[4].SetExpression("0.1*(1 - exp(-2*t)) + 0.02*sin(3*t)");  // central differences
  refs[5].SetExpression("0.1*sin(t)", "0.1*cos(t)", "-0.1*sin(t)");
  for (const ReferenceSpec& ref : refs) {
    SCOPED_TRACE(ToString(ref.kind));
    std::vector<LaneRun> runs =
        MakeRuns(PaperController::kRbfdospnftsm, "paper-4.1", ReferenceFilter::kAtd, 5);
    for (LaneRun& r : runs) r.scenario.reference = ref;
    ExpectBitIdentical(runs, SimOptions{});
  }
  // Runs whose references differ share a group too: each lane evaluates its own, with the
  // filter that takes the clean derivatives (none) and the ones that filter the samples.
  for (ReferenceFilter f : {ReferenceFilter::kNone, ReferenceFilter::kFd, ReferenceFilter::kAtd}) {
    SCOPED_TRACE(ToString(f));
    std::vector<LaneRun> mixed = MakeRuns(PaperController::kRbfdospnftsm, "paper-4.1", f, 7);
    for (std::size_t i = 0; i < mixed.size(); ++i) mixed[i].scenario.reference = refs[i % 6];
    mixed[6].scenario.reference.size = 0.05;  // two steps of different sizes
    EXPECT_EQ(LaneStructureError(mixed[0], mixed[6], SimOptions{}), "");
    ExpectBitIdentical(mixed, SimOptions{});
  }
}

TEST(BatchSimulator, ExpressionPlantsBitIdentical) {
  for (PaperController pc : AllPaperControllers()) {
    SCOPED_TRACE(ToString(pc));
    const ReferenceFilter rf =
        pc == PaperController::kRbfdospnftsm ? ReferenceFilter::kAtd : ReferenceFilter::kFd;
    ExpectBitIdentical(ExpressionRuns("pendulum-scenario.json", PaperPreset(pc), rf, 9),
                       SimOptions{});
    ExpectBitIdentical(ExpressionRuns("dc-motor-scenario.json", PaperPreset(pc), rf, 5),
                       SimOptions{});
  }
  // The built-in plant with an expression design model (Simulate's generic path: the region of
  // the true plant, valid everywhere, instead of the fall angle).
  std::vector<LaneRun> mixed =
      ExpressionRuns("pendulum-scenario.json", PaperPreset(PaperController::kRbfdospnftsm),
                     ReferenceFilter::kFd, 5);
  for (LaneRun& r : mixed) {
    r.scenario.design_model = r.scenario.plant;
    r.scenario.plant = InvertedPendulum::Params{};
  }
  ExpectBitIdentical(mixed, SimOptions{});
  // Every kind of instruction on the lanes: the ternary (a select), comparisons, sin/cos of x2
  // and of an expression, abs, min, libm calls lane by lane (tanh, exp, sqrt, pow, atan2).
  std::vector<LaneRun> exotic = ExpressionRuns(
      "pendulum-scenario.json", PaperPreset(PaperController::kSpnftsm), ReferenceFilter::kFd, 6);
  for (LaneRun& r : exotic) {
    auto& spec = std::get<ExpressionPlantSpec>(r.scenario.plant);
    spec.f =
        "g*sin(x1) - (x1 > 0 ? mp : l)*x2*(1 + tanh(x1)) + min(x1, 0.1)*abs(sin(x2)) - "
        "x1^2.5*(x1 >= 0) + 0.1*atan2(x2, 1 + x1*x1) + cos(2*x1)*mc*0.01";
    spec.b = "(1 + 0.1*cos(x2) + 0.1*sqrt(1 + x1^2) + 0.1*exp(-x1*x1)) * mc";
    r.scenario.design_model.reset();
    r.scenario.duration = 2.0;
  }
  std::vector<TrajectoryRecorder> erec;
  const std::vector<SimResult> eres = Scalar(exotic, SimOptions{}, &erec);
  EXPECT_GT(eres[0].control_steps, 1000) << eres[0].message;  // the instructions ran
  ExpectBitIdentical(exotic, SimOptions{});
  ControllerConfig weak = PaperPreset(PaperController::kSpnftsm);
  weak.reaching.k3 = 1e-3;
  weak.reaching.k4 = 1e-3;
  std::vector<LaneRun> falling =
      ExpressionRuns("pendulum-scenario.json", weak, ReferenceFilter::kFd, 5);
  for (LaneRun& r : falling)
    r.scenario.x0[0] = 1.45 + 0.02 * static_cast<double>(r.scenario.noise_seed % 3);
  std::vector<TrajectoryRecorder> rec;
  const std::vector<SimResult> res = Scalar(falling, SimOptions{}, &rec);
  EXPECT_EQ(res[0].outcome, Outcome::kLeftValidRegion) << res[0].message;
  ExpectBitIdentical(falling, SimOptions{});
}

// A time-varying plant (f, b and valid read t; the design model of some runs too) with a
// disturbance expression over t, x1 and x2: the lanes give the scalar run's bits for every paper
// controller; runs whose disturbance expressions differ cannot share a group.
TEST(BatchSimulator, TimeVaryingPlantAndDisturbanceExpressionBitIdentical) {
  for (PaperController pc : AllPaperControllers()) {
    SCOPED_TRACE(ToString(pc));
    const ReferenceFilter rf =
        pc == PaperController::kRbfdospnftsm ? ReferenceFilter::kAtd : ReferenceFilter::kFd;
    std::vector<LaneRun> runs = ExpressionRuns("pendulum-scenario.json", PaperPreset(pc), rf, 6);
    for (LaneRun& r : runs) {
      auto& spec = std::get<ExpressionPlantSpec>(r.scenario.plant);
      spec.f = "(" + spec.f + ") * (1 + 0.2*sin(3*t)) - (t > 2 ? 0.5*x2 : 0)";
      spec.b = "(" + spec.b + ") * (1 + 0.1*t)";
      spec.valid = "abs(x1) < 1.5 + 0.01*t";
      if (r.scenario.design_model) r.scenario.design_model = spec;
      r.scenario.disturbance.SetExpression("0.3*sin(2*t) + 0.1*x2*cos(x1) + (t > 1 ? 0.5 : 0)");
    }
    std::vector<TrajectoryRecorder> rec;
    const std::vector<SimResult> res = Scalar(runs, SimOptions{}, &rec);
    EXPECT_GT(res[0].control_steps, 1000) << res[0].message;
    ExpectBitIdentical(runs, SimOptions{});
  }
  std::vector<LaneRun> mixed =
      MakeRuns(PaperController::kSpnftsm, "paper-4.1", ReferenceFilter::kFd, 2);
  mixed[0].scenario.disturbance.SetExpression("sin(t)");
  mixed[1].scenario.disturbance.SetExpression("sin(2*t)");
  EXPECT_EQ(LaneStructureError(mixed[0], mixed[1], SimOptions{}),
            "scenario.disturbance.expression: differs from runs[0]'s (lanes share one program)");
}

// From rest on a zero reference the law's bracket is exactly 0 and u = -0 / b_hat = -0: the
// lanes' negation flips the sign bit as the scalar one does (xsimd's AVX-512 0 - x gave +0).
TEST(BatchSimulator, FromRestTheZerosSignsBitIdentical) {
  std::vector<LaneRun> runs(
      3, LaneRun{PaperPreset(PaperController::kNtsm), BuiltinScenario("paper-4.1")});
  for (LaneRun& r : runs) {
    r.scenario.x0 = {0.0, 0.0};
    r.scenario.disturbance.amplitude = 0.0;
    r.scenario.disturbance.state_gain = 0.0;
  }
  std::vector<TrajectoryRecorder> rec;
  Scalar(runs, SimOptions{}, &rec);
  ASSERT_TRUE(std::signbit(rec[0].samples.at(0).u_cmd));  // the case this test is about
  ExpectBitIdentical(runs, SimOptions{});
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
  }
  opt.fail_on_saturation = true;
  const std::vector<LaneRun> runs =
      RunsWithFailures(PaperController::kSpnftsm, "paper-4.1", ReferenceFilter::kFd);
  EXPECT_EQ(Simulate(runs[4].controller, runs[4].scenario, opt).outcome, Outcome::kSaturated);
  ExpectBitIdentical(runs, opt);
}

TEST(BatchSimulator, NoSinksAndEmptyInput) {
  const std::vector<LaneRun> runs =
      MakeRuns(PaperController::kSpnftsm, "paper-4.1", ReferenceFilter::kFd, 3);
  const std::vector<SimResult> a = SimulateLanes(runs, SimOptions{});
  std::vector<TrajectoryRecorder> rec;
  const std::vector<SimResult> b = Scalar(runs, SimOptions{}, &rec);
  for (std::size_t i = 0; i < runs.size(); ++i) ExpectSameResult(b[i], a[i], std::to_string(i));
  EXPECT_TRUE(SimulateLanes({}, SimOptions{}).empty());
  EXPECT_GE(LaneWidth(), 2);
  EXPECT_EQ(LaneIsaName(), LaneIsas().front());
}

// The law's math functions on every kernel give the scalar instantiation's bits, over each
// function's range and at its special values (their accuracy: tests/test_core_law_math.cpp).
TEST(BatchSimulator, LawMathBitIdenticalOnEveryKernel) {
  std::vector<double> x;
  for (int i = 0; i <= 100000; ++i) x.push_back(-745.0 + i * (709.7 + 745.0) / 100000);
  for (int i = 0; i <= 20000; ++i) x.push_back(-1.6 + i * 1.6e-4);  // angles, RBF and tanh
  for (int i = 0; i <= 20000; ++i) x.push_back(std::ldexp(1.0, -1074 + i * 2098 / 20000));
  constexpr double kInf = std::numeric_limits<double>::infinity();
  x.insert(x.end(), {0.0,
                     -0.0,
                     1e-300,
                     -1e-300,
                     4e-320,
                     709.8,
                     800.0,
                     -746.0,
                     -1e4,
                     -745.5,
                     -745.9,
                     -708.2,
                     708.5,
                     709.78,
                     1.5707963267948966,
                     0.7853981633974483,
                     0.55,
                     0.02,
                     2e6,
                     -3e7,
                     kInf,
                     -kInf,
                     std::numeric_limits<double>::quiet_NaN()});
  const std::pair<LaneMathFn, std::function<double(double)>> fns[] = {
      {LaneMathFn::kExp, [](double v) { return law::Exp(v); }},
      {LaneMathFn::kLog, [](double v) { return law::Log(v); }},
      {LaneMathFn::kTanh, [](double v) { return law::Tanh(v); }},
      {LaneMathFn::kSin,
       [](double v) {
         double s, c;
         law::SinCosSmall(v, &s, &c);
         return s;
       }},
      {LaneMathFn::kCos,
       [](double v) {
         double s, c;
         law::SinCosSmall(v, &s, &c);
         return c;
       }},
      {LaneMathFn::kSinAny,
       [](double v) {
         double s, c;
         law::SinCosAny(v, &s, &c);
         return s;
       }},
      {LaneMathFn::kCosAny, [](double v) {
         double s, c;
         law::SinCosAny(v, &s, &c);
         return c;
       }}};
  for (const std::string& isa : LaneIsas())
    for (const auto& [fn, scalar] : fns) {
      const std::vector<double> got = LaneMathValues(fn, x, isa);
      long differ = 0;
      for (std::size_t i = 0; i < x.size(); ++i)
        if (!Same(got[i], scalar(x[i])) && differ++ < 3)
          ADD_FAILURE() << isa << " fn " << static_cast<int>(fn) << " x = " << x[i] << ": lanes "
                        << got[i] << " scalar " << scalar(x[i]);
      EXPECT_EQ(differ, 0) << isa << " fn " << static_cast<int>(fn);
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
  EXPECT_EQ(ErrorOf([&] { run(SimOptions{}); }),
            "runs[1]: scenario.plant: the plant type differs from runs[0]");
  std::vector<LaneRun> expr(2, runs[1]);
  linear.f = "-x2 - x1";
  expr[1].scenario.plant = linear;
  EXPECT_EQ(ErrorOf([&] { SimulateLanes(expr, SimOptions{}); }),
            "runs[1]: scenario.plant: the compiled f and b differ from runs[0]'s (lanes share one "
            "program: the same expressions, folded alike)");
  expr[1] = expr[0];
  expr[1].scenario.design_model = InvertedPendulum::Params{};
  EXPECT_EQ(ErrorOf([&] { SimulateLanes(expr, SimOptions{}); }),
            "runs[1]: scenario.design_model: the plant type differs from runs[0]");
  runs[1] = runs[0];
  std::vector<SampleSink*> two(2, nullptr);
  EXPECT_EQ(ErrorOf([&] { SimulateLanes(runs, SimOptions{}, two); }),
            "sinks: 2 sinks for 3 runs; give none or one per run");
  EXPECT_NE(ErrorOf([&] {
              SimulateLanes(runs, SimOptions{}, {}, "neon");
            }).find("lane instruction set \"neon\""),
            std::string::npos);
}

}  // namespace
}  // namespace smctune
