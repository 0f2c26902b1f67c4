#include "results/validation.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/math.hpp"
#include "objectives/cost.hpp"
#include "results/compare_report.hpp"
#include "results/csv.hpp"
#include "results/ensemble.hpp"
#include "results/run_io.hpp"
#include "results/verdict_rule.hpp"

namespace smctune {
namespace {

constexpr const char* kWinRule =
    "over the samples where at least one of the two succeeds, a set wins when it succeeds and the "
    "paper fails, or both succeed and its value is strictly smaller; ties are not wins, samples "
    "where both fail are left out; 95% Wilson score interval";

bool Ok(const ValidationRun& r) { return r.outcome == Outcome::kOk; }

Json OrNull(long n, double v) { return n > 0 ? Json(v) : Json(nullptr); }

/// One CSV cell of a JSON leaf: numbers round-trippable, null empty.
std::string Cell(const Json& v) {
  if (v.is_null()) return "";
  if (v.is_number_float()) return FormatNumber("%.17g", v.get<double>());
  if (v.is_string()) return CsvField(v.get<std::string>());
  return v.dump();
}

Json WinRateJson(const WinRate& w) {
  return {{"wins", w.wins},
          {"n", w.n},
          {"rate", w.n > 0 ? Json(static_cast<double>(w.wins) / w.n) : Json(nullptr)},
          {"ci95", Json::array({w.ci95.low, w.ci95.high})}};
}

}  // namespace

std::vector<double> OkMetricValues(std::span<const ValidationRun> runs, const std::string& metric) {
  std::vector<double> v;
  for (const ValidationRun& r : runs)
    if (Ok(r) && r.metrics.Has(metric)) v.push_back(r.metrics.Get(metric, r.window_end));
  return v;
}

std::vector<ValidationRun> SetRuns(const ValidationData& d, std::size_t s) {
  std::vector<ValidationRun> col;
  for (const auto& row : d.runs) col.push_back(row.at(s));
  return col;
}

SetSummary SummariseSet(std::span<const ValidationRun> runs, std::span<const ValidationRun> paper,
                        const std::vector<std::string>& metrics) {
  if (!paper.empty() && paper.size() != runs.size())
    throw InputError("SummariseSet: " + std::to_string(runs.size()) + " runs but " +
                     std::to_string(paper.size()) + " paper runs");
  SetSummary s;
  s.samples = static_cast<long>(runs.size());
  std::map<int, long> by_kind;  // keyed by the enum value: failures listed in enum order
  for (const ValidationRun& r : runs) ++by_kind[static_cast<int>(r.outcome)];
  for (const auto& [kind, count] : by_kind) {
    const Outcome o = static_cast<Outcome>(kind);
    if (o == Outcome::kOk)
      s.ok = count;
    else
      s.failures.push_back({ToString(o), count});
  }
  for (const std::string& m : metrics) {
    MetricSummary ms;
    ms.metric = m;
    const std::vector<double> v = OkMetricValues(runs, m);
    ms.n = static_cast<long>(v.size());
    if (!v.empty()) {
      ms.mean = Mean(v);
      ms.p50 = Quantile(v, 0.5);
      ms.p90 = Quantile(v, 0.9);
      ms.p99 = Quantile(v, 0.99);
      ms.max = Max(v);
    }
    s.metrics.push_back(ms);
  }
  if (paper.empty()) return s;
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (!Ok(runs[i]) && Ok(paper[i])) ++s.failures_where_paper_succeeds;
  for (const std::string& m : metrics)
    if (std::optional<WinRate> w = PairedWinRate(runs, paper, m)) s.win_rates.push_back(*w);
  return s;
}

std::optional<WinRate> PairedWinRate(std::span<const ValidationRun> runs,
                                     std::span<const ValidationRun> other,
                                     const std::string& metric) {
  if (other.size() != runs.size())
    throw InputError("PairedWinRate: " + std::to_string(runs.size()) + " runs but " +
                     std::to_string(other.size()) + " runs to pair them with");
  WinRate w;
  w.metric = metric;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const bool a = Ok(runs[i]), b = Ok(other[i]);
    if (!a && !b) continue;
    // e.g. observer_ise when one of the two has no observer
    if ((a && !runs[i].metrics.Has(metric)) || (b && !other[i].metrics.Has(metric)))
      return std::nullopt;
    ++w.n;
    if (a && !b) ++w.wins;
    if (a && b &&
        runs[i].metrics.Get(metric, runs[i].window_end) <
            other[i].metrics.Get(metric, other[i].window_end))
      ++w.wins;
  }
  w.ci95 = WilsonInterval(w.wins, w.n);
  return w;
}

