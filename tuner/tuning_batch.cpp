// A tuning problem's batch evaluation (tuning_problem.hpp): candidates x scenarios as one batch
// of work items for the BatchEvaluator (threads, MPI ranks, SIMD lanes), results in item order.
#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/math.hpp"
#include "tuner/tuning_problem.hpp"

namespace smctune {

namespace {

ProblemEvaluation ExceptionEvaluation(const char* what) {
  ProblemEvaluation pe;
  pe.ok = false;
  pe.failure = std::string("exception: ") + what;
  return pe;
}

}  // namespace

BatchEvaluator::SerialRangeFn SimulationTuningProblem::SerialRange() const {
  return [this](const std::string& payload, std::size_t begin, std::size_t end) {
    const std::size_t S = setup_.scenarios.size(), n = dim();
    std::vector<std::string> out(end - begin);
    // Items that decode go to EvaluateRuns together (lanes); the others carry their message.
    std::vector<LaneRun> runs;
    std::vector<std::size_t> slot;
    for (std::size_t i = begin; i < end; ++i) {
      try {
        const std::size_t c = i / S, s = i % S;
        if ((c + 1) * n * sizeof(double) > payload.size())
          throw std::runtime_error("work item " + std::to_string(i) + " is outside the payload");
        std::vector<double> u(n);
        std::memcpy(u.data(), payload.data() + c * n * sizeof(double), n * sizeof(double));
        runs.push_back({setup_.space.Decode(u), setup_.scenarios[s]});
        slot.push_back(i - begin);
      } catch (const std::exception& e) {
        out[i - begin] = std::string("E") + e.what();
      }
    }
    try {
      const std::vector<Evaluation> ev = EvaluateRuns(runs, setup_.sim, setup_.evaluator->lanes());
      for (std::size_t j = 0; j < ev.size(); ++j)
        out[slot[j]] = "R" + EncodeRun(ev[j].sim.outcome, ev[j].metrics);
    } catch (const std::exception&) {  // one run threw: give every run its own result
      for (std::size_t j = 0; j < runs.size(); ++j) {
        try {
          const Evaluation ev = smctune::Evaluate(runs[j].controller, runs[j].scenario, setup_.sim);
          out[slot[j]] = "R" + EncodeRun(ev.sim.outcome, ev.metrics);
        } catch (const std::exception& e) {
          out[slot[j]] = std::string("E") + e.what();
        }
      }
    }
    return out;
  };
}

SimulationTuningProblem::BatchRuns SimulationTuningProblem::RunBatch(
    const std::vector<std::vector<double>>& us) const {
  const std::size_t K = us.size(), S = setup_.scenarios.size(), n = dim();
  BatchRuns b;
  b.configs.resize(K);
  b.evals.resize(K);
  b.runs.resize(K);
  std::vector<std::size_t> survivors;
  std::string payload;
  for (std::size_t k = 0; k < K; ++k) {
    try {
      if (us[k].size() != n)
        throw InputError("point has " + std::to_string(us[k].size()) + " coordinates, expected " +
                         std::to_string(n));
      b.configs[k] = setup_.space.Decode(us[k]);
      StiffnessReport stiffness;
      b.evals[k].failure = PreCheck(b.configs[k], &stiffness);
    } catch (const std::exception& e) {
      b.evals[k] = ExceptionEvaluation(e.what());
    }
    if (!b.evals[k].failure.empty()) {
      b.evals[k].ok = false;
      continue;
    }
    survivors.push_back(k);
    payload.append(reinterpret_cast<const char*>(us[k].data()), n * sizeof(double));
  }
  std::vector<std::string> items;
  try {
    items = setup_.evaluator->RunSerialised(survivors.size() * S, payload, SerialRange());
  } catch (const std::exception& e) {  // the evaluator itself failed (items never throw)
    for (std::size_t k : survivors) b.evals[k] = ExceptionEvaluation(e.what());
    return b;
  }
  for (std::size_t j = 0; j < survivors.size(); ++j) {
    const std::size_t k = survivors[j];
    try {
      std::vector<Evaluation> runs(S);
      for (std::size_t s = 0; s < S; ++s) {
        const std::string& item = items[j * S + s];
        if (item.empty() || item[0] != 'R')
          throw std::runtime_error(item.empty() ? "empty work item" : item.substr(1));
        DecodeRun(item.substr(1), &runs[s].sim.outcome, &runs[s].metrics);
      }
      b.runs[k] = std::move(runs);
    } catch (const std::exception& e) {
      b.evals[k] = ExceptionEvaluation(e.what());
    }
  }
  return b;
}

std::vector<ProblemEvaluation> SimulationTuningProblem::EvaluateBatch(
    const std::vector<std::vector<double>>& us) const {
  BatchRuns b = RunBatch(us);
  for (std::size_t k = 0; k < us.size(); ++k)
    if (!b.runs[k].empty()) Combine(b.configs[k], b.runs[k], &b.evals[k]);
  return std::move(b.evals);
}

}  // namespace smctune
