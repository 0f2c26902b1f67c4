// report.md and the figures of a Pareto front (results/pareto.hpp).
#include <cstdio>

#include "core/math.hpp"
#include "results/pareto.hpp"
#include "results/plot_axes.hpp"

namespace smctune {

namespace {

std::string G4(double v) { return FormatNumber("%.4g", v); }
std::string Ratio(double v) { return FormatNumber("%.3f", v) + "x"; }

// A short axis label for a parameter name: "observer.R" -> "obs.R", "differentiator.a0" ->
// "td.a0" (twelve labels share 1000 pixels).
std::string TickLabel(std::string name) {
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"observer.", "obs."}, {"differentiator.", "td."}})
    if (name.rfind(from, 0) == 0) name = to + name.substr(from.size());
  return name;
}

std::string ObjectiveList(const ParetoFront& f) {
  std::string s;
  for (const std::string& o : f.objectives) s += (s.empty() ? "" : ", ") + o;
  return s;
}

std::string RatiosText(const ParetoFront& f, const ParetoPoint& p) {
  std::string s;
  for (std::size_t k = 0; k < f.objectives.size(); ++k)
    s += (k ? ", " : "") + f.objectives[k] + " " + Ratio(p.ratio[k]);
  return s;
}

std::string Verdict(const ParetoFront& f) {
  std::string s = "**Verdict.** ";
  s += std::to_string(f.dominating.size()) + " of " + std::to_string(f.points.size()) +
       " front points dominate the paper's gains in (" + ObjectiveList(f) + ")";
  s += f.dominating.empty() ? ".\n" : " (no worse in any objective, better in one).\n";
  s += "Hypervolume " + G4(f.hypervolume) + " of the normalised front against the reference " +
       G4(f.hv_reference) +
       " in every objective (the paper's gains alone: " + G4(f.paper_hypervolume) + "; " +
       std::to_string(f.hv_points) + " points inside the reference box).\n";
  if (f.knee) {
    const ParetoPoint& k = f.points[*f.knee];
    s += "Knee: point " + std::to_string(*f.knee) + " (" + f.knee_method + " on the " +
         f.knee_region + "), " + RatiosText(f, k) + " the paper's" +
         (k.dominates_paper ? "; it dominates the paper's gains" : "") + ".\n";
  } else {
    s += "No knee: the front is empty (no feasible evaluation).\n";
  }
  return s;
}

void KneeTable(const ParetoFront& f, std::string* md) {
  if (!f.knee) return;
  const ParetoPoint& k = f.points[*f.knee];
  *md += "\n## The knee (point " + std::to_string(*f.knee) + ")\n\n";
  *md += "| quantity | paper | knee | ratio |\n|---|---|---|---|\n";
  for (std::size_t c = 0; c < f.raw_columns.size(); ++c)
    *md += "| " + f.raw_columns[c] + " | " + G4(f.paper_raw[c]) + " | " + G4(k.raw[c]) + " | " +
           Ratio(k.raw[c] / f.paper_raw[c]) + " |\n";
  for (std::size_t i = 0; i < f.free.size(); ++i)
    *md += "| " + f.free[i].path + " | " + G4(f.free[i].paper) + " | " + G4(k.free_values[i]) +
           " | " + Ratio(k.free_values[i] / f.free[i].paper) + " |\n";
  for (const ParetoConstraintValue& c : k.constraints)
    *md += "| " + c.name + " | | " + G4(c.value) + " | margin " + G4(c.margin) + " |\n";
}

void FrontTable(const ParetoFront& f, std::string* md) {
  *md += "\n## The front (normalised by the paper's gains)\n\n| index |";
  for (const std::string& o : f.objectives) *md += " " + o + " |";
  *md += " dominates the paper |\n|---|";
  for (std::size_t k = 0; k < f.objectives.size(); ++k) *md += "---|";
  *md += "---|\n";
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    const ParetoPoint& p = f.points[i];
    *md += "| " + std::to_string(i) + (f.knee && *f.knee == i ? " (knee)" : "") + " |";
    for (double r : p.ratio) *md += " " + FormatNumber("%.4f", r) + " |";
    *md += std::string(p.dominates_paper ? " yes" : "") + " |\n";
  }
}

