#include "tuner/tune_report.hpp"

#include <cmath>
#include <cstdio>
#include <optional>

#include "core/math.hpp"
#include "core/parameters.hpp"
#include "results/checks_json.hpp"
#include "results/compare_report.hpp"
#include "results/csv.hpp"
#include "results/run_io.hpp"

namespace smctune {

namespace {

Json RunsJson(const SimulationTuningProblem& p, const CandidateResult& c) {
  Json j = Json::object();
  for (std::size_t s = 0; s < c.runs.size(); ++s) {
    Json o;
    o["outcome"] = ToString(c.runs[s].sim.outcome);
    o["metrics"] = MetricsToJson(c.runs[s].metrics);
    j[p.setup().scenarios[s].name] = o;
  }
  return j;
}

// Every constraint's value, limit and g for a candidate (empty if it failed).
std::vector<ConstraintReading> Readings(const SimulationTuningProblem& p,
                                        const CandidateResult& c) {
  if (!c.eval.ok) return {};
  std::vector<long> failed;
  return p.ConstraintReadings(c.config, p.GroupMetrics(c.runs, &failed), &c.runs);
}

// The design metrics that apply to the structure, of the tuned and the paper's gains at the first
// scenario's sample time.
Json DesignMetricsJson(const SimulationTuningProblem& p, const TuneResult& r) {
  const double ts = p.setup().scenarios.front().sample_time;
  Json tuned = Json::object(), paper = Json::object();
  for (const DesignMetricDef& d : DesignMetrics()) {
    const auto a = d.eval(r.best, ts), b = d.eval(p.setup().space.base(), ts);
    if (a) tuned[d.name] = *a;
    if (b) paper[d.name] = *b;
  }
  return {{"sample_time", ts}, {"tuned", tuned}, {"paper", paper}};
}

// Each free parameter's name, bounds, scale, and paper and tuned values.
Json FreeParametersJson(const SimulationTuningProblem& p, const TuneResult& r) {
  Json fp = Json::array();
  const auto values = p.setup().space.Values(r.best);
  const auto paper_values = p.setup().space.Values(p.setup().space.base());
  for (std::size_t i = 0; i < p.dim(); ++i) {
    const FreeParameter& f = p.setup().space.parameters()[i];
    Json x;
    x["name"] = f.name;
    x["lo"] = f.lo;
    x["hi"] = f.hi;
    x["scale"] = ToString(f.scale);
    if (const ParameterInfo* info = FindParameter(f.name); info && !info->greater_than.empty())
      x["bounds_apply_to"] = std::string(f.name).append(" - ").append(info->greater_than);
    x["paper"] = paper_values[i];
    x["tuned"] = values[i];
    fp.push_back(x);
  }
  return fp;
}

// Each constraint's limit, and value and g of the tuned and the paper's gains (null where a
// candidate failed).
Json ConstraintValuesJson(const SimulationTuningProblem& p, const TuneResult& r) {
  Json cons = Json::array();
  const auto names = p.constraint_names();
  const auto tuned = Readings(p, r.tuned), paper = Readings(p, r.paper);
  for (std::size_t i = 0; i < names.size(); ++i) {
    Json c;
    c["constraint"] = names[i];
    c["limit"] = !tuned.empty()   ? Json(tuned[i].limit)
                 : !paper.empty() ? Json(paper[i].limit)
                                  : Json(nullptr);
    c["value_tuned"] = !tuned.empty() ? Json(tuned[i].value) : Json(nullptr);
    c["value_paper"] = !paper.empty() ? Json(paper[i].value) : Json(nullptr);
    c["g_tuned"] = r.tuned.eval.ok ? Json(r.tuned.eval.constraints[i]) : Json(nullptr);
    c["g_paper"] = r.paper.eval.ok ? Json(r.paper.eval.constraints[i]) : Json(nullptr);
    cons.push_back(c);
  }
  return cons;
}

// The checks of the tuned gains and whether all of them passed.
Json TuneChecksJson(const TuneResult& r) {
  Json checks;
  checks["stiffness"] = ToJson(r.tuned.stiffness);
  checks["integrator_validity"] = ToJson(r.validity);
  checks["jacobian"] = ToJson(r.jacobian);
  checks["sample_rate_sensitivity"] = {{"tuned", SensitivityToJson(r.sensitivity)},
                                       {"paper", SensitivityToJson(r.paper_sensitivity)}};
  checks["all_passed"] =
      r.found && r.tuned.eval.Feasible(kConstraintTol) && r.tuned.stiffness.pass && r.validity.pass;
  return checks;
}

// Each start's evaluations, best cost and stage results.
Json StartsDetailJson(const TuneResult& r) {
  Json st = Json::array();
  for (const StartSummary& s : r.starts) {
    Json x;
    x["start"] = s.start;
    x["evaluations"] = s.evaluations;
    x["found"] = s.found;
    x["best_cost"] = s.found ? Json(s.best_cost) : Json(nullptr);
    Json sr = Json::array();
    for (const StageResult& g : s.stages)
      sr.push_back({{"termination", ToString(g.termination)},
                    {"message", g.message},
                    {"evaluations", g.evaluations},
                    {"seconds", g.seconds}});
    x["stages"] = sr;
    st.push_back(x);
  }
  return st;
}

// How the result came about: the build, the pipeline and its options, the effort and the
// per-start detail.
Json TuneProvenanceJson(const TuneOptions& o, const TuneProvenance& prov, const TuneResult& r) {
  Json pv;
  pv["smctune"] = ProvenanceJson();
  pv["pipeline"] = prov.pipeline;
  Json stages = Json::array();
  for (const PipelineStage& s : o.pipeline)
    stages.push_back({{"algorithm", s.algorithm}, {"budget", s.budget}});
  pv["stages"] = stages;
  pv["xtol_rel"] = o.xtol_rel;
  pv["ftol_rel"] = o.ftol_rel;
  pv["seed"] = prov.seed;
  pv["threads"] = prov.threads;
  pv["batch_threads"] = prov.batch_threads;
  pv["lanes"] = prov.lanes;
  pv["mpi_ranks"] = prov.mpi_ranks;
  pv["starts"] = prov.starts;
  pv["budget"] = prov.budget;
  pv["max_seconds"] = prov.max_seconds;
  pv["evaluations"] = r.evaluations;
  pv["check_simulations"] = r.check_simulations;
  pv["integrator_artefacts"] = r.artefacts;
  Json fails = Json::object();
  for (const auto& [k, v] : r.failures) fails[k] = v;
  pv["failures"] = fails;
  pv["wall_seconds"] = r.seconds;
  pv["starts_detail"] = StartsDetailJson(r);
  return pv;
}

}  // namespace

Json TuneResultJson(const SimulationTuningProblem& p, const TuneOptions& o,
                    const TuneProvenance& prov, const TuneResult& r) {
  Json j = GainSetToJson(r.best);
  Json t;
  t["found"] = r.found;
  t["start_feasible"] = r.start_feasible;
  t["improved_on_start"] = r.improved_on_start;
  t["interrupted"] = r.interrupted;
  t["scenarios"] = Json::array();
  for (const Scenario& sc : p.setup().scenarios) t["scenarios"].push_back(ScenarioToJson(sc));
  t["simulation"] = SimOptionsToJson(p.setup().sim);
  t["free_parameters"] = FreeParametersJson(p, r);
  t["objective"] = prov.objective;
  t["constraints"] = prov.constraints;
  t["cost"] = {{"tuned", r.tuned.eval.ok ? Json(r.tuned.eval.cost) : Json(nullptr)},
               {"paper", p.paper_cost()}};
  t["constraint_values"] = ConstraintValuesJson(p, r);
  t["design_metrics"] = DesignMetricsJson(p, r);
  t["metrics"] = {{"tuned", RunsJson(p, r.tuned)}, {"paper", RunsJson(p, r.paper)}};
  t["checks"] = TuneChecksJson(r);
  t["provenance"] = TuneProvenanceJson(o, prov, r);
  j[kGainSetAnnotationKey] = t;
  return j;
}

StudyStore::History HistoryOf(const SimulationTuningProblem& p, const TuneResult& r) {
  StudyStore::History h;
  for (const FreeParameter& f : p.setup().space.parameters()) h.parameters.push_back(f.name);
  h.extras = p.extra_names();
  h.rows = r.history;
  return h;
}

std::string HistoryCsv(const StudyStore::History& table) {
  // Names (free parameters, scenario metrics) and failure texts are CSV fields (results/csv.hpp).
  std::vector<std::string> head = {"start", "stage", "index"};
  head.insert(head.end(), table.parameters.begin(), table.parameters.end());
  for (const char* c : {"cost", "feasible", "outcome"}) head.emplace_back(c);
  head.insert(head.end(), table.extras.begin(), table.extras.end());
  for (const char* c : {"accepted_best", "artefact", "wall_seconds"}) head.emplace_back(c);
  std::string out;
  AppendCsvRecord(&out, head);
  char buf[64];
  auto num = [&](double v) {
    if (!std::isfinite(v)) return std::string("");
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  const std::size_t nextra = table.extras.size(), dim = table.parameters.size();
  for (const HistoryRow& h : table.rows) {
    out += std::to_string(h.start) + "," + std::to_string(h.stage) + "," + std::to_string(h.index);
    // Appended piecewise: `"," + std::string(...)` trips GCC 12's false -Wrestrict (GCC PR 105651).
    for (std::size_t i = 0; i < dim; ++i) {
      out += ',';
      if (i < h.values.size()) out += num(h.values[i]);
    }
    out += ',';
    if (h.eval.ok) out += num(h.eval.cost);
    out += std::string(",") + (h.eval.Feasible(kConstraintTol) ? "1" : "0");
    out += ',';
    out += h.eval.ok ? std::string("ok") : CsvField(h.eval.failure);
    for (std::size_t i = 0; i < nextra; ++i) {
      out += ',';
      if (i < h.eval.extras.size()) out += num(h.eval.extras[i]);
    }
    out += std::string(",") + (h.accepted_best ? "1" : "0") + "," + (h.artefact ? "1" : "0");
    std::snprintf(buf, sizeof buf, ",%.3f\n", h.wall_seconds);
    out += buf;
  }
  return out;
}

std::string TunePerSampleCsv(const SimulationTuningProblem& p, const TuneResult& r) {
  std::string out;
  AppendCsvRecord(&out, {"scenario", "group", "metric", "paper_outcome", "tuned_outcome", "paper",
                         "tuned", "ratio"});
  auto num = [](std::optional<double> v) {
    return v && std::isfinite(*v) ? FormatNumber("%.17g", *v) : std::string();
  };
  for (std::size_t g = 0; g < p.groups().size(); ++g) {
    const ScenarioGroup& grp = p.groups()[g];
    for (std::size_t s = grp.first; s < grp.first + grp.count; ++s) {
      if (s >= r.tuned.runs.size() || s >= r.paper.runs.size()) continue;
      const Evaluation &a = r.paper.runs[s], &b = r.tuned.runs[s];
      const double T = p.setup().scenarios[s].duration;
      for (const std::string& m : p.objective_metrics()) {
        std::optional<double> va, vb, ratio;
        if (a.sim.ok()) va = a.metrics.Get(m, T);
        if (b.sim.ok()) vb = b.metrics.Get(m, T);
        if (va && vb && *va != 0.0) ratio = *vb / *va;
        AppendCsvRecord(&out, {p.setup().scenarios[s].name, grp.name, m, ToString(a.sim.outcome),
                               ToString(b.sim.outcome), num(va), num(vb), num(ratio)});
      }
    }
  }
  return out;
}

std::string TuneResultMarkdown(const SimulationTuningProblem& p, const TuneResult& r) {
  std::string md = "## Tuned " + r.best.name +
                   (!r.found               ? " (no valid set found)"
                    : !r.improved_on_start ? " (found nothing better than the start point)"
                                           : "") +
                   "\n\n";
  md += "cost " + (r.tuned.eval.ok ? FormatNumber("%.4f", r.tuned.eval.cost) : std::string("n/a")) +
        " (paper " + FormatNumber("%.4f", p.paper_cost()) + "), " + std::to_string(r.evaluations) +
        " evaluations, " + FormatNumber("%.1f", r.seconds) + " s; reference filter " +
        ToString(p.setup().space.base().reference_filter) +
        " for both the paper's and the tuned gains\n\n";
  // One row per metric and group: a scenario of its own, or a sampled ensemble's aggregate
  // (what the cost read); the samples' own rows are in per-sample.csv (TunePerSampleCsv).
  md += "| scenario | metric | paper | tuned | ratio |\n|---|---|---|---|---|\n";
  std::vector<long> failed;
  const std::vector<Metrics> tuned_groups = r.tuned.runs.size() == p.setup().scenarios.size()
                                                ? p.GroupMetrics(r.tuned.runs, &failed)
                                                : std::vector<Metrics>{};
  bool sampled = false;
  for (std::size_t g = 0; g < tuned_groups.size() && g < p.paper_group_metrics().size(); ++g) {
    const ScenarioGroup& grp = p.groups()[g];
    const std::string label =
        grp.count == 1
            ? p.setup().scenarios[grp.first].name
            : grp.name + " (" + grp.aggregate.ToString() + " of " +
                  std::to_string(grp.count - static_cast<std::size_t>(failed[g])) + " samples)";
    sampled = sampled || grp.count > 1;
    for (const std::string& m : p.objective_metrics()) {
      const double a = p.paper_group_metrics()[g].Get(m, p.group_durations()[g]);
      const double b = tuned_groups[g].Get(m, p.group_durations()[g]);
      md += "| " + MarkdownText(label) + " | " + m + " | " + FormatNumber("%.5g", a) + " | " +
            FormatNumber("%.5g", b) + " | " + FormatNumber("%.3f", b / a) + " |\n";
    }
  }
  if (sampled) md += "\nper sample: per-sample.csv\n";
  const auto names = p.constraint_names();
  const auto tuned = Readings(p, r.tuned), paper = Readings(p, r.paper);
  if (!names.empty() && !tuned.empty() && !paper.empty()) {
    md += "\n| constraint | limit | paper | tuned | g tuned (<= 0: met) |\n|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < names.size(); ++i)
      md += "| " + names[i] + " | " + FormatNumber("%.5g", tuned[i].limit) + " | " +
            FormatNumber("%.5g", paper[i].value) + " | " + FormatNumber("%.5g", tuned[i].value) +
            " | " + FormatNumber("%.3g", tuned[i].g) + " |\n";
  }
  const Json dm = DesignMetricsJson(p, r);
  if (!dm["tuned"].empty()) {
    md += "\ndesign metrics (paper -> tuned):";
    for (const auto& [k, v] : dm["tuned"].items())
      md += " " + k + " " + FormatNumber("%.4g", dm["paper"].value(k, std::nan(""))) + " -> " +
            FormatNumber("%.4g", v.get<double>());
    md += "\n";
  }
  md += "\nchecks: stiffness " + std::string(r.tuned.stiffness.pass ? "pass" : "FAIL") +
        ", integrator validity " + (r.validity.pass ? "pass" : "FAIL") + " (max dev " +
        FormatNumber("%.2e", r.validity.max_rel_dev) + "), Jacobian rho*h " +
        FormatNumber("%.3g", r.jacobian.radius_times_h) + "\n";
  if (!r.failures.empty()) {
    md += "failures:";
    for (const auto& [k, v] : r.failures) md += " " + k + "=" + std::to_string(v);
    md += "\n";
  }
  if (r.artefacts > 0) md += "integrator artefacts rejected: " + std::to_string(r.artefacts) + "\n";
  return md;
}

}  // namespace smctune
