// The tune section of the report page (results/html_report.hpp): the verdict from the gain set's
// tuning annotation, convergence, the gains against their bounds and the history in parallel
// coordinates.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "results/compare_history.hpp"
#include "results/compare_report.hpp"
#include "results/html_report.hpp"
#include "results/plots.hpp"

namespace smctune {

namespace {

/// Lines drawn in the parallel coordinates at most (the lowest costs are kept).
constexpr std::size_t kMaxParallelLines = 5000;

double Num(const Json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}

std::string Str(const Json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : "";
}

std::string Verdict(const Json& gains, const Json& t) {
  const double tuned = Num(Field(t, "cost"), "tuned"), paper = Num(Field(t, "cost"), "paper");
  std::string md = "**" + MarkdownText(Str(gains, "controller")) + " tuned: cost " + Sig4(tuned) +
                   " against the paper's " + Sig4(paper);
  if (std::isfinite(tuned) && std::isfinite(paper) && paper != 0.0)
    md += " (" + FormatPercent(100.0 * (tuned - paper) / std::abs(paper)) + ")";
  md += " under its objective " + MarkdownText(Str(t, "objective"));
  if (t.value("found", true) && !t.value("improved_on_start", true))
    md += "; the tuner found nothing better than the start point";
  if (t.value("interrupted", false)) md += "; the study was interrupted";
  md += ".**\n\n" + TunedLineMarkdown(TuningSummaryJson(t)) + "\n";
  if (t.contains("constraint_values") && Field(t, "constraint_values").is_array())
    for (const Json& c : Field(t, "constraint_values")) {
      const double g = Num(c, "g_tuned");
      md += "- " + MarkdownText(Str(c, "constraint")) + ": tuned " + Sig4(Num(c, "value_tuned")) +
            ", limit " + Sig4(Num(c, "limit")) + ", paper " + Sig4(Num(c, "value_paper")) + " (" +
            (g <= 0.0           ? "met"
             : std::isfinite(g) ? "VIOLATED"
                                : "n/a") +
            ")\n";
    }
  const Json& ch = t.contains("checks") ? Field(t, "checks") : Json();
  if (ch.is_object()) {
    md += std::string("- Checks: ") +
          (ch.value("all_passed", false) ? "all passed" : "**not all passed**");
    const Json& r = ch.contains("robustness") ? Field(ch, "robustness") : Json();
    if (r.is_object()) {
      md += "; robustness on " + std::to_string(r.value("samples", 0)) + " samples of " +
            MarkdownText(Str(r, "ensemble")) + ": p90 IAE " + Sig4(Num(r, "tuned_p90_iae")) +
            " (paper " + Sig4(Num(r, "paper_p90_iae")) + "), " +
            (r.value("fragile", false) ? "**fragile**" : "robust");
      if (!Str(r, "reason").empty()) md += " (" + MarkdownText(Str(r, "reason")) + ")";
    }
    md += "\n";
  }
  return md;
}

std::vector<std::string> FreeNames(const Json& t) {
  std::vector<std::string> names;
  for (const Json& f : Field(t, "free_parameters")) names.push_back(Str(f, "name"));
  return names;
}

ReportFigure Convergence(const std::string& id, const TuneHistory& h, const Json& t, Json& tables) {
  const std::vector<double> best = BestSoFar(h);
  Json spec = {{"kind", "series"},
               {"x_label", "evaluation (within its start)"},
               {"y_label", "cost (the paper's gains: the weight sum)"},
               {"group", nullptr}};
  Json lines = Json::array();
  long max_eval = 0, counted = 0;
  std::vector<int> starts;
  for (const HistoryEvaluation& e : h.rows)
    if (std::find(starts.begin(), starts.end(), e.start) == starts.end()) starts.push_back(e.start);
  for (int s : starts) {
    Json x = Json::array(), cost = Json::array(), b = Json::array();
    for (std::size_t i = 0; i < h.rows.size(); ++i) {
      const HistoryEvaluation& e = h.rows[i];
      if (e.start != s) continue;
      x.push_back(e.index + 1);
      max_eval = std::max(max_eval, e.index + 1);
      cost.push_back(e.Counts() ? PlotValue(e.cost) : Json(nullptr));
      b.push_back(PlotValue(best[i]));
      if (e.Counts()) ++counted;
    }
    const std::string table = id + "-start" + std::to_string(s);
    tables[table] = {{"evaluation", x}, {"cost", cost}, {"best", b}};
    const std::string color = PlotColor(static_cast<std::size_t>(s));
    lines.push_back({{"table", table},
                     {"x", "evaluation"},
                     {"y", "best"},
                     {"name", "start " + std::to_string(s) + ": best feasible so far"},
                     {"color", color},
                     {"width", 2.0},
                     {"step", true}});
    lines.push_back({{"table", table},
                     {"x", "evaluation"},
                     {"y", "cost"},
                     {"name", "start " + std::to_string(s) + ": feasible evaluations"},
                     {"color", color},
                     {"points", true}});
  }
  const double paper = Num(Field(t, "cost"), "paper");
  if (std::isfinite(paper)) {
    tables[id + "-paper"] = {{"evaluation", {1, std::max(1L, max_eval)}},
                             {"cost", {PlotValue(paper), PlotValue(paper)}}};
    lines.push_back({{"table", id + "-paper"},
                     {"x", "evaluation"},
                     {"y", "cost"},
                     {"name", "the paper's gains"},
                     {"color", "#000000"},
                     {"dash", true}});
  }
  spec["lines"] = lines;
  const AxisFit y = ConvergenceAxis(h, paper);
  spec["log_y"] = y.log;
  spec["y_axis"] = {{"lo", y.lo}, {"hi", y.hi}, {"log", y.log}};
  const double tuned = Num(Field(t, "cost"), "tuned");
  return {id,
          "Convergence: the best feasible cost so far (steps) and every feasible evaluation "
          "(dots) of each of the " +
              std::to_string(starts.size()) + " start(s), " + std::to_string(counted) + " of " +
              std::to_string(h.rows.size()) + " evaluations feasible; tuned cost " + Sig4(tuned) +
              ", the paper's " + Sig4(paper) + " (dashed)",
          spec};
}

ReportFigure Bounds(const std::string& id, const Json& t) {
  Json rows = Json::array();
  for (const Json& f : Field(t, "free_parameters"))
    rows.push_back({{"name", Str(f, "name")},
                    {"lo", Num(f, "lo")},
                    {"hi", Num(f, "hi")},
                    {"log", Str(f, "scale") == "log"},
                    {"values", {PlotValue(Num(f, "paper")), PlotValue(Num(f, "tuned"))}}});
  Json spec = {{"kind", "bounds"},
               {"marks",
                {{{"name", "paper"}, {"color", "#000000"}, {"marker", "square"}},
                 {{"name", "tuned"}, {"color", PlotColor(1)}, {"marker", "dot"}}}},
               {"rows", rows}};
  return {id,
          "The " + std::to_string(rows.size()) +
              " free gains within their tuning bounds, on the scale they were searched "
              "(log or linear): the paper's value (square) and the tuned one (dot)",
          spec};
}

ReportFigure Parallel(const std::string& id, const TuneHistory& h, const Json& t) {
  Json axes = Json::array();
  std::vector<double> paper, tuned;
  for (const Json& f : Field(t, "free_parameters")) {
    axes.push_back({{"name", Str(f, "name")},
                    {"lo", Num(f, "lo")},
                    {"hi", Num(f, "hi")},
                    {"log", Str(f, "scale") == "log"}});
    paper.push_back(Num(f, "paper"));
    tuned.push_back(Num(f, "tuned"));
  }
  std::vector<std::size_t> ok;
  for (std::size_t i = 0; i < h.rows.size(); ++i)
    if (h.rows[i].Counts()) ok.push_back(i);
  const double paper_cost = Num(Field(t, "cost"), "paper"),
               tuned_cost = Num(Field(t, "cost"), "tuned");
  const AxisFit cf = ConvergenceAxis(h, paper_cost);
  axes.push_back({{"name", "cost"}, {"lo", cf.lo}, {"hi", cf.hi}, {"log", cf.log}});
  std::sort(ok.begin(), ok.end(),
            [&](std::size_t a, std::size_t b) { return h.rows[a].cost < h.rows[b].cost; });
  const std::size_t n = std::min(ok.size(), kMaxParallelLines);
  Json lines = Json::array();
  for (std::size_t r = n; r-- > 0;) {  // worst first, so the best are drawn on top
    const HistoryEvaluation& e = h.rows[ok[r]];
    Json v = Json::array();
    for (double x : e.extra) v.push_back(PlotValue(x));
    v.push_back(PlotValue(e.cost));
    lines.push_back({{"v", v}, {"c", n > 1 ? static_cast<double>(r) / (n - 1) : 0.0}});
  }
  auto values = [](const std::vector<double>& x, double cost) {
    Json v = Json::array();
    for (double a : x) v.push_back(PlotValue(a));
    v.push_back(PlotValue(cost));
    return v;
  };
  Json spec = {{"kind", "parallel"},
               {"axes", axes},
               {"lines_label", "feasible evaluations (blue: lowest cost, orange: highest)"},
               {"lines", lines},
               {"highlights",
                {{{"name", "tuned"},
                  {"v", values(tuned, tuned_cost)},
                  {"color", "#2ca02c"},
                  {"width", 3},
                  {"tip", "tuned gains, cost " + Sig4(tuned_cost)}},
                 {{"name", "paper"},
                  {"v", values(paper, paper_cost)},
                  {"color", "#000000"},
                  {"width", 2.5},
                  {"dash", true},
                  {"tip", "the paper's gains, cost " + Sig4(paper_cost)}}}}};
  std::string cap =
      "Every feasible evaluation in parallel coordinates: one line per evaluation "
      "through its free gains (each axis from its lower to its upper bound) to its "
      "cost, coloured by cost rank";
  if (n < ok.size())
    cap += " (the " + std::to_string(n) + " lowest costs of " + std::to_string(ok.size()) + ")";
  return {id, cap + "; the tuned gains and the paper's highlighted", spec};
}

}  // namespace

ReportSection TuneSection(const std::string& dir, int n, Json& tables) {
  const Json gains = ReadJsonFile(dir + "/gains.json");
  if (!gains.is_object() || !gains.contains("tuning") || !Field(gains, "tuning").is_object())
    throw InputError("report: " + dir +
                     "/gains.json has no \"tuning\" annotation (written by "
                     "smctune tune)");
  const Json& t = Field(gains, "tuning");
  if (!t.contains("free_parameters") || !Field(t, "free_parameters").is_array() ||
      !t.contains("cost") || !Field(t, "cost").is_object())
    throw InputError("report: " + dir +
                     "/gains.json: tuning.free_parameters or tuning.cost is missing");
  const TuneHistory h = ReadTuneHistory(dir + "/history.csv", FreeNames(t));
  ReportSection s;
  s.id = "tune-" + std::to_string(n);
  s.title = "Tuning: " + Str(gains, "controller");
  s.verdict_md = Verdict(gains, t);
  s.summary = s.verdict_md.substr(0, s.verdict_md.find('\n'));
  s.summary.erase(std::remove(s.summary.begin(), s.summary.end(), '*'), s.summary.end());
  if (!h.rows.empty()) s.figures.push_back(Convergence(s.id + "-convergence", h, t, tables));
  if (!Field(t, "free_parameters").empty()) {
    s.figures.push_back(Bounds(s.id + "-bounds", t));
    s.figures.push_back(Parallel(s.id + "-parallel", h, t));
  }
  return s;
}

}  // namespace smctune