Json PairwiseJson(const ValidationData& d, const std::string& metric) {
  Json ids = Json::array(), rows = Json::array();
  std::vector<std::vector<ValidationRun>> cols;
  for (std::size_t s = 0; s < d.sets.size(); ++s) {
    ids.push_back(d.sets[s].id);
    cols.push_back(SetRuns(d, s));
  }
  for (std::size_t a = 0; a < cols.size(); ++a) {
    Json row = Json::array();
    for (std::size_t b = 0; b < cols.size(); ++b) {
      const std::optional<WinRate> w =
          a == b ? std::nullopt : PairedWinRate(cols[a], cols[b], metric);
      row.push_back(w ? WinRateJson(*w) : Json(nullptr));
    }
    rows.push_back(std::move(row));
  }
  return {{"metric", metric}, {"sets", ids}, {"win_rate", rows}};
}

WinRate ObjectiveWinRate(std::span<const ValidationRun> runs, std::span<const ValidationRun> paper,
                         const std::string& objective) {
  if (paper.size() != runs.size())
    throw InputError("ObjectiveWinRate: " + std::to_string(runs.size()) + " runs but " +
                     std::to_string(paper.size()) + " paper runs");
  CostSpec spec;
  spec.terms = ParseObjective(objective);
  WinRate w;
  w.metric = objective;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const bool a = Ok(runs[i]), b = Ok(paper[i]);
    if (a != b) {
      w.n += 1;
      w.wins += a ? 1 : 0;
      continue;
    }
    if (!a) continue;
    const double c =
        CompositeCost(spec, {runs[i].metrics}, {paper[i].metrics}, {runs[i].window_end});
    if (!std::isfinite(c)) continue;
    w.n += 1;
    w.wins += c < spec.WeightSum() ? 1 : 0;
  }
  w.ci95 = WilsonInterval(w.wins, w.n);
  return w;
}

std::vector<std::string> ValidationMetrics(const ValidationData& d) {
  bool observer = false;
  for (const ValidationSet& s : d.sets) observer = observer || s.config.use_observer;
  std::vector<std::string> out;
  for (const std::string& m : MetricNames())
    if (m != "observer_ise" || observer) out.push_back(m);
  return out;
}

void ReadTrainRange(const Json& tuning, const std::string& file, ValidationSet& set) {
  if (!tuning.is_object() || !tuning.contains("ensemble")) return;
  const Json& e = tuning["ensemble"];
  if (!e.is_object() || !e.contains("train")) return;
  const Json& t = e["train"];
  const std::string where = file + ": " + kTrainAnnotation;
  auto get = [&](const char* key, long long min) {
    if (!t.is_object() || !t.contains(key) || !t[key].is_number_integer())
      throw InputError(where + "." + key + " must be an integer");
    const long long v = t[key].get<long long>();
    if (v < min)
      throw InputError(where + "." + key + " = " + std::to_string(v) + " violates " + key +
                       " >= " + std::to_string(min));
    return v;
  };
  set.train_first = get("first", 0);
  set.train_samples = get("samples", 1);
}

void ReadTunedEnsemble(const Json& tuning, ValidationSet& set) {
  if (!tuning.is_object() || !tuning.contains("ensemble") || !tuning["ensemble"].is_object())
    return;
  const Json& e = tuning["ensemble"];
  if (e.contains("file") && e["file"].is_string()) set.tuned_ensemble_file = e["file"];
  if (e.contains("contents") && e["contents"].is_object())
    set.tuned_ensemble_hash = EnsembleContentHash(e["contents"]);
  else if (e.contains("fnv1a64") && e["fnv1a64"].is_string())
    set.tuned_ensemble_hash = e["fnv1a64"];
}

bool TunedOnAnotherEnsemble(const ValidationSet& set, const std::string& hash) {
  return !set.tuned_ensemble_hash.empty() && set.tuned_ensemble_hash != hash;
}

