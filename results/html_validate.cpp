// The validate section of the report page (results/html_report.hpp): the verdict table and the
// held-out figures, computed by the functions validate itself uses (results/validation.hpp) on
// the runs read back from validation.json and samples.csv.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "results/csv.hpp"
#include "results/ensemble.hpp"
#include "results/html_report.hpp"
#include "results/plots.hpp"
#include "results/validation.hpp"
#include "results/validation_plots.hpp"

namespace smctune {

namespace {

std::optional<double> Number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (*end != '\0') return std::nullopt;
  return v;
}

Outcome OutcomeNamed(const std::string& s, const std::string& where) {
  for (int o = 0; o <= static_cast<int>(Outcome::kLeftValidRegion); ++o)
    if (ToString(static_cast<Outcome>(o)) == s) return static_cast<Outcome>(o);
  throw InputError(where + ": unknown outcome \"" + s + "\"");
}

// The runs, sets and drawn values of a validate folder (the statistics' inputs; simulation
// options and gain sets are not needed to draw and are left default).
ValidationData ReadValidation(const std::string& dir, const Json& j) {
  ValidationData d;
  d.first = Field(j, "ensemble").value("first", 0LL);
  d.samples = Field(j, "ensemble").value("samples", 0LL);
  d.ensemble_file = Field(j, "ensemble").value("file", std::string());
  for (const Json& s : Field(j, "sets")) {
    ValidationSet vs;
    vs.id = s.value("id", std::string());
    vs.label = s.value("label", std::string());
    d.sets.push_back(vs);
  }
  for (std::size_t i = 0; i < d.sets.size(); ++i) {
    const Json& p = Field(Field(j, "sets")[i], "paper");
    for (std::size_t k = 0; k < d.sets.size() && p.is_string(); ++k)
      if (d.sets[k].id == p.get<std::string>()) d.sets[i].paper_index = static_cast<int>(k);
  }
  const std::string path = dir + "/samples.csv";
  CsvReader in(ReadReportInput(path), "report: " + path);
  std::vector<std::string> head, f;
  in.Next(&head);
  if (head.size() < 3 || head[0] != "sample" || head[1] != "set" || head[2] != "outcome")
    throw InputError("report: " + path + " line 1: not the header of validate's samples.csv");
  const std::vector<std::string>& metrics = MetricNames();
  const std::size_t S = d.sets.size();
  d.runs.assign(static_cast<std::size_t>(d.samples), std::vector<ValidationRun>(S));
  d.drawn.assign(static_cast<std::size_t>(d.samples), Json::object());
  std::vector<char> seen(static_cast<std::size_t>(d.samples) * S, 0);
  while (in.Next(&f)) {
    const std::string where = "report: " + path + " line " + std::to_string(in.line());
    if (f.size() != head.size()) throw InputError(where + ": not as wide as the header");
    const std::optional<double> sample = Number(f[0]);
    const long long k = sample ? static_cast<long long>(*sample) - d.first : -1;
    std::size_t s = S;
    for (std::size_t i = 0; i < S; ++i)
      if (d.sets[i].label == f[1]) s = i;
    if (k < 0 || k >= d.samples || s == S)
      throw InputError(where + ": sample " + f[0] + " of set \"" + f[1] +
                       "\" is not one validation.json names");
    ValidationRun& r = d.runs[static_cast<std::size_t>(k)][s];
    r.outcome = OutcomeNamed(f[2], where);
    for (std::size_t c = 3; c < head.size(); ++c) {
      const auto m = std::find(metrics.begin(), metrics.end(), head[c]);
      if (m == metrics.end()) {  // a drawn path
        const std::optional<double> v = Number(f[c]);
        d.drawn[static_cast<std::size_t>(k)][head[c]] = v ? Json(*v) : Json(f[c]);
        continue;
      }
      const std::optional<double> v = Number(f[c]);
      if (*m == "observer_ise" && !v) continue;  // no observer, or not ok
      r.metrics.Set(static_cast<MetricId>(m - metrics.begin()), v ? v : std::optional<double>());
    }
    seen[static_cast<std::size_t>(k) * S + s] = 1;
  }
  if (std::find(seen.begin(), seen.end(), 0) != seen.end())
    throw InputError("report: " + path + " lacks some (sample, set) rows of validation.json");
  return d;
}

Json Axis(const AxisFit& a) { return {{"lo", a.lo}, {"hi", a.hi}, {"log", a.log}}; }

ReportFigure Cdf(const std::string& id, const ValidationData& d, const SignalLabels& L,
                 Json& tables) {
  Json lines = Json::array();
  std::vector<double> all;
  for (std::size_t s = 0; s < d.sets.size(); ++s) {
    std::vector<double> v = OkMetricValues(SetRuns(d, s), "iae");
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    Json x = Json::array(), F = Json::array();
    for (std::size_t i = 0; i < v.size(); ++i) {
      x.push_back(PlotValue(v[i]));
      F.push_back(PlotValue(static_cast<double>(i + 1) / static_cast<double>(d.samples)));
    }
    all.insert(all.end(), v.begin(), v.end());
    const std::string table = id + "-" + d.sets[s].id;
    tables[table] = {{"iae", x}, {"F", F}};
    lines.push_back({{"table", table},
                     {"x", "iae"},
                     {"y", "F"},
                     {"name", d.sets[s].label},
                     {"color", PlotColor(s)},
                     {"width", 2.0},
                     {"step", true}});
  }
  Json spec = {{"kind", "series"},
               {"x_label", SignalLabels::Axis("IAE", L.x1_unit + " " + L.t_unit)},
               {"y_label", "fraction of samples with IAE <= x"},
               {"log_x", FitAxis(all).log},
               {"group", nullptr},
               {"lines", lines}};
  return {id,
          "Empirical CDF of IAE over the held-out samples " + std::to_string(d.first) + ".." +
              std::to_string(d.first + d.samples - 1) +
              ": the fraction of samples with an ok run and IAE <= x (a set with failures "
              "ends below 1); further left is better",
          spec};
}

std::string Tip(long long sample, const Json& drawn) {
  std::string t = "sample " + std::to_string(sample);
  for (const auto& [path, v] : drawn.items())
    t += "; " + path + " " + (v.is_number() ? Sig4(v.get<double>()) : v.dump());
  return t;
}

ReportFigure Paired(const std::string& id, const ValidationData& d, std::size_t s,
                    const SignalLabels& L) {
  const std::size_t p = static_cast<std::size_t>(d.sets[s].paper_index);
  const std::vector<std::size_t> pairs = PairedSamples(d, s);
  Json pts = Json::array(), tips = Json::array();
  std::vector<double> both;
  long wins = 0;
  for (std::size_t k : pairs) {
    const double a = d.runs[k][p].metrics[MetricId::kIae], b = d.runs[k][s].metrics[MetricId::kIae];
    pts.push_back({PlotValue(a), PlotValue(b)});
    both.push_back(a);
    both.push_back(b);
    wins += b < a;
    tips.push_back(Tip(d.first + static_cast<long long>(k), d.drawn[k]) + ": IAE " + d.sets[p].id +
                   " " + Sig4(a) + ", " + d.sets[s].id + " " + Sig4(b) + " (ratio " + Sig4(b / a) +
                   ")");
  }
  const AxisFit a = FitAxis(both, AxisScale::kLog);  // log-log: distance from y = x is the ratio
  const std::string unit = L.x1_unit + " " + L.t_unit;
  Json view = {{"label", "IAE"},
               {"x_label", SignalLabels::Axis("IAE, " + d.sets[p].id, unit)},
               {"y_label", SignalLabels::Axis("IAE, " + d.sets[s].id, unit)},
               {"x_axis", Axis(a)},
               {"y_axis", Axis(a)},
               {"series",
                {{{"name", "held-out samples"},
                  {"color", PlotColor(s)},
                  {"marker", "dot"},
                  {"size", 2.5},
                  {"points", pts},
                  {"tips", tips}}}},
               {"lines", {{{"kind", "diagonal"}}}}};
  return {id,
          d.sets[s].label + " against " + d.sets[p].id +
              ": IAE on each held-out sample where "
              "both succeed (" +
              std::to_string(pairs.size()) + " of " + std::to_string(d.samples) +
              "), below the diagonal " + d.sets[s].id + " is better (" + std::to_string(wins) +
              " samples); hover a point for its plant",
          {{"kind", "scatter"}, {"initial", 0}, {"views", {view}}}};
}

ReportFigure Box(const std::string& id, const ValidationData& d, const SignalLabels& L) {
  Json panels = Json::array();
  for (const std::string& m : kValidationBoxMetrics) {
    Json boxes = Json::array();
    std::vector<double> all;
    for (std::size_t s = 0; s < d.sets.size(); ++s) {
      const std::vector<double> v = OkMetricValues(SetRuns(d, s), m);
      if (v.empty()) continue;
      const BoxStats b = BoxStatistics(v);
      all.insert(all.end(), v.begin(), v.end());
      Json out = Json::array();
      for (double o : b.outliers) out.push_back(PlotValue(o));
      boxes.push_back({{"name", d.sets[s].id},
                       {"color", PlotColor(s)},
                       {"n", b.n},
                       {"q1", b.q1},
                       {"median", b.median},
                       {"q3", b.q3},
                       {"whisker_low", b.whisker_low},
                       {"whisker_high", b.whisker_high},
                       {"outliers", out}});
    }
    if (boxes.empty()) continue;
    const std::string unit =
        m == "effort" ? (L.u_unit.empty() ? "" : L.u_unit + "^2 " + L.t_unit) : L.u_unit;
    panels.push_back({{"title", m},
                      {"y_label", SignalLabels::Axis(m + " per sample", unit)},
                      {"y_axis", Axis(FitAxis(all))},
                      {"boxes", boxes}});
  }
  return {id,
          "Effort and tv_u (chattering) per set over its successful held-out samples: box "
          "Q1..Q3 with the median, Tukey whiskers (1.5 IQR), values beyond as circles; axes "
          "fitted to the data",
          {{"kind", "box"}, {"panels", panels}}};
}

ReportFigure Influence(const std::string& id, const ValidationData& d, std::size_t s) {
  const SetInfluence inf = InfluenceOf(d, s);
  const std::size_t p = static_cast<std::size_t>(d.sets[s].paper_index);
  const std::vector<std::size_t> pairs = PairedSamples(d, s);
  std::vector<double> ratios;
  for (std::size_t k : pairs)
    ratios.push_back(d.runs[k][s].metrics[MetricId::kIae] / d.runs[k][p].metrics[MetricId::kIae]);
  const AxisFit y = FitAxis(ratios);
  Json views = Json::array();
  int initial = 0;
  for (std::size_t i = 0; i < inf.parameters.size(); ++i) {
    const ParameterInfluence& pi = inf.parameters[i];
    for (const bool abs : {false, true}) {
      const std::optional<double>& rho = abs ? pi.spearman_abs : pi.spearman;
      if (!rho) continue;
      if (inf.most_influential && *inf.most_influential == i && abs == pi.AbsIsLarger())
        initial = static_cast<int>(views.size());
      Json pts = Json::array(), tips = Json::array();
      std::vector<double> xs;
      for (std::size_t n = 0; n < pairs.size(); ++n) {
        const std::size_t k = pairs[n];
        const Json& v = d.drawn[k].contains(pi.path) ? d.drawn[k][pi.path] : Json();
        const double x = v.is_number() ? (abs ? std::abs(v.get<double>()) : v.get<double>()) : NAN;
        xs.push_back(x);
        pts.push_back({PlotValue(x), PlotValue(ratios[n])});
        // The sample's whole plant is in the paired figure's tips; here its number and values.
        tips.push_back("sample " + std::to_string(d.first + static_cast<long long>(k)) + ": " +
                       pi.path + " " + Sig4(v.is_number() ? v.get<double>() : NAN) + ", ratio " +
                       Sig4(ratios[n]));
      }
      const std::string shown = abs ? "abs(" + pi.path + ")" : pi.path;
      views.push_back({{"label", shown + " (rho " + FormatNumber("%+.3f", *rho) + ")"},
                       {"x_label", shown + " (drawn value)"},
                       {"y_label", "IAE " + d.sets[s].id + " / IAE " + d.sets[p].id},
                       {"x_axis", Axis(FitAxis(xs, AxisScale::kLinear))},
                       {"y_axis", Axis(y)},
                       {"note", "Spearman rho of " + shown +
                                    " and ln(IAE ratio): " + FormatNumber("%+.3f", *rho)},
                       {"series",
                        {{{"name", "paired samples"},
                          {"color", PlotColor(s)},
                          {"marker", "dot"},
                          {"size", 2.5},
                          {"points", pts},
                          {"tips", tips}}}},
                       {"lines", {{{"kind", "h"}, {"value", 1.0}}}}});
    }
  }
  std::string cap = d.sets[s].label + ": IAE ratio " + d.sets[s].id + " / " + d.sets[p].id +
                    " on each paired sample against a drawn parameter (choose it), below 1 " +
                    d.sets[s].id + " is better";
  if (inf.most_influential)
    cap += "; first the most influential, " +
           views[static_cast<std::size_t>(initial)]["label"].get<std::string>();
  return {id, cap, {{"kind", "scatter"}, {"initial", initial}, {"views", views}}};
}

}  // namespace