void HowMade(const ParetoFront& f, std::string* md) {
  const ParetoRunInfo& r = f.run;
  *md += "\n## How the front was made\n\n";
  *md += "- algorithm " + r.algorithm + ", population " + std::to_string(r.population) + ", " +
         std::to_string(r.generations) + " generations, " + std::to_string(r.evaluations) +
         " evaluations (budget " + std::to_string(r.budget) + "), seed " + std::to_string(r.seed) +
         ", " + std::to_string(r.threads) + " thread(s), " + FormatNumber("%.1f", r.seconds) +
         " s\n";
  *md += "- " + std::to_string(r.feasible) + " feasible, " + std::to_string(r.infeasible) +
         " violating a constraint";
  for (const auto& [label, n] : r.failures) *md += ", " + std::to_string(n) + " " + label;
  *md += "\n- scenario groups:";
  for (const std::string& g : f.groups) *md += " " + g;
  *md += "\n- constraints:";
  for (const std::string& c : f.constraints) *md += " " + c;
  if (f.constraints.empty()) *md += " none";
  *md +=
      "\n- the front is the non-dominated set of every feasible evaluation (not only the "
      "final population); the search saw each ratio plus the penalty "
      "1e3 sum max(0, g)^2, and failures as 1e6 in every objective\n";
  *md +=
      "- knee: the point farthest from the hyperplane through the extreme points, towards "
      "the ideal point, among the points inside the reference box (all points if none is); "
      "tuner/pareto.hpp for the degenerate cases\n";
}

}  // namespace

std::string ParetoReportMarkdown(const ParetoFront& f) {
  std::string md = "# Pareto front: " + ObjectiveList(f) + "\n\n" + Verdict(f);
  KneeTable(f, &md);
  FrontTable(f, &md);
  HowMade(f, &md);
  md +=
      "\n## Files\n\n- front.json: every point with its complete gain set (replays with "
      "`smctune simulate --gains`), ratios, raw values, constraints and margins\n"
      "- front.csv: index, raw objective values, free gains by path\n"
      "- plots/: every 2-D projection of the front (paper and knee marked) and the "
      "free gains along the front (parallel coordinates)\n"
      "- `smctune pareto --pick knee|index:I --from DIR --out DIR2` writes one point as "
      "DIR2/gains.json\n";
  return md;
}

namespace {

// One data row: the values after the index, each " %.9g".
std::string RatioRow(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += FormatNumber(" %.9g", x);
  return s + "\n";
}

// front.dat, paper.dat, knee.dat and front_box.dat; returns the points inside the reference box.
std::vector<std::size_t> AddFrontData(const ParetoFront& f, ParetoPlots* out) {
  const std::size_t K = f.objectives.size();
  std::string front = "# index";
  for (const std::string& o : f.objectives) front += " " + o;
  front += "\n";
  for (std::size_t i = 0; i < f.points.size(); ++i)
    front += std::to_string(i) + RatioRow(f.points[i].ratio);
  out->data_files.push_back({"front.dat", front});
  out->data_files.push_back(
      {"paper.dat", "# index ratios\n0" + RatioRow(std::vector<double>(K, 1.0))});
  if (f.knee)
    out->data_files.push_back({"knee.dat", "# index ratios\n" + std::to_string(*f.knee) +
                                               RatioRow(f.points[*f.knee].ratio)});
  // The points inside the reference box (every ratio < reference): the region the hypervolume
  // and the knee use, drawn again on its own scale.
  std::string box = front.substr(0, front.find('\n') + 1);
  std::vector<std::size_t> in_box;
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    bool in = true;
    for (double r : f.points[i].ratio) in = in && r < f.hv_reference;
    if (!in) continue;
    box += std::to_string(i) + RatioRow(f.points[i].ratio);
    in_box.push_back(i);
  }
  out->data_files.push_back({"front_box.dat", box});
  return in_box;
}

