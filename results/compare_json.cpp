#include "results/compare_report.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/math.hpp"
#include "results/checks_json.hpp"
#include "results/paper_table.hpp"
#include "results/run_io.hpp"

namespace smctune {

// ---------------------------------------------------------------------------------------------
// JSON

namespace {

Json JNum(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

// (a - b) / |b| in percent; null if undefined.
Json RelPct(const Json& a, const Json& b) {
  if (!a.is_number() || !b.is_number()) return nullptr;
  const double x = a.get<double>(), y = b.get<double>();
  if (y == 0.0 || !std::isfinite(x) || !std::isfinite(y)) return nullptr;
  return JNum(100.0 * (x - y) / std::abs(y));
}

Json MetricJson(const Metrics& m, const std::string& name, double window_end) {
  if (!m.Has(name)) return nullptr;
  const MetricDef& d = MetricByName(name);
  if (MayNeverHappen(d.fold) && !m.Value(d.id)) return nullptr;
  return JNum(m.Get(name, window_end));
}

Json RunMetricsJson(const Metrics& m, double window_end) {
  Json j = Json::object();
  for (const std::string& n : MetricNames())
    if (m.Has(n)) j[n] = MetricJson(m, n, window_end);
  return j;
}

Json TuningSummary(const Json& t) {
  Json s;
  auto get = [&](const char* a, const char* b) -> Json {
    if (!t.is_object() || !t.contains(a) || !t[a].is_object() || !t[a].contains(b)) return nullptr;
    const Json& x = t[a][b];
    return x.is_primitive() ? x : Json(nullptr);
  };
  s["all_passed"] = get("checks", "all_passed");
  s["pipeline"] = get("provenance", "pipeline");
  s["evaluations"] = get("provenance", "evaluations");
  s["seed"] = get("provenance", "seed");
  return s;
}

// Per set: a summary over the variants, then each variant's reports in the one JSON form of
// results/checks_json.hpp.
Json ChecksJson(const std::vector<CompareVariantChecks>& checks) {
  bool stiff = true, valid = true;
  double worst = 0.0;
  Json vs = Json::array();
  for (const CompareVariantChecks& c : checks) {
    stiff = stiff && c.stiffness.pass;
    valid = valid && c.validity.pass;
    worst = std::max(worst, c.validity.max_rel_dev);
    vs.push_back({{"variant", c.variant},
                  {"stiffness", ToJson(c.stiffness)},
                  {"integrator_validity", ToJson(c.validity)},
                  {"sample_rate_sensitivity", SensitivityToJson(c.sensitivity)}});
  }
  Json j;
  j["all_passed"] = stiff && valid;
  j["stiffness_pass"] = stiff;
  j["validity_pass"] = valid;
  j["validity_max_rel_dev_pct"] = JNum(100.0 * worst);
  j["variants"] = vs;
  return j;
}

}  // namespace

std::vector<std::pair<std::string, Json>> FlattenJson(const Json& j) {
  std::vector<std::pair<std::string, Json>> out;
  auto rec = [&](auto&& self, const Json& x, const std::string& prefix) -> void {
    if (x.is_object()) {
      for (auto it = x.begin(); it != x.end(); ++it)
        self(self, it.value(), prefix.empty() ? it.key() : prefix + "." + it.key());
    } else if (x.is_array()) {
      for (std::size_t i = 0; i < x.size(); ++i)
        self(self, x[i], prefix.empty() ? std::to_string(i) : prefix + "." + std::to_string(i));
    } else {
      out.emplace_back(prefix, x);
    }
  };
  rec(rec, j, "");
  return out;
}

namespace {

// One entry of "variants": its runs, the metric table and (built-in paper-4.1) Table 3.
Json VariantJson(const CompareData& d, std::size_t v) {
  const CompareVariant& var = d.variants[v];
  const double T = var.scenario.duration;
  Json jv;
  jv["variant"] = var.spec;
  jv["scenario"] = var.scenario_arg;
  jv["filter"] = var.filter ? Json(ToString(*var.filter)) : Json(nullptr);
  jv["slug"] = var.slug;
  jv["duration"] = var.scenario.duration;
  jv["sample_time"] = var.scenario.sample_time;
  Json runs = Json::array();
  for (std::size_t i = 0; i < d.sets.size(); ++i) {
    const Evaluation& ev = d.runs[v][i];
    runs.push_back({{"set", d.sets[i].id},
                    {"reference_filter", ToString(ConfigFor(d.sets[i], var).reference_filter)},
                    {"outcome", ToString(ev.sim.outcome)},
                    {"message", ev.sim.message},
                    {"metrics", RunMetricsJson(ev.metrics, T)}});
  }
  jv["runs"] = runs;
  Json table = Json::array();
  for (const std::string& name : MetricNames()) {
    bool any = false;
    for (std::size_t i = 0; i < d.sets.size(); ++i) any = any || d.runs[v][i].metrics.Has(name);
    if (!any) continue;
    Json row;
    row["metric"] = name;
    const Json paper = MetricJson(d.runs[v][0].metrics, name, T);
    row["paper"] = paper;
    Json cells = Json::array();
    const bool paper_ok = d.runs[v][0].sim.ok();
    for (std::size_t i = 1; i < d.sets.size(); ++i) {
      const Json val = MetricJson(d.runs[v][i].metrics, name, T);
      // A failed run's metrics cover only the part it ran: no change is computed against it.
      const bool both_ok = paper_ok && d.runs[v][i].sim.ok();
      cells.push_back({{"set", d.sets[i].id},
                       {"value", val},
                       {"rel_change_pct", both_ok ? RelPct(val, paper) : Json(nullptr)}});
    }
    row["sets"] = cells;
    table.push_back(row);
  }
  jv["metrics_table"] = table;
  if (var.scenario_arg == "paper-4.1") {
    const std::string pname = d.sets[0].config.name;
    for (const PaperTable3Entry& e : PaperTable3()) {
      if (ToString(e.controller) != pname) continue;
      Json t3;
      t3["controller"] = pname;
      Json rows = Json::array();
      for (const auto& [metric, printed] :
           {std::pair<std::string, double>{"ise", e.ise}, {"iae", e.iae}}) {
        Json row;
        row["metric"] = metric;
        row["table3"] = printed;
        const Json regen = MetricJson(d.runs[v][0].metrics, metric, T);
        row["paper_gains"] = regen;
        row["diff_pct"] = d.runs[v][0].sim.ok() ? RelPct(regen, Json(printed)) : Json(nullptr);
        Json cells = Json::array();
        for (std::size_t i = 1; i < d.sets.size(); ++i) {
          const Json val = MetricJson(d.runs[v][i].metrics, metric, T);
          cells.push_back(
              {{"set", d.sets[i].id},
               {"value", val},
               {"diff_pct", d.runs[v][i].sim.ok() ? RelPct(val, Json(printed)) : Json(nullptr)}});
        }
        row["sets"] = cells;
        rows.push_back(row);
      }
      t3["rows"] = rows;
      jv["paper_table3"] = t3;
    }
  }
  return jv;
}

// Gains side by side: union of the flattened keys, the paper's order first.
Json GainsJson(const CompareData& d) {
  std::vector<std::vector<std::pair<std::string, Json>>> flat;
  for (const CompareSet& s : d.sets) flat.push_back(FlattenJson(GainSetToJson(s.config)));
  std::vector<std::string> keys;
  std::set<std::string> seen;
  for (const auto& f : flat)
    for (const auto& [k, val] : f)
      if (seen.insert(k).second) keys.push_back(k);
  auto lookup = [](const std::vector<std::pair<std::string, Json>>& f, const std::string& k) {
    for (const auto& [kk, val] : f)
      if (kk == k) return val;
    return Json(nullptr);
  };
  Json grows = Json::array();
  for (const std::string& k : keys) {
    Json row;
    row["key"] = k;
    const Json p = lookup(flat[0], k);
    row["paper"] = p;
    Json cells = Json::array();
    for (std::size_t i = 1; i < d.sets.size(); ++i) {
      const Json val = lookup(flat[i], k);
      cells.push_back({{"set", d.sets[i].id}, {"value", val}, {"changed", val != p}});
    }
    row["sets"] = cells;
    grows.push_back(row);
  }
  return {{"rows", grows}};
}

Json PlotsJson(const CompareData& d, const PlotOutput& plots) {
  Json pj;
  pj["directory"] = "plots";
  pj["decimation"] = {{"dense_head", kPlotDenseHead},
                      {"bin", kPlotBin},
                      {"rule",
                       "every instant of the dense head, then per bin the samples of the "
                       "minimum and the maximum of every column, and the last instant"}};
  pj["png_size"] = {1000, 600};
  Json cols = Json::array();
  // The first variant's units (each data file's own header carries its variant's).
  const SignalUnits units = d.variants.empty() ? SignalUnits() : d.variants[0].scenario.units;
  for (const PlotColumnDef& c : kPlotColumnTable) cols.push_back(PlotColumnHeader(c, units));
  pj["columns"] = cols;
  Json dcols = Json::array();
  for (const PlotColumnDef& c : kPlotDifferenceTable) dcols.push_back(PlotColumnHeader(c, units));
  pj["difference_columns"] = dcols;
  Json files = Json::array();
  for (const auto& [name, text] : CompareDataFiles(d)) files.push_back("plots/" + name);
  pj["data_files"] = files;
  Json figs = Json::array();
  for (const CompareFigure& f : CompareVariantFigures(d)) {
    const std::string& n = f.figure.name;
    const bool ok = std::find(plots.pngs.begin(), plots.pngs.end(), n + ".png") != plots.pngs.end();
    figs.push_back({{"name", n},
                    {"title", f.figure.title},
                    {"variant", f.variant},
                    {"script", "plots/" + n + ".gp"},
                    {"png", ok ? Json("plots/" + n + ".png") : Json(nullptr)},
                    {"svg", ok ? Json("plots/" + n + ".svg") : Json(nullptr)}});
  }
  pj["figures"] = figs;
  pj["gnuplot"] = plots.gnuplot_found ? "found" : "not found";
  pj["rendered"] = plots.gnuplot_found && plots.failures.empty();
  pj["failures"] = plots.failures;
  return pj;
}

}  // namespace

Json ComparisonJson(const CompareData& d, const PlotOutput& plots) {
  Json j;
  j["report"] = "smctune compare";
  j["provenance"] = ProvenanceJson();
  j["simulation"] = SimOptionsToJson(d.options);
  j["paper_controller"] = d.sets.at(0).config.name;
  j["verdict"] = VerdictJson(d);

  Json sets = Json::array();
  for (const CompareSet& s : d.sets)
    sets.push_back({{"id", s.id},
                    {"label", s.label},
                    {"file", s.file.empty() ? Json(nullptr) : Json(s.file)},
                    {"controller", s.config.name},
                    {"reference_filter", ToString(s.config.reference_filter)},
                    {"realisation", ToString(s.config.realisation)}});
  j["sets"] = sets;

  Json variants = Json::array();
  for (std::size_t v = 0; v < d.variants.size(); ++v) variants.push_back(VariantJson(d, v));
  j["variants"] = variants;

  j["gains"] = GainsJson(d);

  Json checks = Json::array();
  for (std::size_t i = 0; i < d.sets.size(); ++i) {
    Json c;
    c["set"] = d.sets[i].id;
    const Json cj = i < d.checks.size() ? ChecksJson(d.checks[i]) : Json(nullptr);
    if (cj.is_object())
      for (auto it = cj.begin(); it != cj.end(); ++it) c[it.key()] = it.value();
    c["tuning"] = d.sets[i].tuning ? TuningSummary(*d.sets[i].tuning) : Json(nullptr);
    checks.push_back(c);
  }
  j["checks"] = checks;

  Json conv = Json::array();
  for (std::size_t i = 1; i < d.sets.size(); ++i)
    if (d.sets[i].history) {
      const std::string name = CompareHistoryFileName(d, i);
      conv.push_back(HistoryJson(d.sets[i].id, *d.sets[i].history, d.sets[i].tuning,
                                 "plots/" + name + ".dat", name));
    }
  j["convergence"] = conv;

  j["plots"] = PlotsJson(d, plots);
  return j;
}

}  // namespace smctune
