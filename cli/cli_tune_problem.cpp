// `smctune tune`'s problem: the tuning problem and the options from tune's arguments
// (MakeTuningProblem, shared with pareto and sensitivity; MakeTuneOptions).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string_view>
#include <unordered_set>
#include <variant>

#include "cli/cli.hpp"
#include "cli/cli_sample.hpp"
#include "core/math.hpp"
#include "results/ensemble.hpp"
#include "results/json_io.hpp"
#include "tuner/tune.hpp"
#include "tuner/tuning_problem.hpp"

namespace smctune {

namespace {

double ParseBound(const std::string& text, const std::string& whole) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v))
    throw InputError("--bounds " + whole + ": \"" + text + "\" is not a finite number");
  return v;
}

// --bounds NAME=LO:HI[:log|:linear], each applied to its free parameter.
void ApplyBounds(const std::vector<std::string>& bounds, std::vector<FreeParameter>* free_params) {
  std::vector<FreeParameter>& free = *free_params;
  for (const std::string& b : bounds) {
    const auto eq = b.find('=');
    if (eq == std::string::npos)
      throw InputError("--bounds " + b + " must read NAME=LO:HI[:log|:linear]");
    const std::string name = ParameterSpace::Canonical(b.substr(0, eq));
    std::vector<std::string> parts;
    std::stringstream ss(b.substr(eq + 1));
    std::string item;
    while (std::getline(ss, item, ':')) parts.push_back(item);
    if (parts.size() < 2 || parts.size() > 3)
      throw InputError("--bounds " + b + " must read NAME=LO:HI[:log|:linear]");
    auto it = std::find_if(free.begin(), free.end(),
                           [&](const FreeParameter& f) { return f.name == name; });
    if (it == free.end())
      throw InputError("--bounds " + b + ": parameter " + name + " is not free (see --free)");
    it->lo = ParseBound(parts[0], b);
    it->hi = ParseBound(parts[1], b);
    if (parts.size() == 3) {
      if (parts[2] == "log")
        it->scale = Scale::kLog;
      else if (parts[2] == "linear")
        it->scale = Scale::kLinear;
      else
        throw InputError("--bounds " + b + ": scale must be log or linear");
    }
  }
}

}  // namespace

