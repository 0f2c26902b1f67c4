// Google Benchmark: a full 8 s closed-loop simulation of each paper controller on each
// scenario, metrics streamed (no trajectory stored). items_per_second = RK4 steps per second.
// Accumulate: the streaming metrics alone, per sample.
// BatchSimulate/...: runs of the same controller and scenario (each lane with its own gains,
// plant, x0 and noise seed, every run's metrics streamed into one LaneMetricAccumulator, as
// EvaluateRuns does) through the lane-batched simulator
// (core/batch_simulator.hpp, default kernel, xsimd math; /libm: the bit-identical libm math;
// /<isa>: another kernel; /nometrics, beside Simulate/.../nometrics: no metric sinks, what
// streaming the metrics costs). Compare its items_per_second (runs/s) with the scalar case's
// "runs" counter (runs/s) of the same benchmark run, with the repetitions randomly interleaved
// so that a slow phase of a shared machine hits both sides:
//
//   ./build/tests/smctune_bench
//       --benchmark_filter='(Batch)?Simulate/(SPNFTSM/paper-4.1/fd|RBFDOSPNFTSM/paper-4.2/atd)$'
//       --benchmark_repetitions=20 --benchmark_enable_random_interleaving=true
//       --benchmark_report_aggregates_only=true   (one line)
//
// SimulateExpression/...: the same runs on paper-4.1 with the plant read from
// examples/plants/pendulum.json (expressions, identical results), to compare in one run;
// BatchSimulateExpression/...: those on the lanes (runs/s against the scalar case's "runs"):
//
//   ./build/tests/smctune_bench --benchmark_filter='Simulate.*/paper-4.1'
//       --benchmark_repetitions=10 --benchmark_report_aggregates_only=true   (one line)
//   ./build/tests/smctune_bench --benchmark_filter='(Batch)?SimulateExpression/'
//       --benchmark_repetitions=10 --benchmark_enable_random_interleaving=true
//       --benchmark_report_aggregates_only=true   (one line)
//
//   ./build/tests/smctune_bench --benchmark_filter=Simulate --benchmark_repetitions=10
//       --benchmark_report_aggregates_only=true   (one command line)
//
// The core-speed pair: HandLoop/SPNFTSM/paper-4.1 is the closed loop written out by hand, the
// way one would without the simulator (the law's functions called in one loop, sin(omega t) at
// every stage, no parts, sinks or checks); beside Simulate/SPNFTSM/paper-4.1/fd/nometrics it
// shows what the simulator's composition costs. It computes the same run (the benchmark stops
// with an error if its final state differs from Simulate's by more than 1e-12):
//
//   ./build/tests/smctune_bench
//       --benchmark_filter='(HandLoop/SPNFTSM/paper-4.1|Simulate/SPNFTSM/paper-4.1/fd/nometrics)$'
//       --benchmark_repetitions=20 --benchmark_enable_random_interleaving=true
//       --benchmark_report_aggregates_only=true   (one line)
#include <benchmark/benchmark.h>

#include "core/batch_simulator.hpp"
#include "core/law_parts.hpp"
#include "core/parameter_table.hpp"
#include "core/simulator.hpp"
#include "objectives/lane_metrics.hpp"
#include "objectives/metrics.hpp"
#include "results/json_io.hpp"

