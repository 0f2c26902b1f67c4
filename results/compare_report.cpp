#include "results/compare_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "core/integrator.hpp"
#include "core/math.hpp"
#include "results/paper_table.hpp"
#include "results/run_io.hpp"

namespace smctune {

// ---------------------------------------------------------------------------------------------
// Inputs

const std::vector<std::string>& DefaultCompareVariants() {
  static const std::vector<std::string> v = {"paper-4.1", "paper-4.2:atd", "paper-4.2:fd"};
  return v;
}

namespace {

bool IsBuiltin(const std::string& name) {
  const auto& b = BuiltinScenarioNames();
  return std::find(b.begin(), b.end(), name) != b.end();
}

std::string Slug(const std::string& s) {
  std::string out;
  for (char ch : s) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                    (ch >= '0' && ch <= '9') || ch == '.' || ch == '-' || ch == '_';
    out += ok ? ch : '_';
  }
  return out.empty() ? std::string("scenario") : out;
}

std::string Lower(std::string s) {
  for (char& ch : s)
    if (ch >= 'A' && ch <= 'Z') ch = static_cast<char>(ch - 'A' + 'a');
  return s;
}

}  // namespace

CompareVariant ParseCompareVariant(const std::string& spec) {
  CompareVariant v;
  v.spec = spec;
  v.scenario_arg = spec;
  const auto pos = spec.rfind(':');
  if (pos != std::string::npos && !IsBuiltin(spec) && !std::filesystem::exists(spec)) {
    const std::string suffix = Lower(spec.substr(pos + 1));
    if (suffix != "none" && suffix != "fd" && suffix != "atd")
      throw InputError("scenario variant \"" + spec + "\": unknown reference filter \"" +
                       spec.substr(pos + 1) + "\" (valid: none, fd, atd)");
    v.scenario_arg = spec.substr(0, pos);
    v.filter = ReferenceFilterFromString(suffix);
  }
  if (v.scenario_arg.empty())
    throw InputError("scenario variant \"" + spec + "\" names no scenario");
  v.scenario = LoadScenario(v.scenario_arg);
  std::string err;
  if (!v.scenario.IsValid(&err)) throw InputError(v.scenario_arg + ": " + err);
  const std::string base = IsBuiltin(v.scenario_arg)
                               ? v.scenario_arg
                               : std::filesystem::path(v.scenario_arg).stem().string();
  v.slug = Slug(base) + (v.filter ? "_" + ToString(*v.filter) : std::string());
  v.title =
      (IsBuiltin(v.scenario_arg) ? v.scenario_arg
                                 : std::filesystem::path(v.scenario_arg).filename().string()) +
      (v.filter ? ":" + ToString(*v.filter) : std::string());
  return v;
}

ControllerConfig PaperSetFor(const ControllerConfig& first) {
  if (Lower(first.name) == "custom") return PaperPreset(PaperController::kRbfdospnftsm);
  return PaperPreset(PaperControllerFromString(first.name));
}

ControllerConfig ConfigFor(const CompareSet& set, const CompareVariant& v) {
  ControllerConfig c = set.config;
  if (v.filter) c.reference_filter = *v.filter;
  return c;
}

// ---------------------------------------------------------------------------------------------
// Figures

std::string CompareDataFileName(const CompareData& d, std::size_t v, std::size_t i) {
  return d.variants[v].slug + "__" + d.sets[i].id + ".dat";
}

std::vector<std::pair<std::string, std::string>> CompareDataFiles(const CompareData& d) {
  std::vector<std::pair<std::string, std::string>> files;
  for (std::size_t v = 0; v < d.variants.size(); ++v)
    for (std::size_t i = 0; i < d.sets.size(); ++i)
      files.emplace_back(CompareDataFileName(d, v, i), PlotDataText(d.runs[v][i].trajectory));
  return files;
}

