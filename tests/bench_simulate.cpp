// Google Benchmark: a full 8 s closed-loop simulation of each paper controller on each
// scenario, metrics streamed (no trajectory stored). items_per_second = RK4 steps per second.
//
//   ./build/tests/smctune_bench --benchmark_filter=Simulate --benchmark_repetitions=10
//       --benchmark_report_aggregates_only=true   (one command line)
#include <benchmark/benchmark.h>

#include "core/simulator.hpp"
#include "objectives/metrics.hpp"

namespace {

using namespace smctune;

void BM_Simulate(benchmark::State& state, PaperController pc, const char* scenario,
                 ReferenceFilter filter) {
  ControllerConfig c = PaperPreset(pc);
  c.reference_filter = filter;
  const Scenario sc = BuiltinScenario(scenario);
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
  }
}

const bool registered = (Register(), true);

}  // namespace

BENCHMARK_MAIN();