namespace {

using namespace smctune;

// A built-in scenario, or "expression": paper-4.1 with the plant from pendulum.json.
Scenario ScenarioNamed(const std::string& name) {
  return name == "expression"
             ? ScenarioFromJson(ReadJsonFile(std::string(SMCTUNE_SOURCE_DIR) +
                                             "/examples/plants/pendulum-scenario.json"))
             : BuiltinScenario(name);
}

void BM_Simulate(benchmark::State& state, PaperController pc, const char* scenario,
                 ReferenceFilter filter, bool metrics) {
  ControllerConfig c = PaperPreset(pc);
  c.reference_filter = filter;
  const Scenario sc = ScenarioNamed(scenario);
  const auto plant = sc.MakePlant();
  const SimOptions opt;
  long steps = 0;
  for (auto _ : state) {
    MetricAccumulator acc(sc, c.use_observer);
    const SimResult r = Simulate(*plant, c, sc, opt, metrics ? &acc : nullptr);
    benchmark::DoNotOptimize(acc.Result()[MetricId::kIse]);
    steps += r.integrator.accepted;
    if (!r.ok()) state.SkipWithError(r.message.c_str());
  }
  state.SetItemsProcessed(steps);
  state.counters["runs"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// The SPNFTSM closed loop of paper-4.1 by hand (see the top of this file); returns x1(T).
double HandLoop(const ControllerConfig& c, const Scenario& sc) {
  const GainArray g = GainsOf(c);
  const law::Structure st = law::StructureOf(c);
  const auto& pp = std::get<InvertedPendulum::Params>(sc.plant);
  const double inv_m = 1.0 / (pp.mc + pp.mp);
  const Disturbance& d = sc.disturbance;
  const double ts = sc.sample_time;
  double y[2] = {sc.x0[0], sc.x0[1]}, k1[2], k2[2], k3[2], k4[2], yt[2];
  double v1 = 0.0, v2 = 0.0;
  for (long k = 0; k < sc.Steps(); ++k) {
    const double t = static_cast<double>(k) * ts, t_next = static_cast<double>(k + 1) * ts;
    const double v = sc.reference.Eval(t).r + 0.0;
    double xd_dot, xd_ddot, s, cs, f, b;
    law::FdDerivatives(k, v, v1, v2, ts, &xd_dot, &xd_ddot);
    v2 = v1;
    v1 = v;
    law::SinCosSmall(y[0], &s, &cs);
    law::PendulumTerms(pp.g, pp.mp, pp.l, inv_m, y[1], s, cs, &f, &b);
    const law::ControlOut<double> co = law::Control(
        st, g.data(), law::ControlIn<double>{y[0] - v, y[1] - xd_dot, xd_ddot, f, b, 0.0});
    bool sat;
    const double u = law::Saturate(co.u, sc.actuator.u_limit, &sat);
    const double h = t_next - t;
    law::Rk4Step(
        [&](int stage, const double* ys, double* dy) {
          const double tt = stage == 0 ? t : stage == 3 ? t_next : t + 0.5 * h;
          double sn, cn, ff, bb, sw, cw;
          law::SinCosSmall(ys[0], &sn, &cn);
          law::PendulumTerms(pp.g, pp.mp, pp.l, inv_m, ys[1], sn, cn, &ff, &bb);
          law::SinCosAny(d.omega * tt, &sw, &cw);
          dy[0] = ys[1];
          dy[1] = ff + bb * u + (d.state_gain * sn + d.offset) + d.amplitude * sw;
        },
        2, h, y, k1, k2, k3, k4, yt);
  }
  return y[0];
}

void BM_HandLoop(benchmark::State& state) {
  const ControllerConfig c = PaperPreset(PaperController::kSpnftsm);
  const Scenario sc = BuiltinScenario("paper-4.1");
  TrajectoryRecorder rec;
  Simulate(c, sc, SimOptions{}, &rec);
  double x1_end = 0.0;
  for (auto _ : state) {
    x1_end = HandLoop(c, sc);
    benchmark::DoNotOptimize(x1_end);
  }
  // Simulate's last sample is x(T - Ts); one more step of the hand loop's own would be x(T):
  // compare the run's end through a second, one-step-shorter hand loop instead.
  Scenario shorter = sc;
  shorter.duration = sc.duration - sc.sample_time;
  const double want = rec.samples.back().x1, got = HandLoop(c, shorter);
  if (std::abs(got - want) > 1e-12 * std::max(1.0, std::abs(want)))
    state.SkipWithError("the hand-written loop does not compute Simulate's run");
  state.SetItemsProcessed(state.iterations() * sc.Steps());
  state.counters["runs"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_HandLoop)->Name("HandLoop/SPNFTSM/paper-4.1")->Unit(benchmark::kMillisecond);

// kBatchRuns runs per iteration (a multiple of every kernel's width), lane i with k3, alpha1,
// the pendulum mass and x0 scaled by 1 + 0.01 i and its own noise seed.
constexpr int kBatchRuns = 16;

void BM_BatchSimulate(benchmark::State& state, PaperController pc, const char* scenario,
                      ReferenceFilter filter, std::string isa, bool metrics) {
  std::vector<LaneRun> runs;
  for (int i = 0; i < kBatchRuns; ++i) {
    LaneRun r{PaperPreset(pc), ScenarioNamed(scenario)};
    r.controller.reference_filter = filter;
    const double f = 1.0 + 0.01 * i;
    r.controller.reaching.k3 *= f;
    r.controller.surface.alpha1 *= f;
    if (auto* p = std::get_if<InvertedPendulum::Params>(&r.scenario.plant))
      p->mp *= f;
    else
      for (auto& [name, v] : std::get<ExpressionPlantSpec>(r.scenario.plant).parameters)
        if (name == "mp") v *= f;
    r.scenario.x0[0] *= f;
    r.scenario.noise_seed = 1 + i;
    runs.push_back(std::move(r));
  }
  const SimOptions opt;
  for (auto _ : state) {
    LaneMetricAccumulator acc(runs);  // as EvaluateRuns streams a lane group's metrics
    const std::vector<SimResult> res = SimulateLanes(runs, opt, metrics ? &acc : nullptr, isa);
    for (std::size_t i = 0; i < res.size(); ++i) {
      benchmark::DoNotOptimize(acc.Result(i)[MetricId::kIse]);
      if (!res[i].ok()) state.SkipWithError(res[i].message.c_str());
    }
  }
  state.SetItemsProcessed(state.iterations() * kBatchRuns);
  state.SetLabel(LaneIsaName(isa) + " x" + std::to_string(LaneWidth(isa)));
}

// The metric accumulator alone on a recorded 8 s run (items = samples): what the streaming
// metrics add to every control step.
void BM_Accumulate(benchmark::State& state) {
  const ControllerConfig c = PaperPreset(PaperController::kRbfdospnftsm);
  const Scenario sc = BuiltinScenario("paper-4.2");
  TrajectoryRecorder rec;
  Simulate(c, sc, SimOptions{}, &rec);
  for (auto _ : state) {
    MetricAccumulator acc(sc, c.use_observer);
    SampleSink* sink = &acc;  // called through the interface, as the simulator does
    for (const Sample& s : rec.samples) sink->OnSample(s);
    benchmark::DoNotOptimize(acc.Result()[MetricId::kIse]);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(rec.samples.size()));
}
BENCHMARK(BM_Accumulate)->Name("Accumulate/RBFDOSPNFTSM/paper-4.2")->Unit(benchmark::kMicrosecond);

void Register() {
  for (PaperController pc : AllPaperControllers()) {
    for (const char* sc : {"paper-4.1", "paper-4.2"}) {
      const std::vector<ReferenceFilter> filters =
          std::string(sc) == "paper-4.1"
              ? std::vector<ReferenceFilter>{ReferenceFilter::kFd}
              : std::vector<ReferenceFilter>{ReferenceFilter::kFd, ReferenceFilter::kAtd};
      for (ReferenceFilter f : filters) {
        const std::string name = "Simulate/" + ToString(pc) + "/" + sc + "/" + ToString(f);
        const std::string batch = "Batch" + name;
        auto scalar = [&](const std::string& n, bool metrics) {
          benchmark::RegisterBenchmark(n.c_str(), BM_Simulate, pc, sc, f, metrics)
              ->Unit(benchmark::kMillisecond);
        };
        auto lanes = [&](const std::string& n, const std::string& isa, bool metrics) {
          benchmark::RegisterBenchmark(n.c_str(), BM_BatchSimulate, pc, sc, f, isa, metrics)
              ->Unit(benchmark::kMillisecond);
        };
        scalar(name, true);
        lanes(batch, "", true);
        // The two target cases also on each other kernel, and without the metric sinks (what
        // streaming the metrics costs each side).
        const bool target = (pc == PaperController::kSpnftsm && std::string(sc) == "paper-4.1") ||
                            (pc == PaperController::kRbfdospnftsm &&
                             std::string(sc) == "paper-4.2" && f == ReferenceFilter::kAtd);
        if (!target) continue;
        for (const std::string& isa : LaneIsas())
          if (isa != LaneIsaName()) lanes(batch + "/" + isa, isa, true);
        scalar(name + "/nometrics", false);
        lanes(batch + "/nometrics", "", false);
      }
    }
    // The expression pendulum (paper-4.1 with the plant from pendulum.json).
    const std::string name = "SimulateExpression/" + ToString(pc) + "/paper-4.1/fd";
    benchmark::RegisterBenchmark(name.c_str(), BM_Simulate, pc, "expression", ReferenceFilter::kFd,
                                 true)
        ->Unit(benchmark::kMillisecond);
    // The same on the lanes (the expression program per lane, its mp per lane).
    benchmark::RegisterBenchmark(("Batch" + name).c_str(), BM_BatchSimulate, pc, "expression",
                                 ReferenceFilter::kFd, std::string(), true)
        ->Unit(benchmark::kMillisecond);
  }
}

const bool registered = (Register(), true);

}  // namespace

BENCHMARK_MAIN();