ReportSection ValidateSection(const std::string& dir, int n, Json& tables) {
  const Json j = ReadJsonFile(dir + "/validation.json");
  if (!j.is_object() || j.value("report", std::string()) != "smctune validate" ||
      !j.contains("sets") || !Field(j, "sets").is_array() || !j.contains("ensemble"))
    throw InputError("report: " + dir + "/validation.json is not the output of smctune validate");
  const ValidationData d = ReadValidation(dir, j);
  // The ensemble's base scenario gives the units; an ensemble file that is gone claims none.
  SignalLabels L = SignalUnits::Undeclared();
  try {
    L = SignalLabelsOf(LoadEnsembleFile(d.ensemble_file).base);
  } catch (const std::exception&) {
  }
  ReportSection s;
  s.id = "validate-" + std::to_string(n);
  s.title = "Held-out validation";
  const std::string md = ValidationReportMarkdown(j);
  s.verdict_md = MarkdownSection(md, "Verdict");
  // Three or more sets: every set against every other (absent otherwise).
  if (const std::string pw = MarkdownSection(md, "Every set against every other"); !pw.empty())
    s.body_md = "**Every set against every other**\n\n" + pw;
  for (const Json& set : Field(j, "sets")) {
    if (!Field(set, "paper").is_string() || !set.contains("win_rate") ||
        !Field(set, "win_rate").contains("iae"))
      continue;
    const Json& w = Field(Field(set, "win_rate"), "iae");
    s.summary += (s.summary.empty() ? "" : "; ") + set.value("label", std::string()) + " " +
                 VerdictText(set) + " against " + Field(set, "paper").get<std::string>() +
                 " on held-out samples, IAE win rate " + WinRateCell(w);
  }
  // A figure without data is left out (no successful run, no paired sample, no rho).
  ReportFigure cdf = Cdf(s.id + "-cdf", d, L, tables);
  if (!cdf.spec["lines"].empty()) s.figures.push_back(cdf);
  for (std::size_t k = 0; k < d.sets.size(); ++k) {
    if (d.sets[k].paper_index < 0 || PairedSamples(d, k).empty()) continue;
    s.figures.push_back(Paired(s.id + "-paired-" + d.sets[k].id, d, k, L));
    s.figures.back().heading =
        d.sets[k].label + " against " + d.sets[static_cast<std::size_t>(d.sets[k].paper_index)].id;
    ReportFigure inf = Influence(s.id + "-influence-" + d.sets[k].id, d, k);
    if (!inf.spec["views"].empty()) s.figures.push_back(inf);
  }
  ReportFigure box = Box(s.id + "-box", d, L);
  if (!box.spec["panels"].empty()) s.figures.push_back(box);
  return s;
}

}  // namespace smctune
