// The verdict that opens report.md: better or not, by how much, at what effort and chattering,
// and what got worse (results/compare_report.hpp).
//
// comparison.json "verdict": {"worse_threshold_pct", "sets": [per set i >= 1:
//   {"set", "label", "file",
//    "tuning": {"annotated", "objective", "objective_assumed", "constraints": [TEXT],
//               "free": [NAME], "pipeline", "budget", "evaluations", "starts", "seed",
//               "trained_on", "fragile", "ensemble_tuned"}   (missing annotation entries are
//               null; ensemble_tuned: the annotation has tuning.ensemble),
//    "variants": [{"variant", "title" (the variant as figures name it), "status"
//    (better|trades|worse|equal|failed|paper_failed: results/verdict_rule.hpp's rule on the
//    cost, the scenario-scope constraints and the default iae<=1x, effort<=1x; "verdict" its
//    SetVerdictJson), "outcome",
//                  "message", "t_end", "paper_outcome", "cost", "paper_cost", "cost_rel_pct",
//                  "objectives": [{"metric", "weight", "value", "paper", "rel_change_pct"}],
//                  "effort_rel_pct", "tv_u_rel_pct",
//                  "constraints": [{"constraint", "evaluated", "note", "value", "limit", "g",
//                                   "satisfied", "g_paper" (the paper's gains' own g),
//                                   "scope" (scenario|ensemble|design, ConstraintsJson)}],
//                  "worse": [{"metric", "value", "paper", "rel_change_pct"}]: every metric
//                  more than kCompareWorseThresholdPct above the paper's, but a metric in
//                  x1's unit while both values lie within the scenario's arrival band}],
//    "counts": {"better", "trades", "worse", "equal", "failed", "paper_failed"}}]}
// The cost is objectives/cost.hpp's CompositeCost on the one variant (the paper's gains cost
// the weight sum) and a constraint's g its ConstraintValues (g <= 0: met; the margin is -g of
// the limit), so any constraint form cost.hpp reads (METRIC<=L, METRIC<=Fx, and whatever it
// learns later) is judged by its own formula. A constraint on something that is not a metric
// of the runs (e.g. a design metric) is listed as not evaluated here.
#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>

#include "core/math.hpp"
#include "objectives/cost.hpp"
#include "results/compare_report.hpp"
#include "results/verdict_rule.hpp"

