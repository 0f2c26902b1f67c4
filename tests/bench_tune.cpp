// Google Benchmark: evaluations per second of the default tuning cost (RBFDOSPNFTSM with the
// differentiator, paper-4.1 + paper-4.2, iae + ise, constraints u_max<=50, tv_u<=1x,
// effort<=1x, a-priori stiffness check), at the paper's gains. One evaluation = one simulation
// per scenario. Arg(1): scenarios in sequence; Arg(2): on two threads.
//
//   ./build/tests/smctune_bench --benchmark_filter=TuneCost --benchmark_repetitions=10
//       --benchmark_report_aggregates_only=true   (one command line)
#include <benchmark/benchmark.h>

#include "cli/cli.hpp"
#include "tuner/tuning_problem.hpp"

namespace {

using namespace smctune;

void BM_TuneCost(benchmark::State& state) {
  TuneArgs args;  // the defaults of `smctune tune`
  args.threads = static_cast<int>(state.range(0));
  args.starts = 1;
  const SimulationTuningProblem p = MakeTuningProblem(args);
  const std::vector<double> u = p.setup().space.Encode(p.setup().space.base());
  for (auto _ : state) {
    const ProblemEvaluation e = p.Evaluate(u);
    benchmark::DoNotOptimize(e.cost);
    if (!e.ok) state.SkipWithError(e.failure.c_str());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TuneCost)->Name("TuneCost/default")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
