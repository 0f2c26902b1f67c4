// The pareto section of the report page (results/html_report.hpp): the verdict of report.md, the
// front in every pair of objectives and its gains in parallel coordinates.
#include <algorithm>
#include <cmath>

#include "results/html_report.hpp"
#include "results/plots.hpp"

namespace smctune {

namespace {

double Num(const Json& j, const std::string& key) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}

std::string Str(const Json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : "";
}

Json Axis(const AxisFit& a) { return {{"lo", a.lo}, {"hi", a.hi}, {"log", a.log}}; }

// report.md's verdict: the text between its title and its first "## " heading.
std::string ParetoVerdict(const std::string& dir, const Json& f) {
  std::string md;
  try {
    md = ReadReportInput(dir + "/report.md");
  } catch (const InputError&) {
    const Json& hv = Field(f, "hypervolume");
    return std::to_string(Field(f, "dominating_paper").size()) + " of " +
           std::to_string(Field(f, "points").size()) +
           " front points dominate the paper's gains; "
           "hypervolume " +
           Sig4(Num(hv, "value")) + " (the paper's gains alone: " + Sig4(Num(hv, "paper")) +
           "). (" + dir + "/report.md was not found.)\n";
  }
  const std::size_t b = md.find('\n');
  const std::size_t e = md.find("\n## ");
  return b == std::string::npos ? md : md.substr(b + 1, e == std::string::npos ? e : e - b);
}

std::string PointTip(const Json& f, const Json& p) {
  std::string t = "point " + std::to_string(p.value("index", 0)) + ":";
  for (const Json& o : Field(f, "objectives"))
    t +=
        " " + o.get<std::string>() + " " + Sig4(Num(Field(p, "ratio"), o.get<std::string>())) + "x";
  t += " |";
  for (const auto& [path, v] : Field(p, "free").items())
    t += " " + path + " " + (v.is_number() ? Sig4(v.get<double>()) : v.dump());
  return t;
}

ReportFigure FrontScatter(const std::string& id, const Json& f) {
  std::vector<std::string> obj;
  for (const Json& o : Field(f, "objectives")) obj.push_back(o.get<std::string>());
  const Json& pts = Field(f, "points");
  const long knee = Field(f, "knee").is_object() ? Field(f, "knee").value("index", -1L) : -1L;
  Json views = Json::array();
  for (std::size_t a = 0; a < obj.size(); ++a)
    for (std::size_t b = a + 1; b < obj.size(); ++b) {
      std::vector<double> xs = {1.0}, ys = {1.0};  // the paper's gains are at 1
      Json front = Json::array(), dom = Json::array(), tips = Json::array(),
           dom_tips = Json::array(), kp = Json::array();
      for (const Json& p : pts) {
        const double x = Num(Field(p, "ratio"), obj[a]), y = Num(Field(p, "ratio"), obj[b]);
        xs.push_back(x);
        ys.push_back(y);
        const bool d = p.value("dominates_paper", false);
        (d ? dom : front).push_back({PlotValue(x), PlotValue(y)});
        (d ? dom_tips : tips).push_back(PointTip(f, p));
        if (p.value("index", -2L) == knee) kp.push_back({PlotValue(x), PlotValue(y)});
      }
      const AxisFit xa = FitAxis(xs), ya = FitAxis(ys);
      Json series = {{{"name", "front points"},
                      {"color", PlotColor(0)},
                      {"marker", "dot"},
                      {"size", 3},
                      {"points", front},
                      {"tips", tips}},
                     {{"name", "points that dominate the paper's gains"},
                      {"color", "#2ca02c"},
                      {"marker", "diamond"},
                      {"size", 4},
                      {"points", dom},
                      {"tips", dom_tips}},
                     {{"name", "the paper's gains"},
                      {"color", "#000000"},
                      {"marker", "square"},
                      {"size", 5},
                      {"points", {{1.0, 1.0}}}},
                     {{"name", "knee"},
                      {"color", PlotColor(1)},
                      {"marker", "ring"},
                      {"size", 8},
                      {"points", kp}}};
      views.push_back(
          {{"label", obj[a] + " vs " + obj[b]},
           {"x_label", obj[a] + " / paper" + (xa.log ? " (log scale)" : "")},
           {"y_label", obj[b] + " / paper" + (ya.log ? " (log scale)" : "")},
           {"x_axis", Axis(xa)},
           {"y_axis", Axis(ya)},
           {"series", series},
           {"lines", {{{"kind", "h"}, {"value", 1.0}}, {{"kind", "v"}, {"value", 1.0}}}}});
    }
  const Json& hv = Field(f, "hypervolume");
  return {id,
          "The Pareto front in two of its objectives (choose them), as ratios to the paper's "
          "gains: " +
              std::to_string(pts.size()) +
              " points, the paper's gains (square), the "
              "knee (ring); hover a point for its gains. Hypervolume " +
              Sig4(Num(hv, "value")) +
              " of the normalised front (the paper's gains alone: " + Sig4(Num(hv, "paper")) + ")",
          {{"kind", "scatter"}, {"initial", 0}, {"views", views}}};
}

ReportFigure FrontParallel(const std::string& id, const Json& f) {
  Json axes = Json::array();
  std::vector<std::string> paths;
  for (const Json& p : Field(f, "free_parameters")) {
    axes.push_back({{"name", Str(p, "name")},
                    {"lo", Num(p, "lo")},
                    {"hi", Num(p, "hi")},
                    {"log", Str(p, "scale") == "log"}});
    paths.push_back(Str(p, "path"));
  }
  auto values = [&](const Json& free) {
    Json v = Json::array();
    for (const std::string& path : paths) v.push_back(PlotValue(Num(free, path)));
    return v;
  };
  Json lines = Json::array();
  const Json& pts = Field(f, "points");
  for (std::size_t i = 0; i < pts.size(); ++i)
    lines.push_back({{"v", values(Field(pts[i], "free"))},
                     {"c", pts.size() > 1 ? static_cast<double>(i) / (pts.size() - 1) : 0.0}});
  Json highlights = {{{"name", "the paper's gains"},
                      {"v", values(Field(Field(f, "paper"), "free"))},
                      {"color", "#000000"},
                      {"width", 2.5},
                      {"dash", true}}};
  if (Field(f, "knee").is_object()) {
    const long k = Field(f, "knee").value("index", -1L);
    for (const Json& p : pts)
      if (p.value("index", -2L) == k)
        highlights.push_back({{"name", "knee"},
                              {"v", values(Field(p, "free"))},
                              {"color", PlotColor(1)},
                              {"width", 3},
                              {"tip", PointTip(f, p)}});
  }
  const std::string first =
      Field(f, "objectives").empty() ? "" : Field(f, "objectives")[0].get<std::string>();
  return {id,
          "The free gains of every front point in parallel coordinates (each axis from its "
          "lower to its upper bound), coloured from the lowest " +
              first +
              " (blue) to the "
              "highest (red); the paper's gains and the knee highlighted",
          {{"kind", "parallel"},
           {"axes", axes},
           {"lines_label", "front points"},
           {"lines", lines},
           {"highlights", highlights}}};
}

}  // namespace

ReportSection ParetoSection(const std::string& dir, int n, Json& /*tables*/) {
  const Json f = ReadJsonFile(dir + "/front.json");
  if (!f.is_object() || !f.contains("points") || !Field(f, "points").is_array() ||
      !f.contains("objectives") || !f.contains("hypervolume") || !f.contains("free_parameters") ||
      !f.contains("paper"))
    throw InputError("report: " + dir + "/front.json is not the output of smctune pareto");
  ReportSection s;
  s.id = "pareto-" + std::to_string(n);
  s.title = "Pareto front";
  s.verdict_md = ParetoVerdict(dir, f);
  s.summary = std::to_string(f.value("dominating_paper", Json::array()).size()) + " of " +
              std::to_string(Field(f, "points").size()) +
              " front points dominate the paper's gains; " + "hypervolume " +
              Sig4(Num(Field(f, "hypervolume"), "value")) + " (the paper's gains alone " +
              Sig4(Num(Field(f, "hypervolume"), "paper")) + ")";
  s.figures.push_back(FrontScatter(s.id + "-front", f));
  s.figures.push_back(FrontParallel(s.id + "-gains", f));
  return s;
}

}  // namespace smctune