namespace smctune {

namespace {

Json JNum(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

double Rel(double a, double b) {
  return (b == 0.0 || !std::isfinite(a) || !std::isfinite(b)) ? std::nan("")
                                                              : 100.0 * (a - b) / std::abs(b);
}

// t[a][b] when it is a primitive, else null.
Json Get(const std::optional<Json>& t, const char* a, const char* b = nullptr) {
  if (!t || !t->is_object() || !t->contains(a)) return nullptr;
  const Json& x = (*t)[a];
  if (b == nullptr) return x;
  if (!x.is_object() || !x.contains(b)) return nullptr;
  return x[b].is_primitive() ? x[b] : Json(nullptr);
}

std::string TrainedOn(const std::optional<Json>& t) {
  const Json e = Get(t, "ensemble");
  if (e.is_object() && e.contains("train") && e["train"].is_object()) {
    const Json& tr = e["train"];
    const long first = tr.value("first", 0L), n = tr.value("samples", 0L);
    std::string s = std::to_string(n) + " samples (" + std::to_string(first) + ".." +
                    std::to_string(first + n - 1) + ") of " + e.value("file", std::string("?"));
    if (e.contains("aggregate") && e["aggregate"].is_string())
      s += ", aggregate " + e["aggregate"].get<std::string>();
    return s;
  }
  const Json sc = Get(t, "scenarios");
  if (!sc.is_array()) return "";
  std::string s;
  for (const Json& x : sc)
    if (x.is_object() && x.contains("name") && x["name"].is_string())
      s += (s.empty() ? "" : ", ") + x["name"].get<std::string>();
  return s;
}

}  // namespace

Json TuningSummaryJson(const std::optional<Json>& t) {
  Json j;
  j["annotated"] = t.has_value();
  const Json obj = Get(t, "objective");
  j["objective_assumed"] = !obj.is_string();
  j["objective"] = obj.is_string() ? obj : Json(kCompareAssumedObjective);
  Json cons = Json::array();
  if (const Json c = Get(t, "constraints"); c.is_array())
    for (const Json& x : c)
      if (x.is_string()) cons.push_back(x);
  j["constraints"] = cons;
  Json free = Json::array();
  if (const Json f = Get(t, "free_parameters"); f.is_array())
    for (const Json& x : f)
      if (x.is_object() && x.contains("name")) free.push_back(x["name"]);
  j["free"] = free;
  for (const char* k : {"pipeline", "budget", "evaluations", "starts", "seed"})
    j[k] = Get(t, "provenance", k);
  const std::string on = TrainedOn(t);
  j["trained_on"] = on.empty() ? Json(nullptr) : Json(on);
  const Json fr = Get(t, "fragile");
  j["fragile"] = fr.is_boolean() ? fr : Json(nullptr);
  j["ensemble_tuned"] = Get(t, "ensemble").is_object();
  return j;
}

namespace {

// The constraints of a set on one variant, each by cost.hpp's own formula: a run metric
// against the paper's run, a design metric of the gains at the variant's sample time. A set
// tuned on an ensemble had its run-metric constraints on the aggregate over the training
// samples: on one scenario they are a reading of scope "ensemble" (the headline does not count
// them; validate judges them over held-out samples), otherwise "scenario"; design metrics are
// scope "design".
Json ConstraintsJson(const Json& texts, const Metrics& m, const Metrics& p, double T,
                     const ControllerConfig& set, const ControllerConfig& paper, double ts,
                     bool ensemble_tuned) {
  Json out = Json::array();
  for (const Json& tx : texts) {
    const std::string text = tx.get<std::string>();
    Json c{{"constraint", text},   {"evaluated", false}, {"note", ""},
           {"value", nullptr},     {"limit", nullptr},   {"g", nullptr},
           {"satisfied", nullptr}, {"g_paper", nullptr}, {"scope", nullptr}};
    try {
      const MetricConstraint mc = ParseConstraint(text);
      c["scope"] = mc.design() ? "design" : ensemble_tuned ? "ensemble" : "scenario";
      if (!mc.design() && (!m.Has(mc.metric) || !p.Has(mc.metric))) {
        c["note"] = "not a metric of these runs";
      } else {
        const ConstraintReading r =
            mc.design() ? ReadDesignConstraint(mc, set, paper, ts) : ReadConstraint(mc, m, p, T);
        const ConstraintReading rp =
            mc.design() ? ReadDesignConstraint(mc, paper, paper, ts) : ReadConstraint(mc, p, p, T);
        c["evaluated"] = true;
        c["value"] = JNum(r.value);
        c["limit"] = JNum(r.limit);
        c["g"] = JNum(r.g);
        c["satisfied"] = r.g <= 0.0;
        c["g_paper"] = JNum(rp.g);
      }
    } catch (const InputError&) {
      c["note"] = "not evaluated here";
    }
    out.push_back(c);
  }
  return out;
}

// The set's cost against the paper's on this run, into j (cost, paper_cost, cost_rel_pct,
// objectives; cost_note when the objective cannot be evaluated); returns the cost's status
// (better, worse or equal).
std::string AddCost(const Json& tuning, const Metrics& m, const Metrics& p, double T, Json* out) {
  Json& j = *out;
  std::string status = "equal";
  try {
    CostSpec spec;
    spec.terms = ParseObjective(tuning["objective"].get<std::string>());
    const double c = CompositeCost(spec, {m}, {p}, {T});
    const double cp = spec.WeightSum();
    j["cost"] = JNum(c);
    j["paper_cost"] = JNum(cp);
    j["cost_rel_pct"] = JNum(Rel(c, cp));
    const double r = Rel(c, cp);
    if (r < -kCompareWorseThresholdPct) status = "better";
    if (r > kCompareWorseThresholdPct) status = "worse";
    for (const CostTerm& t : spec.terms) {
      const double a = m.Get(t.metric, T), b = p.Get(t.metric, T);
      j["objectives"].push_back({{"metric", t.metric},
                                 {"weight", t.weight},
                                 {"value", JNum(a)},
                                 {"paper", JNum(b)},
                                 {"rel_change_pct", JNum(Rel(a, b))}});
    }
  } catch (const InputError& e) {
    j["cost_note"] = std::string("objective not evaluated: ") + e.what();
  }
  return status;
}

// The set's scenario-scope constraints that parse (none for an ensemble-tuned set: they are
// validate's to judge).
std::vector<std::string> TunedLimits(const Json& tuning) {
  const bool ensemble_tuned = tuning["ensemble_tuned"].get<bool>();
  std::vector<std::string> tuned;
  for (const Json& tx : tuning["constraints"]) {
    if (ensemble_tuned) break;
    try {
      (void)ParseConstraint(tx.get<std::string>());
      tuned.push_back(tx.get<std::string>());
    } catch (const InputError&) {  // listed as not evaluated by ConstraintsJson
    }
  }
  return tuned;
}

// A metric's value on this run and its ratio to the paper's: a design metric read from the two
// gain sets, any other from the two runs' metrics.
VerdictReader RunReader(const Metrics& m, const Metrics& p, double T,
                        const ControllerConfig& set_config, const ControllerConfig& paper_config,
                        double ts) {
  return [&m, &p, T, &set_config, &paper_config,
          ts](const std::string& name) -> std::optional<VerdictReading> {
    if (FindDesignMetric(name) != nullptr) {
      try {
        MetricConstraint c;
        c.metric = name;
        c.limit = 1.0;
        c.relative_to_paper = true;  // the limit read back is the paper's value
        const ConstraintReading r = ReadDesignConstraint(c, set_config, paper_config, ts);
        VerdictReading out;
        out.value = r.value;
        if (r.limit != 0.0) out.ratio = r.value / r.limit;
        return out;
      } catch (const InputError&) {
        return std::nullopt;
      }
    }
    if (!m.Has(name) || !p.Has(name)) return std::nullopt;
    VerdictReading out;
    const double a = m.Get(name, T), b = p.Get(name, T);
    out.value = a;
    if (b != 0.0 && std::isfinite(a) && std::isfinite(b)) out.ratio = a / b;
    return out;
  };
}

// The metrics worse than the paper's by more than the threshold on this run.
Json WorseMetrics(const Metrics& m, const Metrics& p, double arrival_band) {
  Json worse = Json::array();
  for (const std::string& name : MetricNames()) {
    if (!m.Has(name) || !p.Has(name)) continue;
    const MetricId id = MetricByName(name).id;
    const std::optional<double> a = m.Value(id), b = p.Value(id);
    if (MayNeverHappen(Metric(id).fold) && !a && b) {  // never came where the paper's does
      worse.push_back(
          {{"metric", name}, {"value", nullptr}, {"paper", *b}, {"rel_change_pct", nullptr}});
      continue;
    }
    if (!a || !b) continue;
    // A metric in x1's unit (overshoot, ss_error) differs by nothing worth naming while both
    // values lie within the arrival band, the |e1| the user calls settled: rounding noise of
    // 1e-12 must not read "+529%".
    if (std::string_view(Metric(id).unit) == "x1 unit" && std::max(*a, *b) <= arrival_band)
      continue;
    const double r = Rel(*a, *b);
    if (std::isfinite(r) && r > kCompareWorseThresholdPct)
      worse.push_back({{"metric", name}, {"value", *a}, {"paper", *b}, {"rel_change_pct", r}});
  }
  return worse;
}

Json VariantVerdict(const CompareData& d, std::size_t v, std::size_t i, const Json& tuning) {
  const CompareVariant& var = d.variants[v];
  const double T = var.scenario.duration;
  const Evaluation& run = d.runs[v][i];
  const Evaluation& paper = d.runs[v][0];
  Json j;
  j["variant"] = var.spec;
  j["title"] = var.title;
  j["outcome"] = ToString(run.sim.outcome);
  j["message"] = run.sim.message;
  j["t_end"] = JNum(run.sim.t_end);
  j["paper_outcome"] = ToString(paper.sim.outcome);
  for (const char* k : {"cost", "paper_cost", "cost_rel_pct", "effort_rel_pct", "tv_u_rel_pct"})
    j[k] = nullptr;
  j["objectives"] = Json::array();
  j["constraints"] = Json::array();
  j["worse"] = Json::array();
  if (!run.sim.ok()) {
    j["status"] = "failed";
    return j;
  }
  if (!paper.sim.ok()) {
    j["status"] = "paper_failed";
    return j;
  }
  const Metrics& m = run.metrics;
  const Metrics& p = paper.metrics;
  const std::string status = AddCost(tuning, m, p, T, &j);
  // The one verdict rule (results/verdict_rule.hpp): the cost is the primary, the limits the
  // set's scenario-scope constraints (an ensemble-tuned set's are validate's to judge) and the
  // default iae<=1x, effort<=1x, each read on this run against the paper's.
  const std::vector<std::string> tuned = TunedLimits(tuning);
  const VerdictReader read =
      RunReader(m, p, T, d.sets[i].config, d.sets[0].config, var.scenario.sample_time);
  const VerdictPrimary primary = status == "better"  ? VerdictPrimary::kWins
                                 : status == "worse" ? VerdictPrimary::kLoses
                                                     : VerdictPrimary::kNeutral;
  const SetVerdict verdict = JudgeSet(primary, VerdictLimits(tuned, {}, read), "", "equal");
  j["status"] = verdict.word;
  j["verdict"] = SetVerdictJson(verdict);
  j["effort_rel_pct"] = JNum(Rel(m[MetricId::kEffort], p[MetricId::kEffort]));
  j["tv_u_rel_pct"] = JNum(Rel(m[MetricId::kTvU], p[MetricId::kTvU]));
  j["constraints"] =
      ConstraintsJson(tuning["constraints"], m, p, T, d.sets[i].config, d.sets[0].config,
                      var.scenario.sample_time, tuning["ensemble_tuned"].get<bool>());
  j["worse"] = WorseMetrics(m, p, var.scenario.metrics.arrival_band);
  return j;
}

}  // namespace

Json VerdictJson(const CompareData& d) {
  Json sets = Json::array();
  for (std::size_t i = 1; i < d.sets.size(); ++i) {
    const CompareSet& s = d.sets[i];
    Json js;
    js["set"] = s.id;
    js["label"] = s.label;
    js["file"] = s.file;
    js["tuning"] = TuningSummaryJson(s.tuning);
    Json vs = Json::array();
    Json counts{{"better", 0}, {"trades", 0}, {"worse", 0},
                {"equal", 0},  {"failed", 0}, {"paper_failed", 0}};
    for (std::size_t v = 0; v < d.variants.size(); ++v) {
      Json vj = VariantVerdict(d, v, i, js["tuning"]);
      const std::string st = vj["status"].get<std::string>();
      counts[st] = counts[st].get<int>() + 1;
      vs.push_back(std::move(vj));
    }
    js["variants"] = vs;
    js["counts"] = counts;
    sets.push_back(std::move(js));
  }
  return {{"worse_threshold_pct", kCompareWorseThresholdPct}, {"sets", sets}};
}

}  // namespace smctune