namespace {

struct VariantFigure {
  std::string variant;  // spec, or "A vs B" for the tracking figure
  PlotFigure figure;
};

PlotRun RunFor(const CompareData& d, std::size_t v, std::size_t i, const std::string& suffix,
               std::string color) {
  const Evaluation& ev = d.runs[v][i];
  std::string label = d.sets[i].label + suffix;
  if (!ev.sim.ok()) label += " (" + ToString(ev.sim.outcome) + ")";
  return PlotRun{label, CompareDataFileName(d, v, i),
                 ConfigFor(d.sets[i], d.variants[v]).use_observer, std::move(color)};
}

std::vector<VariantFigure> AllFigures(const CompareData& d) {
  std::vector<VariantFigure> out;
  std::set<std::string> used;
  auto unique = [&](std::string name) {
    std::string n = name;
    for (int k = 2; used.count(n); ++k) n = name + "-" + std::to_string(k);
    used.insert(n);
    return n;
  };
  for (std::size_t v = 0; v < d.variants.size(); ++v) {
    std::vector<PlotRun> runs;
    for (std::size_t i = 0; i < d.sets.size(); ++i) runs.push_back(RunFor(d, v, i, "", ""));
    for (PlotFigure& f : StandardFigures(d.variants[v].slug, d.variants[v].title, runs)) {
      f.name = unique(f.name);
      out.push_back({d.variants[v].spec, f});
    }
  }
  // Tracking with and without the differentiator, per scenario with both variants.
  std::set<std::string> done;
  for (std::size_t a = 0; a < d.variants.size(); ++a) {
    const CompareVariant& va = d.variants[a];
    if (va.filter != ReferenceFilter::kAtd || done.count(va.scenario_arg)) continue;
    for (std::size_t b = 0; b < d.variants.size(); ++b) {
      const CompareVariant& vb = d.variants[b];
      if (vb.filter != ReferenceFilter::kFd || vb.scenario_arg != va.scenario_arg) continue;
      done.insert(va.scenario_arg);
      std::vector<PlotRun> runs;
      for (std::size_t i = 0; i < d.sets.size(); ++i) {
        runs.push_back(RunFor(d, a, i, ", atd", PlotColor(2 * i)));
        runs.push_back(RunFor(d, b, i, ", fd", PlotColor(2 * i + 1)));
      }
      std::string base = va.slug;
      if (base.size() > 4 && base.substr(base.size() - 4) == "_atd")
        base = base.substr(0, base.size() - 4);
      PlotFigure f = TrackingFigure(unique(base + "_tracking_atd_vs_fd"),
                                    va.title.substr(0, va.title.size() - 4) +
                                        ": tracking with (atd) and without (fd) the differentiator",
                                    runs);
      out.push_back({va.spec + " vs " + vb.spec, f});
      break;
    }
  }
  return out;
}

}  // namespace

std::vector<PlotFigure> CompareFigures(const CompareData& d) {
  std::vector<PlotFigure> out;
  for (const VariantFigure& f : AllFigures(d)) out.push_back(f.figure);
  return out;
}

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
  if (name == "arrival_time" && !m.arrival_time) return nullptr;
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