// Every 2-D projection of the front, whole and inside the reference box.
void AddProjections(const ParetoFront& f, const std::vector<std::size_t>& in_box,
                    ParetoPlots* out) {
  const std::size_t K = f.objectives.size();
  // Each axis fitted to what the figure draws (the points, the paper's gains at 1 and the
  // knee), logarithmic when the ratios span a decade or more (results/plot_axes.hpp).
  auto fit = [&](std::size_t k, bool zoom) {
    std::vector<double> v = {1.0};
    for (std::size_t i = 0; i < f.points.size(); ++i) v.push_back(f.points[i].ratio[k]);
    if (zoom) {
      v = {1.0};
      for (std::size_t i : in_box) v.push_back(f.points[i].ratio[k]);
    }
    return FitAxis(v);
  };
  for (const bool zoom : {false, true})
    for (std::size_t a = 0; a < K; ++a)
      for (std::size_t b = a + 1; b < K; ++b) {
        const std::string x = std::to_string(a + 2), y = std::to_string(b + 2);
        PlotPanel p;
        p.x_axis = fit(a, zoom);
        p.y_axis = fit(b, zoom);
        p.xlabel = f.objectives[a] + " / paper" + (p.x_axis->log ? ", log scale" : "");
        p.ylabel = f.objectives[b] + " / paper" + (p.y_axis->log ? ", log scale" : "");
        p.curves.push_back({zoom ? "front_box.dat" : "front.dat", x, y,
                            zoom ? "front points inside the reference box" : "front points",
                            PlotColor(0), 1.0, 1, "points pt 7 ps 0.8"});
        p.curves.push_back(
            {"paper.dat", x, y, "paper's gains", "#000000", 2.0, 1, "points pt 5 ps 1.8"});
        if (f.knee)
          p.curves.push_back(
              {"knee.dat", x, y, "knee", PlotColor(1), 2.5, 1, "points pt 6 ps 2.5"});
        const std::string pair = f.objectives[a] + "_vs_" + f.objectives[b];
        out->figures.push_back(
            {"front_" + pair + (zoom ? "_box" : ""),
             "Pareto front: " + f.objectives[a] + " vs " + f.objectives[b] +
                 (zoom ? " inside the reference box (every ratio < " + G4(f.hv_reference) + ")"
                       : " (projection, ratios to the paper's gains)"),
             {p}});
      }
}

// Parallel coordinates: one block per point (blank line between), x = gain number.
void AddParallelCoordinates(const ParetoFront& f, ParetoPlots* out) {
  auto block = [&](const std::vector<double>& unit) {
    std::string s;
    for (std::size_t j = 0; j < f.free.size(); ++j)
      s += std::to_string(j + 1) + FormatNumber(" %.9g ", unit[j]) + TickLabel(f.free[j].name) +
           "\n";
    return s + "\n";
  };
  std::string all = "# gain u path (blocks: front points in index order)\n";
  for (const ParetoPoint& p : f.points) all += block(p.free_unit);
  std::vector<double> paper_unit;
  for (const ParetoFreeParameter& p : f.free) paper_unit.push_back(p.paper_unit);
  out->data_files.push_back({"gains_front.dat", all});
  out->data_files.push_back({"gains_paper.dat", "# gain u path\n" + block(paper_unit)});
  PlotPanel p;
  p.xlabel = "free gain (obs. = observer, td. = differentiator)";
  p.ylabel = "search coordinate u in [0, 1] (log or linear scale of the bounds)";
  p.curves.push_back({"gains_front.dat", "1", "2", "front points", "#9ecae1", 1.0, 1, "lines"});
  if (f.knee) {
    out->data_files.push_back(
        {"gains_knee.dat", "# gain u path\n" + block(f.points[*f.knee].free_unit)});
    p.curves.push_back(
        {"gains_knee.dat", "1", "2", "knee", PlotColor(1), 3.0, 1, "linespoints pt 7"});
  }
  p.curves.push_back({"gains_paper.dat", "1", "2:xtic(3)", "paper's gains", "#000000", 3.0, 2,
                      "linespoints pt 5"});
  out->figures.push_back(
      {"gains_parallel", "Free gains along the front (parallel coordinates)", {p}});
}

}  // namespace

ParetoPlots ParetoFigures(const ParetoFront& f) {
  ParetoPlots out;
  const std::vector<std::size_t> in_box = AddFrontData(f, &out);
  AddProjections(f, in_box, &out);
  AddParallelCoordinates(f, &out);
  return out;
}

}  // namespace smctune
