// The objectives problem of a Pareto front (tuner/pareto.hpp ParetoProblem): per evaluation
// the ratio of each cost term to the paper's gains, the raw metrics of every group and the
// constraints' values, from one batch of simulations.

#include <algorithm>
#include <cmath>
#include <exception>

#include "core/math.hpp"
#include "tuner/pareto.hpp"

namespace smctune {

ParetoProblem::ParetoProblem(const SimulationTuningProblem& inner) : inner_(inner) {
  for (const CostTerm& t : inner.setup().cost.terms) objectives_.push_back(t.metric);
  if (objectives_.size() < 2)
    throw InputError("a Pareto front needs at least 2 objectives, got " +
                     std::to_string(objectives_.size()));
}

std::vector<std::string> ParetoProblem::extra_names() const {
  std::vector<std::string> out;
  for (const std::string& m : objectives_) out.push_back("ratio." + m);
  for (const ScenarioGroup& g : inner_.groups())
    for (const std::string& m : objectives_) out.push_back(g.name + "." + m);
  for (const std::string& c : inner_.constraint_names()) out.push_back("value of " + c);
  return out;
}

ProblemEvaluation ParetoProblem::Evaluate(const std::vector<double>& u) const {
  return EvaluateBatch({u}).front();
}

std::vector<ProblemEvaluation> ParetoProblem::EvaluateBatch(
    const std::vector<std::vector<double>>& us) const {
  SimulationTuningProblem::BatchRuns b = inner_.RunBatch(us);
  for (std::size_t k = 0; k < us.size(); ++k) {
    ProblemEvaluation& pe = b.evals[k];
    if (b.runs[k].empty()) continue;  // no simulation: the pre-check's failure
    try {
      inner_.Combine(b.configs[k], b.runs[k], &pe);
      pe.extras.clear();
      if (!pe.ok) continue;
      std::vector<long> failed;
      const std::vector<Metrics> mg = inner_.GroupMetrics(b.runs[k], &failed);
      const std::vector<Metrics>& paper = inner_.paper_group_metrics();
      const std::vector<double>& d = inner_.group_durations();
      pe.cost = 0.0;
      for (const std::string& m : objectives_) {
        CostSpec one;
        one.terms = {{m, 1.0}};
        pe.extras.push_back(CompositeCost(one, mg, paper, d));
        pe.cost += pe.extras.back();
      }
      for (std::size_t g = 0; g < mg.size(); ++g)
        for (const std::string& m : objectives_) pe.extras.push_back(mg[g].Get(m, d[g]));
      for (const MetricConstraint& con : inner_.setup().cost.constraints)
        for (std::size_t g = 0; g < mg.size(); ++g)
          pe.extras.push_back(mg[g].Get(con.metric, d[g]));
      if (!std::all_of(pe.extras.begin(), pe.extras.end(),
                       [](double v) { return std::isfinite(v); })) {
        pe.ok = false;
        pe.failure = "non_finite";
      }
    } catch (const std::exception& e) {
      pe = ProblemEvaluation{};
      pe.ok = false;
      pe.failure = std::string("exception: ") + e.what();
    }
  }
  return std::move(b.evals);
}

}  // namespace smctune