Json ChecksJson(const CompareChecks& c) {
  Json j;
  bool stiff = true;
  Json sv = Json::array();
  for (const CompareStiffness& s : c.stiffness) {
    stiff = stiff && s.pass;
    sv.push_back({{"variant", s.variant},
                  {"step", JNum(s.step)},
                  {"observer_lambda_h", JNum(s.observer_lambda_h)},
                  {"differentiator_lambda_h", JNum(s.differentiator_lambda_h)},
                  {"limit", JNum(s.limit)},
                  {"applies", s.applies},
                  {"pass", s.pass}});
  }
  bool valid = true;
  double worst = 0.0;
  Json vv = Json::array();
  for (const CompareValidity& v : c.validity) {
    valid = valid && v.pass;
    worst = std::max(worst, v.max_rel_dev);
    vv.push_back({{"variant", v.variant},
                  {"pass", v.pass},
                  {"max_rel_dev_pct", JNum(100.0 * v.max_rel_dev)},
                  {"failure", v.failure}});
  }
  Json se = Json::array();
  for (const CompareSensitivity& s : c.sensitivity)
    se.push_back({{"variant", s.variant},
                  {"metric", s.metric},
                  {"value", JNum(s.value)},
                  {"value_half_ts", JNum(s.value_half_ts)},
                  {"rel_change_pct", JNum(100.0 * s.rel_change)}});
  j["all_passed"] = stiff && valid;
  j["stiffness"] = {{"margin", c.stiffness_margin},
                    {"rk4_limit", kRk4RealStabilityLimit},
                    {"pass", stiff},
                    {"variants", sv}};
  j["integrator_validity"] = {{"tolerance_pct", JNum(100.0 * c.validity_tolerance)},
                              {"rk4_substeps_factor", 2},
                              {"dopri5_rtol", 1e-10},
                              {"dopri5_atol", 1e-12},
                              {"metrics", c.validity_metrics},
                              {"pass", valid},
                              {"max_rel_dev_pct", JNum(100.0 * worst)},
                              {"variants", vv}};
  j["sample_rate_sensitivity"] = {{"entries", se}};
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

Json ComparisonJson(const CompareData& d, const PlotOutput& plots) {
  Json j;
  j["report"] = "smctune compare";
  j["provenance"] = ProvenanceJson();
  j["simulation"] = SimOptionsToJson(d.options);
  j["paper_controller"] = d.sets.at(0).config.name;

  Json sets = Json::array();
  for (const CompareSet& s : d.sets)
    sets.push_back({{"id", s.id},
                    {"label", s.label},
                    {"file", s.file.empty() ? Json(nullptr) : Json(s.file)},
                    {"controller", s.config.name},
                    {"reference_filter", ToString(s.config.reference_filter)}});
  j["sets"] = sets;

  Json variants = Json::array();
  for (std::size_t v = 0; v < d.variants.size(); ++v) {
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
      for (std::size_t i = 1; i < d.sets.size(); ++i) {
        const Json val = MetricJson(d.runs[v][i].metrics, name, T);
        cells.push_back(
            {{"set", d.sets[i].id}, {"value", val}, {"rel_change_pct", RelPct(val, paper)}});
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
          row["diff_pct"] = RelPct(regen, Json(printed));
          Json cells = Json::array();
          for (std::size_t i = 1; i < d.sets.size(); ++i) {
            const Json val = MetricJson(d.runs[v][i].metrics, metric, T);
            cells.push_back(
                {{"set", d.sets[i].id}, {"value", val}, {"diff_pct", RelPct(val, Json(printed))}});
          }
          row["sets"] = cells;
          rows.push_back(row);
        }
        t3["rows"] = rows;
        jv["paper_table3"] = t3;
      }
    }
    variants.push_back(jv);
  }
  j["variants"] = variants;

  // Gains side by side: union of the flattened keys, the paper's order first.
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
  j["gains"] = {{"rows", grows}};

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

  Json pj;
  pj["directory"] = "plots";
  pj["decimation"] = kPlotDecimation;
  pj["dense_head"] = kPlotDenseHead;
  pj["png_size"] = {1000, 600};
  pj["columns"] = kPlotColumns;
  Json files = Json::array();
  for (std::size_t v = 0; v < d.variants.size(); ++v)
    for (std::size_t i = 0; i < d.sets.size(); ++i)
      files.push_back("plots/" + CompareDataFileName(d, v, i));
  pj["data_files"] = files;
  Json figs = Json::array();
  for (const VariantFigure& f : AllFigures(d)) {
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
  j["plots"] = pj;
  return j;
}

// ---------------------------------------------------------------------------------------------
// Markdown, from the JSON only