namespace {

Json InfluenceJson(const SetInfluence& inf) {
  Json rho = Json::object(), rho_abs = Json::object();
  for (const ParameterInfluence& p : inf.parameters) {
    rho[p.path] = p.spearman ? Json(*p.spearman) : Json(nullptr);
    if (p.spearman_abs) rho_abs[p.path] = *p.spearman_abs;
  }
  Json j = {{"metric", "ln(iae / paper iae)"},
            {"n", inf.n},
            {"spearman", rho},
            {"spearman_abs", rho_abs},
            {"most_influential", nullptr},
            {"most_influential_of", nullptr},
            {"most_influential_spearman", nullptr}};
  if (inf.most_influential) {
    const ParameterInfluence& p = inf.parameters[*inf.most_influential];
    j["most_influential"] = p.path;
    j["most_influential_of"] = p.AbsIsLarger() ? "abs" : "value";
    j["most_influential_spearman"] = p.AbsIsLarger() ? *p.spearman_abs : *p.spearman;
  }
  return j;
}

// A set's metric summaries, each with its p90 ratio to the paper's set (paper: null if none).
Json SetMetricsJson(const SetSummary& sum, const SetSummary* paper) {
  Json jm = Json::object();
  for (std::size_t m = 0; m < sum.metrics.size(); ++m) {
    const MetricSummary& ms = sum.metrics[m];
    Json e = {{"n", ms.n},
              {"mean", OrNull(ms.n, ms.mean)},
              {"p50", OrNull(ms.n, ms.p50)},
              {"p90", OrNull(ms.n, ms.p90)},
              {"p99", OrNull(ms.n, ms.p99)},
              {"max", OrNull(ms.n, ms.max)}};
    if (paper) {
      const MetricSummary& pm = paper->metrics[m];
      e["p90_ratio_vs_paper"] =
          ms.n > 0 && pm.n > 0 && pm.p90 != 0.0 ? Json(ms.p90 / pm.p90) : Json(nullptr);
    }
    jm[ms.metric] = std::move(e);
  }
  return jm;
}

// Set s's entry of "sets": identity, failures, metrics, win rates and, beside a paper set, the
// objective's win rate, the verdict and the influence.
Json SetJson(const ValidationData& d, std::size_t s, const std::vector<SetSummary>& sums) {
  const ValidationSet& vs = d.sets[s];
  const SetSummary& sum = sums[s];
  const int p = vs.paper_index;
  Json js;
  js["id"] = vs.id;
  js["label"] = vs.label;
  js["file"] = vs.file.empty() ? Json(nullptr) : Json(vs.file);
  js["controller"] = vs.config.name;
  js["realisation"] = ToString(vs.config.realisation);
  js["reference_filter"] = ToString(vs.config.reference_filter);
  js["gain_set_fnv1a64"] = GainSetHash(vs.config);
  js["paper"] = p >= 0 ? Json(d.sets[static_cast<std::size_t>(p)].id) : Json(nullptr);
  js["train"] = vs.train_first ? Json{{"first", *vs.train_first}, {"samples", *vs.train_samples}}
                               : Json(nullptr);
  js["tuned_on"] = vs.tuned_ensemble_hash.empty()
                       ? Json(nullptr)
                       : Json{{"file", vs.tuned_ensemble_file},
                              {"fnv1a64", vs.tuned_ensemble_hash},
                              {"same_ensemble", !TunedOnAnotherEnsemble(vs, d.ensemble_hash)}};
  js["samples"] = sum.samples;
  js["ok"] = sum.ok;
  js["failures"] = Json::object();
  for (const auto& [kind, count] : sum.failures) js["failures"][kind] = count;
  if (p >= 0) js["failures_where_paper_succeeds"] = sum.failures_where_paper_succeeds;
  js["metrics"] = SetMetricsJson(sum, p >= 0 ? &sums[static_cast<std::size_t>(p)] : nullptr);
  Json jw = Json::object();
  for (const WinRate& w : sum.win_rates) jw[w.metric] = WinRateJson(w);
  js["win_rate"] = std::move(jw);
  if (p >= 0 && !vs.objective.empty()) {
    const WinRate w =
        ObjectiveWinRate(SetRuns(d, s), SetRuns(d, static_cast<std::size_t>(p)), vs.objective);
    js["objective_win_rate"] = {
        {"objective", vs.objective},
        {"wins", w.wins},
        {"n", w.n},
        {"rate", w.n > 0 ? Json(static_cast<double>(w.wins) / w.n) : Json(nullptr)},
        {"ci95", Json::array({w.ci95.low, w.ci95.high})}};
  }
  if (p >= 0) {
    js["constraints"] = vs.constraints;
    js["verdict"] = ValidationVerdictJson(js, d.user_constraints);
    js["influence"] = InfluenceJson(InfluenceOf(d, s));
  }
  return js;
}

}  // namespace

