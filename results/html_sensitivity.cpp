// The sensitivity section of the report page (results/html_report.hpp): the verdict, the local
// elasticities ranked with their error estimate, and Morris mu* against sigma, per metric.
#include <algorithm>
#include <cmath>

#include "results/html_report.hpp"
#include "results/plots.hpp"
#include "results/sensitivity_report.hpp"

namespace smctune {

namespace {

double Num(const Json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}

std::string Str(const Json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : "";
}

Json Axis(const AxisFit& a) { return {{"lo", a.lo}, {"hi", a.hi}, {"log", a.log}}; }

// The entries of `block` ("local" or "morris") for one output, in the ranking's order, then
// the unranked ones (failed, or without effects) in parameter order.
std::vector<Json> Ranked(const Json& j, const char* block, const std::string& output) {
  std::vector<Json> mine;
  for (const Json& e : Field(Field(j, block), "entries"))
    if (Str(e, "output") == output) mine.push_back(e);
  std::vector<std::string> order;
  for (const Json& r : Field(j, "ranking"))
    if (Str(r, "output") == output && r.contains(block))
      for (const Json& p : r[block]) order.push_back(p.get<std::string>());
  auto rank = [&](const Json& e) {
    const auto it = std::find(order.begin(), order.end(), Str(e, "parameter"));
    return it == order.end() ? order.size() : static_cast<std::size_t>(it - order.begin());
  };
  std::stable_sort(mine.begin(), mine.end(),
                   [&](const Json& a, const Json& b) { return rank(a) < rank(b); });
  return mine;
}

ReportFigure Local(const std::string& id, const Json& j) {
  Json views = Json::array();
  for (const Json& o : Field(j, "outputs")) {
    const std::string out = Str(o, "label");
    Json bars = Json::array();
    std::vector<double> ends = {0.0};
    for (const Json& e : Ranked(j, "local", out)) {
      const double v = Num(e, "value"), err = Num(e, "error");
      const bool ok = Str(e, "outcome") == "ok" && std::isfinite(v);
      if (ok) {
        ends.push_back(v - (std::isfinite(err) ? err : 0.0));
        ends.push_back(v + (std::isfinite(err) ? err : 0.0));
      }
      bars.push_back({{"name", Str(e, "parameter")},
                      {"value", ok ? PlotValue(v) : Json(nullptr)},
                      {"err", std::isfinite(err) ? PlotValue(err) : Json(nullptr)},
                      {"color", v < 0 ? PlotColor(1) : PlotColor(0)},
                      {"missing", ok ? Json(nullptr) : Json(Str(e, "outcome"))}});
    }
    views.push_back({{"label", out + " (" + Sig4(Num(o, "base")) + ")"},
                     {"x_label", "d ln " + out + " / d ln theta"},
                     {"x_axis", Axis(FitAxis(ends, AxisScale::kLinear))},
                     {"bars", bars}});
  }
  return {id,
          "Local sensitivity of each metric (choose it) at the gain set: the elasticity "
          "d ln m / d ln theta per free gain by central differences, ranked by size, with "
          "the error estimate |S(h) - S(h/2)| (h = " +
              Sig4(Num(Field(j, "local"), "step")) + " in ln theta); red bars are negative",
          {{"kind", "bars"}, {"initial", 0}, {"views", views}}};
}

ReportFigure Morris(const std::string& id, const Json& j) {
  const Json& m = Field(j, "morris");
  Json views = Json::array();
  for (const Json& o : Field(j, "outputs")) {
    const std::string out = Str(o, "label");
    Json pts = Json::array(), labels = Json::array(), tips = Json::array();
    std::vector<double> xs = {0.0}, ys = {0.0};
    for (const Json& e : Ranked(j, "morris", out)) {
      if (e.value("effects_log", 0) == 0) continue;
      const double mu = Num(e, "mu_star_log"), sigma = Num(e, "sigma_log");
      xs.push_back(mu);
      ys.push_back(sigma);
      pts.push_back({PlotValue(mu), PlotValue(sigma)});
      labels.push_back(Str(e, "parameter"));
      tips.push_back(Str(e, "parameter") + ": mu* " + Sig4(mu) + ", sigma " + Sig4(sigma) + " (" +
                     std::to_string(e.value("effects_log", 0)) + " effects)");
    }
    views.push_back({{"label", out},
                     {"x_label", "mu* of ln " + out + " (per unit of the tuning range)"},
                     {"y_label", "sigma of ln " + out},
                     {"x_axis", Axis(FitAxis(xs, AxisScale::kLinear))},
                     {"y_axis", Axis(FitAxis(ys, AxisScale::kLinear))},
                     {"series",
                      {{{"name", "free gains"},
                        {"color", PlotColor(0)},
                        {"marker", "dot"},
                        {"size", 4},
                        {"points", pts},
                        {"labels", labels},
                        {"tips", tips}}}}});
  }
  return {id,
          "Morris screening over the tuning bounds (" + std::to_string(m.value("trajectories", 0)) +
              " trajectories, " + std::to_string(m.value("levels", 0)) + " levels, " +
              std::to_string(m.value("failed_points", 0)) + " of " +
              std::to_string(m.value("points", 0)) +
              " points failed): mu* (how much a gain moves the metric) against sigma (how much "
              "that depends on the other gains), per metric (choose it)",
          {{"kind", "scatter"}, {"initial", 0}, {"views", views}}};
}

}  // namespace

ReportSection SensitivitySection(const std::string& dir, int n, Json& /*tables*/) {
  const Json j = ReadJsonFile(dir + "/sensitivity.json");
  if (!j.is_object() || j.value("report", std::string()) != "smctune sensitivity" ||
      !j.contains("outputs") || !j.contains("local") || !j.contains("ranking"))
    throw InputError("report: " + dir +
                     "/sensitivity.json is not the output of smctune "
                     "sensitivity");
  ReportSection s;
  s.id = "sensitivity-" + std::to_string(n);
  s.title = "Sensitivity of " + Str(j, "controller");
  s.verdict_md = MarkdownSection(SensitivityReportMarkdown(j), "Verdict");
  for (const Json& r : Field(j, "ranking")) {
    auto top = [&](const char* block) {
      return r.contains(block) && r[block].is_array() && !r[block].empty()
                 ? r[block][0].get<std::string>()
                 : std::string("n/a");
    };
    s.summary += (s.summary.empty() ? "most influential: " : "; ") + Str(r, "output") + " " +
                 top("local") + " (local), " + top("morris") + " (Morris)";
  }
  s.figures.push_back(Local(s.id + "-local", j));
  if (j.contains("morris") && Field(j, "morris").is_object() &&
      Field(j, "morris").contains("entries"))
    s.figures.push_back(Morris(s.id + "-morris", j));
  return s;
}

}  // namespace smctune