std::string FormatJsonNumber(const Json& v) {
  char b[64];
  if (v.is_number_unsigned()) {
    std::snprintf(b, sizeof b, "%llu", static_cast<unsigned long long>(v.get<std::uint64_t>()));
  } else if (v.is_number_integer()) {
    std::snprintf(b, sizeof b, "%lld", static_cast<long long>(v.get<std::int64_t>()));
  } else if (v.is_number()) {
    std::snprintf(b, sizeof b, kValueFormat, v.get<double>());
  } else {
    return "n/a";
  }
  return b;
}

namespace {

std::string Cell(const Json& v) {
  if (v.is_null()) return "n/a";
  if (v.is_number()) return FormatJsonNumber(v);
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

std::string MetricCell(const std::string& metric, const Json& v) {
  if (v.is_null() && metric == "arrival_time") return "never";
  return Cell(v);
}

std::string Pct(const Json& v, const char* format = kPercentFormat) {
  if (!v.is_number()) return "n/a";
  char b[64];
  std::snprintf(b, sizeof b, format, v.get<double>());
  return b;
}
// Deviations and tolerances are magnitudes: no sign.
std::string AbsPct(const Json& v) { return Pct(v, kMagnitudePercentFormat); }

std::string PassFail(const Json& v) {
  if (!v.is_boolean()) return "n/a";
  return v.get<bool>() ? "pass" : "FAIL";
}

std::string Str(const Json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_string()) return "";
  return j[key].get<std::string>();
}

std::string Row(const std::vector<std::string>& cells) {
  std::string r = "|";
  for (const std::string& c : cells) r += " " + c + " |";
  return r + "\n";
}

std::string Rule(std::size_t n) {
  std::string r = "|";
  for (std::size_t i = 0; i < n; ++i) r += "---|";
  return r + "\n";
}

}  // namespace