Json ValidationJson(const ValidationData& d, const Json& plots) {
  const std::vector<std::string> metrics = ValidationMetrics(d);
  Json j;
  j["report"] = "smctune validate";
  j["provenance"] = ProvenanceJson();
  j["simulation"] = SimOptionsToJson(d.options);
  j["ensemble"] = {{"file", d.ensemble_file},
                   {"seed", d.seed},
                   {"first", d.first},
                   {"samples", d.samples},
                   {"fnv1a64", d.ensemble_hash}};
  j["win_rule"] = kWinRule;
  j["confidence"] = 0.95;
  j["influence_rule"] = kInfluenceRule;
  j["user_constraints"] = d.user_constraints;
  std::vector<SetSummary> sums;
  for (std::size_t s = 0; s < d.sets.size(); ++s) {
    const int p = d.sets[s].paper_index;
    sums.push_back(SummariseSet(
        SetRuns(d, s),
        p >= 0 ? SetRuns(d, static_cast<std::size_t>(p)) : std::vector<ValidationRun>{}, metrics));
  }
  Json sets = Json::array();
  for (std::size_t s = 0; s < d.sets.size(); ++s) sets.push_back(SetJson(d, s, sums));
  j["sets"] = std::move(sets);
  j["pairwise"] = PairwiseJson(d, "iae");
  j["plots"] = plots;
  return j;
}

Json ValidationVerdictJson(const Json& set, const std::vector<std::string>& user) {
  const Json& metrics = set["metrics"];
  const VerdictReader read = [&metrics](const std::string& m) -> std::optional<VerdictReading> {
    if (!metrics.is_object() || !metrics.contains(m)) return std::nullopt;
    const Json& e = metrics[m];
    VerdictReading r;
    if (e.contains("p90") && e["p90"].is_number()) r.value = e["p90"].get<double>();
    if (e.contains("p90_ratio_vs_paper") && e["p90_ratio_vs_paper"].is_number())
      r.ratio = e["p90_ratio_vs_paper"].get<double>();
    return r;
  };
  std::vector<std::string> tuned;
  if (set.contains("constraints") && set["constraints"].is_array())
    for (const Json& c : set["constraints"])
      if (c.is_string()) tuned.push_back(c.get<std::string>());
  const bool by_objective = set.contains("objective_win_rate");
  const Json& w = by_objective ? set["objective_win_rate"]
                  : set.contains("win_rate") && set["win_rate"].contains("iae")
                      ? set["win_rate"]["iae"]
                      : Json(nullptr);
  const std::string primary = WinVerdict(w);
  const VerdictPrimary p = primary == "wins"      ? VerdictPrimary::kWins
                           : primary == "loses"   ? VerdictPrimary::kLoses
                           : primary == "no data" ? VerdictPrimary::kNoData
                                                  : VerdictPrimary::kNeutral;
  Json v = SetVerdictJson(JudgeSet(p, VerdictLimits(tuned, user, read), "p90 ", "inconclusive"));
  v["primary"] =
      (by_objective ? "objective " + w["objective"].get<std::string>() : std::string("iae")) +
      " win rate " + primary;
  return v;
}

std::string ValidationSamplesCsv(const ValidationData& d) {
  const std::vector<std::string> metrics = ValidationMetrics(d);
  std::vector<std::string> paths;
  if (!d.drawn.empty())
    for (const auto& item : d.drawn.front().items()) paths.push_back(item.key());
  std::string out = "sample,set,outcome";
  auto add = [&out](const std::string& cell) {
    out += ',';
    out += cell;
  };
  for (const std::string& m : metrics) add(m);
  for (const std::string& p : paths) add(Cell(Json(p)));
  out += "\n";
  for (std::size_t k = 0; k < d.runs.size(); ++k) {
    for (std::size_t s = 0; s < d.sets.size(); ++s) {
      const ValidationRun& r = d.runs[k][s];
      out += std::to_string(d.first + static_cast<long long>(k));
      add(Cell(Json(d.sets[s].label)));
      add(ToString(r.outcome));
      const Json mj = MetricsToJson(r.metrics);
      for (const std::string& m : metrics) add(Ok(r) && mj.contains(m) ? Cell(mj[m]) : "");
      for (const std::string& p : paths) add(Cell(d.drawn[k][p]));
      out += "\n";
    }
  }
  return out;
}

}  // namespace smctune
