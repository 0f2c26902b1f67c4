// Google Benchmark: evaluations per second of the default tuning cost (RBFDOSPNFTSM with the
// differentiator, paper-4.1 + paper-4.2, iae + ise, constraints u_max<=50, tv_u<=1x,
// effort<=1x, a-priori stiffness check), at the paper's gains. One evaluation = one simulation
// per scenario. Arg(1): scenarios in sequence; Arg(2): on two threads.
//
//   ./build/tests/smctune_bench --benchmark_filter=TuneCost --benchmark_repetitions=10
//       --benchmark_report_aggregates_only=true   (one command line)
#include <benchmark/benchmark.h>

#include <algorithm>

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
BENCHMARK(BM_TuneCost)
    ->Name("TuneCost/default")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// One pagmo-sized generation (12 candidates around the paper's gains, seeded) through
// SimulationTuningProblem::EvaluateBatch: 24 (candidate, scenario) simulations per batch on
// Arg(0) batch threads. items = evaluations.
//   ./build/tests/smctune_bench --benchmark_filter=TuneBatch --benchmark_repetitions=10
void BM_TuneBatch(benchmark::State& state) {
  TuneArgs args;
  args.starts = 1;
  args.batch_threads = static_cast<int>(state.range(0));
  const SimulationTuningProblem p = MakeTuningProblem(args);
  const std::vector<double> u0 = p.setup().space.Encode(p.setup().space.base());
  std::vector<std::vector<double>> xs(12, u0);
  unsigned long long h = 7;
  for (std::size_t k = 1; k < xs.size(); ++k)
    for (double& v : xs[k]) {
      h = h * 6364136223846793005ULL + 1442695040888963407ULL;
      v = std::clamp(v + 0.02 * (static_cast<double>(h >> 11) / 9007199254740992.0 - 0.5), 0.0,
                     1.0);
    }
  for (auto _ : state) {
    const std::vector<ProblemEvaluation> e = p.EvaluateBatch(xs);
    benchmark::DoNotOptimize(e.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(xs.size()));
}
BENCHMARK(BM_TuneBatch)
    ->Name("TuneBatch/generation12")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