std::vector<std::string> SplitComma(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

int TuneArgs::ResolvedBatchThreads() const {
  if (batch_threads < 0 || batch_threads > 256)
    throw InputError("--batch-threads = " + std::to_string(batch_threads) +
                     " violates 0 <= --batch-threads <= 256 (0: the threads left over by the "
                     "starts)");
  if (batch_threads > 0) return batch_threads;
  const int s = std::max(1, starts), t = std::max(1, threads);
  return std::max(1, t / std::min(t, s));
}

std::optional<std::string> DefaultInputConstraint(const std::vector<Scenario>& scenarios) {
  if (scenarios.empty()) return std::nullopt;
  const bool pendulum = std::all_of(scenarios.begin(), scenarios.end(), [](const Scenario& s) {
    return std::holds_alternative<InvertedPendulum::Params>(s.plant);
  });
  if (pendulum) return "u_max<=50";
  double limit = 0.0;
  for (const Scenario& s : scenarios) {
    if (!std::isfinite(s.actuator.u_limit)) return std::nullopt;
    limit = std::max(limit, s.actuator.u_limit);
  }
  char buf[64];  // the shortest text that reads back as limit ("20", "12.5")
  const auto end = std::to_chars(buf, buf + sizeof buf, limit).ptr;
  return "u_max<=" + std::string(buf, end);
}

std::vector<std::string> TuneArgs::DefaultConstraints(
    const std::vector<Scenario>& scenarios) const {
  std::vector<std::string> out;
  if (auto u = DefaultInputConstraint(scenarios)) out.push_back(*u);
  if (!input_constraint_only) {
    out.push_back("tv_u<=1x");
    out.push_back("effort<=1x");
  }
  return out;
}

SimulationTuningProblem MakeTuningProblem(const TuneArgs& a,
                                          std::shared_ptr<const BatchEvaluator> evaluator) {
  RunArgs run = a.run;
  if (!run.reference_filter && !run.gains_file)
    run.reference_filter = ToString(kTuneReferenceFilter);
  const ControllerConfig base = ResolveController(run);
  std::vector<std::string> names = a.free ? SplitComma(*a.free) : ParameterSpace::DefaultFree(base);
  if (names.empty()) throw InputError("--free names no parameter");
  std::vector<FreeParameter> free;
  for (const std::string& n : names) free.push_back(ParameterSpace::DefaultBounds(n));
  ApplyBounds(a.bounds, &free);
  ParameterSpace space(base, free);
  std::vector<Scenario> scenarios;
  std::vector<ScenarioGroup> groups;
  std::vector<std::string> names_given = a.scenarios;
  if (names_given.empty() && !a.ensemble) names_given = {"paper-4.1", "paper-4.2"};
  for (const std::string& s : names_given) {
    scenarios.push_back(ResolveScenario(s, run));
    groups.push_back({scenarios.back().name, scenarios.size() - 1, 1, Aggregation{}, 0.0});
  }
  if (a.ensemble) {
    CheckSampleRange(a.train_first, a.train, kMaxEnsembleSamples);
    const Ensemble e = LoadEnsembleFile(*a.ensemble);
    ScenarioGroup g{"ensemble[" + std::to_string(a.train_first) + ".." +
                        std::to_string(a.train_first + a.train - 1) + "]",
                    scenarios.size(), static_cast<std::size_t>(a.train),
                    ParseAggregation(a.aggregate), a.max_failure_rate};
    std::string err;
    if (!g.aggregate.IsValid(&err)) throw InputError("--aggregate: " + err);
    if (!(a.max_failure_rate >= 0.0 && a.max_failure_rate < 1.0))
      throw InputError("--max-failure-rate = " + FormatValue(a.max_failure_rate) +
                       " violates 0 <= rate < 1");
    for (long long i = a.train_first; i < a.train_first + a.train; ++i)
      scenarios.push_back(DrawSample(e, static_cast<std::uint64_t>(i)).scenario);
    groups.push_back(g);
  }
  if (scenarios.empty()) throw InputError("--scenario names no scenario");
  std::unordered_set<std::string_view> seen;  // linear in the number of scenarios
  for (const Scenario& sc : scenarios)
    if (!seen.insert(sc.name).second) throw InputError("scenario " + sc.name + " is given twice");
  SimOptions sim = ResolveSimOptions(run);
  sim.fail_on_b_floor = true;  // a tuned set must not lean on the b_hat floor
  CostSpec cost;
  cost.terms = ParseObjective(a.objective);
  if (!a.no_constraints) {
    const auto cons = a.constraints.empty() ? a.DefaultConstraints(scenarios) : a.constraints;
    for (const std::string& c : cons) cost.constraints.push_back(ParseConstraint(c));
  }
  TuningSetup setup{std::move(space),
                    std::move(scenarios),
                    sim,
                    cost,
                    a.stiffness_margin,
                    1,
                    1e3,
                    std::move(groups),
                    nullptr};
  // Threads beyond one per start (or --batch-threads) run the simulations of each evaluation.
  setup.scenario_threads = a.ResolvedBatchThreads();
  setup.evaluator = std::move(evaluator);
  return SimulationTuningProblem(std::move(setup));
}

TuneOptions MakeTuneOptions(const TuneArgs& a) {
  TuneOptions o;
  o.pipeline = ParsePipeline(a.algorithm);
  o.budget = a.budget;
  o.max_seconds = a.max_seconds;
  o.seed = a.seed;
  o.starts = a.starts;
  o.threads = a.threads;
  o.validity_tol = a.validity_tol;
  std::string err;
  if (!o.IsValid(&err)) throw InputError(err);
  return o;
}

}  // namespace smctune
