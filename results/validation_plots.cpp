// Figures of `smctune validate` (results/validation_plots.hpp): data files and gnuplot scripts,
// rendered by WritePlotScripts (results/plots.hpp).
#include "results/validation_plots.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>

#include "core/math.hpp"
#include "objectives/aggregate.hpp"
#include "results/plot_axes.hpp"

namespace smctune {
namespace {

constexpr const char* kCdfRule =
    "F(x) = (samples with an ok run and IAE <= x) / (all samples): a set with failures ends "
    "below 1";
constexpr const char* kWhiskerRule =
    "box Q1..Q3 with the median (type-7 quantiles over the ok samples); whiskers to the most "
    "extreme values within 1.5 IQR of the box (Tukey); values beyond drawn as circles";

std::string Num(double v) { return FormatNumber("%.10g", v); }
std::string Q(const std::string& s) { return GnuplotQuote(s); }
/// "NAME (x1's unit t's unit)", or NAME when x1's unit is undeclared.
std::string IaeAxis(const std::string& name, const SignalUnits& u) {
  return SignalUnits::Axis(name, u.x1_unit.empty() ? "" : u.x1_unit + " " + u.t_unit);
}

std::string Legend(const ValidationSet& s) { return s.label == s.id ? s.id : s.label; }

// The legend of the single-panel figures, above the plot (below it, it meets the x label).
constexpr const char* kKeyAbove = "set key outside top center horizontal box\n";

void CdfFigure(const ValidationData& d, ValidationPlots& out) {
  std::string curves;
  std::vector<double> all;
  for (std::size_t s = 0; s < d.sets.size(); ++s) {
    std::vector<double> v = OkMetricValues(SetRuns(d, s), "iae");
    if (v.empty()) continue;
    all.insert(all.end(), v.begin(), v.end());
    std::sort(v.begin(), v.end());
    std::string text = "# iae F\n";
    for (std::size_t i = 0; i < v.size(); ++i)
      text += Num(v[i]) + " " +
              Num(static_cast<double>(i + 1) / static_cast<double>(d.runs.size())) + "\n";
    const std::string file = "cdf_" + d.sets[s].id + ".dat";
    out.data.emplace_back(file, text);
    curves += std::string(curves.empty() ? "" : ", \\\n") + "  " + Q(file) +
              " using 1:2 with steps lw 2 lc rgb " + Q(PlotColor(s)) + " title " +
              Q(Legend(d.sets[s])) + " noenhanced";
  }
  if (curves.empty()) return;
  const std::string title = "IAE over held-out samples " + std::to_string(d.first) + ".." +
                            std::to_string(d.first + d.samples - 1) + ": empirical CDF per set";
  std::string b = "set title " + Q(title) + " noenhanced\n";
  const AxisFit x = FitAxis(all);
  b += GnuplotAxis("x", x) + "set yrange [0:1]\n";
  b += "set xlabel " + Q(IaeAxis("IAE", d.units) + (x.log ? ", log scale" : "")) + " noenhanced\n";
  b += "set ylabel \"fraction of samples with IAE <= x\"\n";
  b += kKeyAbove;
  b += "plot \\\n" + curves + "\n";
  out.scripts.emplace_back("iae_cdf", GnuplotScriptFromBody("iae_cdf", b));
  out.figures.push_back({"iae_cdf", title, "cdf", ""});
}

/// paired_ID.dat of set s; returns the file name, "" when there is no paired sample.
std::string PairedFile(const ValidationData& d, std::size_t s, ValidationPlots& out) {
  const std::vector<std::size_t> pairs = PairedSamples(d, s);
  if (pairs.empty()) return "";
  const std::size_t p = static_cast<std::size_t>(d.sets[s].paper_index);
  std::vector<std::string> paths;
  if (!d.drawn.empty())
    for (const auto& item : d.drawn.front().items()) paths.push_back(item.key());
  std::string text = "# sample iae_paper iae_set iae_ratio";
  for (const std::string& path : paths) text += " " + path;
  text += "\n";
  for (std::size_t k : pairs) {
    const double a = d.runs[k][p].metrics[MetricId::kIae], b = d.runs[k][s].metrics[MetricId::kIae];
    text += std::to_string(d.first + static_cast<long long>(k)) + " " + Num(a) + " " + Num(b) +
            " " + Num(b / a);
    for (const std::string& path : paths) {
      const Json& v = d.drawn[k][path];
      text += ' ';
      text += v.is_number() ? Num(v.get<double>()) : std::string("nan");
    }
    text += "\n";
  }
  const std::string file = "paired_" + d.sets[s].id + ".dat";
  out.data.emplace_back(file, text);
  return file;
}

void PairedFigure(const ValidationData& d, std::size_t s, const std::string& file,
                  ValidationPlots& out) {
  const ValidationSet& vs = d.sets[s];
  const ValidationSet& ps = d.sets[static_cast<std::size_t>(vs.paper_index)];
  const std::vector<std::size_t> pairs = PairedSamples(d, s);
  std::vector<double> both;
  for (std::size_t k : pairs)
    for (std::size_t i : {s, static_cast<std::size_t>(vs.paper_index)})
      both.push_back(d.runs[k][i].metrics[MetricId::kIae]);
  // Log-log whatever the span (IAE > 0 on every paired sample): the distance from y = x is then
  // the ratio, the same on every part of the plot. Both axes share the range.
  const AxisFit a = FitAxis(both, AxisScale::kLog);
  const std::string name = "iae_paired_" + vs.id;
  const std::string title = Legend(vs) + " against " + ps.id + ": IAE per held-out sample (" +
                            std::to_string(pairs.size()) + " of " + std::to_string(d.runs.size()) +
                            " where both succeed)";
  std::string b = "set title " + Q(title) + " noenhanced\n";
  b += GnuplotAxis("x", a) + GnuplotAxis("y", a);
  b += "set size ratio -1\n";
  b += kKeyAbove;
  b += "set xlabel " + Q(IaeAxis("IAE, " + ps.id, d.units)) + " noenhanced\n";
  b += "set ylabel " + Q(IaeAxis("IAE, " + vs.id, d.units)) + " noenhanced\n";
  b += "plot \\\n  " + Q(file) + " using 2:3 with points pt 7 ps 0.5 lc rgb " + Q(PlotColor(s)) +
       " title \"samples\", \\\n  x with lines dt 2 lw 1.2 lc rgb \"#000000\" title " +
       Q("y = x (below it " + vs.id + " is better)") + "\n";
  out.scripts.emplace_back(name, GnuplotScriptFromBody(name, b));
  out.figures.push_back({name, title, "paired", vs.id});
}

void InfluenceFigure(const ValidationData& d, std::size_t s, const std::string& file,
                     ValidationPlots& out) {
  const SetInfluence inf = InfluenceOf(d, s);
  if (!inf.most_influential) return;
  const ParameterInfluence& pi = inf.parameters[*inf.most_influential];
  const bool abs = pi.AbsIsLarger();
  const ValidationSet& vs = d.sets[s];
  const std::string& paper = d.sets[static_cast<std::size_t>(vs.paper_index)].id;
  const std::string name = "influence_" + vs.id;
  const std::string shown = abs ? "abs(" + pi.path + ")" : pi.path;
  const std::string title = Legend(vs) + ": IAE ratio against " + shown + " (Spearman rho " +
                            FormatNumber("%+.3f", abs ? *pi.spearman_abs : *pi.spearman) +
                            ", the largest abs(rho); " + std::to_string(inf.n) + " samples)";
  const std::string column = std::to_string(5 + *inf.most_influential);  // after 4 fixed columns
  std::vector<double> xs, ratios;
  for (std::size_t k : PairedSamples(d, s)) {
    const Json& v = d.drawn[k][pi.path];
    xs.push_back(v.is_number() ? (abs ? std::abs(v.get<double>()) : v.get<double>()) : NAN);
    ratios.push_back(d.runs[k][s].metrics[MetricId::kIae] /
                     d.runs[k][static_cast<std::size_t>(vs.paper_index)].metrics[MetricId::kIae]);
  }
  const AxisFit y = FitAxis(ratios);
  std::string b = "set title " + Q(title) + " noenhanced\n";
  b += GnuplotAxis("x", FitAxis(xs, AxisScale::kLinear)) + GnuplotAxis("y", y);
  b += kKeyAbove;
  b += "set xlabel " + Q(shown + " (drawn value)") + " noenhanced\n";
  b += "set ylabel " + Q("IAE " + vs.id + " / IAE " + paper + (y.log ? ", log scale" : "")) +
       " noenhanced\n";
  b += "plot \\\n  " + Q(file) + " using " + (abs ? "(abs($" + column + "))" : column) +
       ":4 with points pt 7 ps 0.5 lc rgb " + Q(PlotColor(s)) +
       " title \"samples\", \\\n  1 with lines dt 2 lw 1.2 lc rgb \"#000000\" title " +
       Q("ratio 1 (below it " + vs.id + " is better)") + "\n";
  out.scripts.emplace_back(name, GnuplotScriptFromBody(name, b));
  out.figures.push_back({name, title, "influence", vs.id});
}

/// One panel of the box figure (data files box_METRIC.dat and its outliers); "" without data.
std::string BoxPanel(const ValidationData& d, const std::string& metric, ValidationPlots& out) {
  std::string rows = "# x id n min whisker_low q1 median q3 whisker_high max outliers\n";
  std::string outl = "# x value\n";
  std::vector<double> all;
  std::string tics;
  int x = 0;
  bool any_outlier = false;
  for (std::size_t s = 0; s < d.sets.size(); ++s) {
    const std::vector<double> v = OkMetricValues(SetRuns(d, s), metric);
    if (v.empty()) continue;
    const BoxStats b = BoxStatistics(v);
    ++x;
    all.insert(all.end(), v.begin(), v.end());
    rows += std::to_string(x) + " " + d.sets[s].id + " " + std::to_string(b.n) + " " + Num(b.min) +
            " " + Num(b.whisker_low) + " " + Num(b.q1) + " " + Num(b.median) + " " + Num(b.q3) +
            " " + Num(b.whisker_high) + " " + Num(b.max) + " " + std::to_string(b.outliers.size()) +
            "\n";
    for (double o : b.outliers) outl += std::to_string(x) + " " + Num(o) + "\n";
    any_outlier = any_outlier || !b.outliers.empty();
    tics += std::string(tics.empty() ? "" : ", ") + Q(d.sets[s].id) + " " + std::to_string(x);
  }
  if (x == 0) return "";
  const std::string file = "box_" + metric + ".dat", ofile = "box_" + metric + "_outliers.dat";
  out.data.emplace_back(file, rows);
  out.data.emplace_back(ofile, outl);
  std::string b = "set title " + Q(metric) + " noenhanced\n";
  b += GnuplotAxis("y", FitAxis(all));
  b += "set xrange [0.4:" + std::to_string(x) + ".6]\nset xtics (" + tics + ") noenhanced\n";
  b += "set xlabel \"set\"\nset ylabel " + Q(metric + " (per sample)") + " noenhanced\n";
  b += "set boxwidth 0.4\nunset key\n";
  b += "plot " + Q(file) + " using 1:6:5:9:8 with candlesticks whiskerbars 0.5 fs solid 0.25 " +
       "lc rgb " + Q(PlotColor(0)) + ", \\\n  " + Q(file) +
       " using 1:7:7:7:7 with candlesticks lw 2 lc rgb \"#000000\"";
  if (any_outlier)
    b += ", \\\n  " + Q(ofile) + " using 1:2 with points pt 6 ps 0.6 lc rgb " + Q(PlotColor(1));
  return b + "\n";
}

void BoxFigure(const ValidationData& d, ValidationPlots& out) {
  std::string panels;
  for (const std::string& m : kValidationBoxMetrics) panels += BoxPanel(d, m, out);
  if (panels.empty()) return;
  const std::string title =
      "effort and tv_u per set over the successful held-out samples "
      "(box Q1..Q3, median, Tukey whiskers)";
  std::string b = "set multiplot layout 1," + std::to_string(kValidationBoxMetrics.size()) +
                  " title " + Q(title) + " noenhanced\n";
  b += panels + "unset multiplot\n";
  out.scripts.emplace_back("effort_tv_u_box", GnuplotScriptFromBody("effort_tv_u_box", b));
  out.figures.push_back({"effort_tv_u_box", title, "box", ""});
}

}  // namespace

BoxStats BoxStatistics(std::span<const double> values) {
  BoxStats b;
  b.n = static_cast<long>(values.size());
  if (values.empty()) return b;
  std::vector<double> v(values.begin(), values.end());
  std::sort(v.begin(), v.end());
  b.min = v.front();
  b.max = v.back();
  b.q1 = Quantile(v, 0.25);
  b.median = Quantile(v, 0.5);
  b.q3 = Quantile(v, 0.75);
  const double fence_lo = b.q1 - 1.5 * (b.q3 - b.q1), fence_hi = b.q3 + 1.5 * (b.q3 - b.q1);
  b.whisker_low = b.q1;
  b.whisker_high = b.q3;
  for (double x : v) {
    if (x < fence_lo || x > fence_hi) {
      b.outliers.push_back(x);
      continue;
    }
    b.whisker_low = std::min(b.whisker_low, x);
    b.whisker_high = std::max(b.whisker_high, x);
  }
  return b;
}

ValidationPlots MakeValidationPlots(const ValidationData& d) {
  ValidationPlots out;
  CdfFigure(d, out);
  for (std::size_t s = 0; s < d.sets.size(); ++s) {
    if (d.sets[s].paper_index < 0) continue;
    const std::string file = PairedFile(d, s, out);
    if (file.empty()) continue;
    PairedFigure(d, s, file, out);
    InfluenceFigure(d, s, file, out);
  }
  BoxFigure(d, out);
  return out;
}

PlotOutput WriteValidationPlots(const std::string& plots_dir, const ValidationPlots& p,
                                std::ostream& log) {
  return WritePlotScripts(plots_dir, p.data, p.scripts, log);
}

Json ValidationPlotsJson(const ValidationPlots& p, const PlotOutput& out) {
  Json j;
  j["directory"] = "plots";
  Json files = Json::array();
  for (const auto& [name, text] : p.data) files.push_back("plots/" + name);
  j["data_files"] = files;
  Json figs = Json::array();
  for (const ValidationFigure& f : p.figures) {
    const bool ok = std::find(out.pngs.begin(), out.pngs.end(), f.name + ".png") != out.pngs.end();
    figs.push_back({{"name", f.name},
                    {"title", f.title},
                    {"kind", f.kind},
                    {"set", f.set.empty() ? Json(nullptr) : Json(f.set)},
                    {"script", "plots/" + f.name + ".gp"},
                    {"png", ok ? Json("plots/" + f.name + ".png") : Json(nullptr)},
                    {"svg", ok ? Json("plots/" + f.name + ".svg") : Json(nullptr)}});
  }
  j["figures"] = figs;
  j["cdf"] = kCdfRule;
  j["whiskers"] = kWhiskerRule;
  j["png_size"] = {1000, 600};
  j["gnuplot"] = out.gnuplot_found ? "found" : "not found";
  j["rendered"] = out.gnuplot_found && out.failures.empty();
  j["failures"] = out.failures;
  return j;
}

}  // namespace smctune
