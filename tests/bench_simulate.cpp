// Google Benchmark: a full 8 s closed-loop simulation of each paper controller on each
// scenario, metrics streamed (no trajectory stored). items_per_second = RK4 steps per second.
// Accumulate: the streaming metrics alone, per sample.
// SimulateExpression/...: the same runs on paper-4.1 with the plant read from
// examples/plants/pendulum.json (muParser expressions, identical results), to compare in one run:
//
//   ./build/tests/smctune_bench --benchmark_filter='Simulate.*/paper-4.1'
//       --benchmark_repetitions=10 --benchmark_report_aggregates_only=true   (one line)
//
//   ./build/tests/smctune_bench --benchmark_filter=Simulate --benchmark_repetitions=10
//       --benchmark_report_aggregates_only=true   (one command line)
#include <benchmark/benchmark.h>

#include "core/simulator.hpp"
#include "objectives/metrics.hpp"
#include "results/json_io.hpp"

namespace {

using namespace smctune;

void BM_Simulate(benchmark::State& state, PaperController pc, const char* scenario,
                 ReferenceFilter filter) {
  ControllerConfig c = PaperPreset(pc);
  c.reference_filter = filter;
  const Scenario sc =
      std::string(scenario) == "expression"
          ? ScenarioFromJson(ReadJsonFile(std::string(SMCTUNE_SOURCE_DIR) +
                                          "/examples/plants/pendulum-scenario.json"))
          : BuiltinScenario(scenario);
  const auto plant = sc.MakePlant();
  const SimOptions opt;
  long steps = 0;
  for (auto _ : state) {
    MetricAccumulator acc(sc.sample_time, sc.metrics, c.use_observer);
    const SimResult r = Simulate(*plant, c, sc, opt, &acc);
    benchmark::DoNotOptimize(acc.Result().ise);
    steps += r.integrator.accepted;
    if (!r.ok()) state.SkipWithError(r.message.c_str());
  }
  state.SetItemsProcessed(steps);
}

// The metric accumulator alone on a recorded 8 s run (items = samples): what the streaming
// metrics add to every control step.
void BM_Accumulate(benchmark::State& state) {
  const ControllerConfig c = PaperPreset(PaperController::kRbfdospnftsm);
  const Scenario sc = BuiltinScenario("paper-4.2");
  TrajectoryRecorder rec;
  Simulate(c, sc, SimOptions{}, &rec);
  for (auto _ : state) {
    MetricAccumulator acc(sc.sample_time, sc.metrics, c.use_observer);
    SampleSink* sink = &acc;  // called through the interface, as the simulator does
    for (const Sample& s : rec.samples) sink->OnSample(s);
    benchmark::DoNotOptimize(acc.Result().ise);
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
        benchmark::RegisterBenchmark(name.c_str(), BM_Simulate, pc, sc, f)
            ->Unit(benchmark::kMillisecond);
      }
    }
    // The expression pendulum (paper-4.1 with the plant from pendulum.json).
    const std::string name = "SimulateExpression/" + ToString(pc) + "/paper-4.1/fd";
    benchmark::RegisterBenchmark(name.c_str(), BM_Simulate, pc, "expression", ReferenceFilter::kFd)
        ->Unit(benchmark::kMillisecond);
  }
}

const bool registered = (Register(), true);

}  // namespace

BENCHMARK_MAIN();
