// The compare section of the report page (results/html_report.hpp): the verdict and, per
// scenario variant, the trajectories of every set with the paper's gains drawn first.
#include <algorithm>
#include <cmath>

#include "results/compare_report.hpp"
#include "results/html_report.hpp"
#include "results/plots.hpp"
#include "results/run_io.hpp"

namespace smctune {

namespace {

std::string Str(const Json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : "";
}

double Metric(const Json& run, const char* name) {
  if (!run.contains("metrics") || !Field(run, "metrics").is_object()) return NAN;
  const Json& m = Field(run, "metrics");
  return m.contains(name) && m[name].is_number() ? m[name].get<double>() : NAN;
}

struct RunData {
  std::string id, label, table;
  bool observer = false;
  Json run;  ///< the variant's "runs" entry
};

// The table of one run: its data file's columns that the figures draw.
Json RunTable(const std::string& path) {
  static const char* const kColumns[] = {"t", "x1", "r", "e_r", "u", "s", "d", "d_hat"};
  const auto cols = ParsePlotTable(ReadReportInput(path), path);
  Json table = Json::object();
  for (const char* want : kColumns) {
    const auto it =
        std::find_if(cols.begin(), cols.end(), [&](const auto& c) { return c.first == want; });
    if (it == cols.end()) throw InputError("report: " + path + " has no column " + want);
    Json v = Json::array();
    for (double x : it->second) v.push_back(PlotValue(x));
    table[want] = v;
  }
  return table;
}

Json Line(const RunData& r, std::size_t i, const std::string& y) {
  return {{"table", r.table},
          {"x", "t"},
          {"y", y},
          {"name", r.label},
          {"color", PlotColor(i)},
          {"width", PlotWidth(i)},
          {"dash", PlotDash(i) > 1}};
}

Json Reference(const RunData& paper, const std::string& y, const std::string& name) {
  return {{"table", paper.table}, {"x", "t"},     {"y", y},      {"name", name},
          {"color", "#000000"},   {"width", 1.2}, {"dash", true}};
}

std::string Values(const std::vector<RunData>& runs, const char* metric) {
  std::string s;
  for (const RunData& r : runs)
    s += (s.empty() ? "" : ", ") + r.id + " " + Sig4(Metric(r.run, metric));
  return s;
}

void VariantFigures(const Json& v, const std::vector<RunData>& runs, const std::string& id,
                    ReportSection& s) {
  const std::string name = Str(v, "variant");
  // The built-in scenario or the file it names gives the signal labels; a file that is gone
  // claims no units rather than the pendulum's.
  SignalLabels L = SignalUnits::Undeclared();
  try {
    L = SignalLabelsOf(ScenarioToJson(LoadScenario(Str(v, "scenario"))));
  } catch (const std::exception&) {
  }
  const std::string t = SignalLabels::Axis("t", L.t_unit);
  auto figure = [&](const std::string& kind, const std::string& y_label, Json lines,
                    const std::string& caption) {
    Json spec = {{"kind", "series"},          {"x_label", t}, {"y_label", y_label}, {"group", id},
                 {"lines", std::move(lines)}, {"height", 260}};
    s.figures.push_back({id + "-" + kind, name + ": " + caption, spec,
                         kind == "angle" ? "Scenario " + name : std::string()});
  };
  Json angle = Json::array(), err = Json::array(), u = Json::array(), sv = Json::array(),
       obs = Json::array();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    angle.push_back(Line(runs[i], i, "x1"));
    err.push_back(Line(runs[i], i, "e_r"));
    u.push_back(Line(runs[i], i, "u"));
    sv.push_back(Line(runs[i], i, "s"));
    if (runs[i].observer) obs.push_back(Line(runs[i], i, "d_hat"));
  }
  angle.push_back(Reference(runs[0], "r", "reference r"));
  figure("angle", SignalLabels::Axis(L.x1_name, L.x1_unit), angle,
         L.x1_name +
             " of each set against the clean reference r (dashed); drag to zoom, the "
             "variant's figures follow");
  figure("error", SignalLabels::Axis("tracking error x1 - r", L.x1_unit), err,
         "tracking error x1 - r the metrics use; IAE " + Values(runs, "iae"));
  figure("input", SignalLabels::Axis(L.u_name, L.u_unit), u,
         L.u_name + " applied; u_max " + Values(runs, "u_max") + "; tv_u " + Values(runs, "tv_u"));
  figure("sliding", "sliding variable s", sv, "sliding variable s of each set");
  if (!obs.empty()) {
    obs.push_back(Reference(runs[0], "d", "true d"));
    figure("observer", SignalLabels::Axis("disturbance d, estimate d_hat", L.DUnit()), obs,
           "disturbance observer estimate d_hat of each set with an observer against the true d "
           "(dashed); observer_ise " +
               Values(runs, "observer_ise"));
  }
}

}  // namespace

ReportSection CompareSection(const std::string& dir, int n, Json& tables) {
  const Json c = ReadJsonFile(dir + "/comparison.json");
  if (!c.is_object() || c.value("report", std::string()) != "smctune compare" ||
      !c.contains("sets") || !c.contains("variants") || !c.contains("verdict"))
    throw InputError("report: " + dir + "/comparison.json is not the output of smctune compare");
  ReportSection s;
  s.id = "compare-" + std::to_string(n);
  s.title = "Trajectories on the paper's scenarios";
  s.verdict_md = VerdictMarkdown(c);
  for (const Json& set : Field(Field(c, "verdict"), "sets")) {
    const Json& n = Field(set, "counts");
    s.summary += (s.summary.empty() ? "" : "; ") + Str(set, "label") + " against the paper's " +
                 "gains: better on " + std::to_string(n.value("better", 0)) + ", trades on " +
                 std::to_string(n.value("trades", 0)) + ", worse on " +
                 std::to_string(n.value("worse", 0)) + ", failed on " +
                 std::to_string(n.value("failed", 0)) + " of " +
                 std::to_string(Field(set, "variants").size()) + " scenario(s)";
  }
  int k = 0;
  for (const Json& v : Field(c, "variants")) {
    ++k;
    const std::string id = s.id + "-v" + std::to_string(k);
    std::vector<RunData> runs;
    for (const Json& set : Field(c, "sets")) {
      RunData r;
      r.id = Str(set, "id");
      r.label = Str(set, "label");
      for (const Json& run : Field(v, "runs"))
        if (Str(run, "set") == r.id) r.run = run;
      if (r.run.is_null())
        throw InputError("report: " + dir + "/comparison.json: variant " + Str(v, "variant") +
                         " has no run of set " + r.id);
      r.observer = Field(r.run, "metrics").contains("observer_ise");
      r.table = id + "-" + r.id;
      tables[r.table] = RunTable(dir + "/plots/" + CompareRunFileName(Str(v, "slug"), r.id));
      if (Str(r.run, "outcome") != "ok") r.label += " (" + Str(r.run, "outcome") + ")";
      runs.push_back(r);
    }
    if (!runs.empty()) VariantFigures(v, runs, id, s);
  }
  s.body_md =
      "Every set re-simulated by `smctune compare` on each scenario variant (the paper's "
      "gains first, solid and widest). The data are the figures' files in " +
      MarkdownText(dir) + "/plots: every one of the first " + std::to_string(kPlotDenseHead) +
      " control instants, then per bin of " + std::to_string(kPlotBin) +
      " the instants of every column's extremes.\n";
  return s;
}

}  // namespace smctune