std::string CompareReportMarkdown(const Json& c) {
  std::string md;
  const Json& sets = c["sets"];
  std::vector<std::string> ids;
  for (const Json& s : sets) ids.push_back(Str(s, "id"));
  const Json& sim = c["simulation"];

  md += "# Tuned gains vs the paper's gains\n\n";
  md += "smctune " + Str(c["provenance"], "version") + " (commit " +
        Str(c["provenance"], "git_commit") + "). Every run re-simulated here with " +
        Str(sim, "integrator");
  if (sim.contains("substeps")) md += ", " + Cell(sim["substeps"]) + " step(s) per control period";
  md += ". Paper gains: " + Str(c, "paper_controller") +
        " with the Table 2 values. All numbers are in comparison.json.\n\n";

  md += "## Gain sets\n\n";
  md += Row({"id", "label", "file", "controller", "own reference filter"}) + Rule(5);
  for (const Json& s : sets)
    md += Row({Str(s, "id"), Str(s, "label"), s["file"].is_null() ? "(Table 2)" : Str(s, "file"),
               Str(s, "controller"), Str(s, "reference_filter")});
  md += "\n";

  for (const Json& v : c["variants"]) {
    md += "## Scenario " + Str(v, "variant") + "\n\n";
    md += "Scenario " + Str(v, "scenario") + ", Ts = " + Cell(v["sample_time"]) +
          " s, T = " + Cell(v["duration"]) + " s; reference filter: " +
          (v["filter"].is_null() ? std::string("each set's own")
                                 : Str(v, "filter") + " for every set") +
          ". Change = (set - paper) / |paper|.\n\n";
    std::vector<std::string> head = {"metric", "paper"};
    for (std::size_t i = 1; i < ids.size(); ++i) {
      head.push_back(ids[i]);
      head.push_back(ids[i] + " vs paper");
    }
    md += Row(head) + Rule(head.size());
    {
      std::vector<std::string> r = {"outcome"};
      for (std::size_t i = 0; i < v["runs"].size(); ++i) {
        r.push_back(Str(v["runs"][i], "outcome"));
        if (i > 0) r.push_back("");
      }
      md += Row(r);
      r = {"reference filter"};
      for (std::size_t i = 0; i < v["runs"].size(); ++i) {
        r.push_back(Str(v["runs"][i], "reference_filter"));
        if (i > 0) r.push_back("");
      }
      md += Row(r);
    }
    for (const Json& row : v["metrics_table"]) {
      const std::string m = Str(row, "metric");
      std::vector<std::string> r = {m, MetricCell(m, row["paper"])};
      for (const Json& cell : row["sets"]) {
        r.push_back(MetricCell(m, cell["value"]));
        r.push_back(Pct(cell["rel_change_pct"]));
      }
      md += Row(r);
    }
    md += "\n";
    for (const Json& run : v["runs"])
      if (!Str(run, "message").empty())
        md += "- " + Str(run, "set") + ": " + Str(run, "outcome") + " (" + Str(run, "message") +
              ")\n";
    if (v.contains("paper_table3")) {
      const Json& t3 = v["paper_table3"];
      md +=
          "\n### " + Str(v, "variant") + ": the paper's Table 3 beside the regenerated values\n\n";
      std::vector<std::string> h = {"metric", "Table 3 (" + Str(t3, "controller") + ")",
                                    "paper gains, regenerated", "vs Table 3"};
      for (std::size_t i = 1; i < ids.size(); ++i) {
        h.push_back(ids[i]);
        h.push_back(ids[i] + " vs Table 3");
      }
      md += Row(h) + Rule(h.size());
      for (const Json& row : t3["rows"]) {
        std::vector<std::string> r = {Str(row, "metric"), Cell(row["table3"]),
                                      Cell(row["paper_gains"]), Pct(row["diff_pct"])};
        for (const Json& cell : row["sets"]) {
          r.push_back(Cell(cell["value"]));
          r.push_back(Pct(cell["diff_pct"]));
        }
        md += Row(r);
      }
    }
    md += "\n";
  }

  md += "## Gains side by side\n\n";
  md +=
      "GainSetToJson of each set, flattened; values that differ from the paper's are in "
      "bold.\n\n";
  {
    std::vector<std::string> h = {"key", "paper"};
    for (std::size_t i = 1; i < ids.size(); ++i) h.push_back(ids[i]);
    md += Row(h) + Rule(h.size());
    for (const Json& row : c["gains"]["rows"]) {
      std::vector<std::string> r = {Str(row, "key"), Cell(row["paper"])};
      for (const Json& cell : row["sets"]) {
        const std::string x = Cell(cell["value"]);
        r.push_back(cell["changed"].get<bool>() ? "**" + x + "**" : x);
      }
      md += Row(r);
    }
  }
  md += "\n";

  md += "## Checks (computed here)\n\n";
  md +=
      "A-priori stiffness: linearised observer/differentiator poles, abs(lambda h) against "
      "the margin times RK4's real-axis stability limit. Integrator validity: the metrics "
      "re-simulated with refined integrators. Sample-rate sensitivity: the same set sampled at "
      "Ts/2 (a different controller; reported, not enforced). \"recorded\" is the tuning "
      "annotation of the file, if any.\n\n";
  md += Row({"set", "stiffness", "integrator validity", "max deviation", "all passed here",
             "recorded all_passed", "pipeline", "evaluations", "seed"}) +
        Rule(9);
  for (const Json& ch : c["checks"]) {
    const Json& t = ch["tuning"];
    auto rec = [&](const char* k) { return t.is_object() ? Cell(t[k]) : std::string("-"); };
    md += Row({Str(ch, "set"), PassFail(ch["stiffness"]["pass"]),
               PassFail(ch["integrator_validity"]["pass"]),
               AbsPct(ch["integrator_validity"]["max_rel_dev_pct"]), PassFail(ch["all_passed"]),
               rec("all_passed"), rec("pipeline"), rec("evaluations"), rec("seed")});
  }
  md += "\n";
  for (const Json& ch : c["checks"]) {
    const Json& st = ch["stiffness"];
    const Json& iv = ch["integrator_validity"];
    md += "### Checks of " + Str(ch, "set") + "\n\n";
    md += "Stiffness (margin " + Cell(st["margin"]) + " of the RK4 limit " + Cell(st["rk4_limit"]) +
          "):\n\n";
    md += Row({"variant", "RK4 step h (s)", "observer abs(lambda h)",
               "differentiator abs(lambda h)", "limit", "result"}) +
          Rule(6);
    for (const Json& s : st["variants"])
      md += Row({Str(s, "variant"), Cell(s["step"]), Cell(s["observer_lambda_h"]),
                 Cell(s["differentiator_lambda_h"]), Cell(s["limit"]),
                 s["applies"].get<bool>() ? PassFail(s["pass"]) : std::string("n/a (adaptive)")});
    std::string metrics;
    for (const Json& m : iv["metrics"])
      metrics += (metrics.empty() ? "" : ", ") + m.get<std::string>();
    const std::string refined = "RK4 with " + Cell(iv["rk4_substeps_factor"]) +
                                "x the steps and dopri5 (rtol " + Cell(iv["dopri5_rtol"]) +
                                ", atol " + Cell(iv["dopri5_atol"]) + ")";
    md += "\nIntegrator validity (metrics " + metrics + " against " + refined + ", tolerance " +
          AbsPct(iv["tolerance_pct"]) + "):\n\n";
    md += Row({"variant", "max deviation", "result", "failure"}) + Rule(4);
    for (const Json& s : iv["variants"])
      md += Row({Str(s, "variant"), AbsPct(s["max_rel_dev_pct"]), PassFail(s["pass"]),
                 Str(s, "failure")});
    md += "\nSample-rate sensitivity:\n\n";
    md += Row({"variant", "metric", "at Ts", "at Ts/2", "change"}) + Rule(5);
    for (const Json& s : ch["sample_rate_sensitivity"]["entries"])
      md += Row({Str(s, "variant"), Str(s, "metric"), Cell(s["value"]), Cell(s["value_half_ts"]),
                 Pct(s["rel_change_pct"])});
    md += "\n";
  }

  const Json& p = c["plots"];
  md += "## Plots\n\n";
  std::string cols;
  for (const Json& x : p["columns"]) cols += (cols.empty() ? "" : " ") + x.get<std::string>();
  md += "Data files in " + Str(p, "directory") + "/ (one per run; columns: " + cols +
        "; every one of the first " + Cell(p["dense_head"]) + " control instants, then every " +
        Cell(p["decimation"]) + "th, and the last), one gnuplot script per figure. ";
  if (p["rendered"].get<bool>())
    md += "Rendered with gnuplot (PNG " + Cell(p["png_size"][0]) + "x" + Cell(p["png_size"][1]) +
          " and SVG).\n\n";
  else if (Str(p, "gnuplot") == "not found")
    md += "Not rendered: gnuplot was not found; run `gnuplot NAME.gp` inside " +
          Str(p, "directory") + "/ to render.\n\n";
  else
    md += "Some figures failed to render (see comparison.json plots.failures).\n\n";
  md += Row({"figure", "variant", "title", "files"}) + Rule(4);
  for (const Json& f : p["figures"]) {
    std::string files = "[gp](" + Str(f, "script") + ")";
    if (f["png"].is_string()) files += " [png](" + Str(f, "png") + ") [svg](" + Str(f, "svg") + ")";
    md += Row({Str(f, "name"), Str(f, "variant"), Str(f, "title"), files});
  }
  md += "\n";
  for (const Json& f : p["figures"]) {
    const std::string n = Str(f, "name");
    const bool show = n.size() >= 6 && (n.substr(n.size() - 6) == "_angle" ||
                                        n.find("_tracking_") != std::string::npos);
    if (show && f["png"].is_string()) md += "![" + Str(f, "title") + "](" + Str(f, "png") + ")\n\n";
  }
  return md;
}

}  // namespace smctune
