// The figures that tell runs apart (results/plots.hpp): |e| on a log axis, the transient
// zoomed, and one run minus another.
#include <algorithm>
#include <cmath>

#include "results/plots.hpp"

namespace smctune {

namespace {

std::string Col(const std::string& name) { return std::to_string(PlotColumn(name)); }

PlotCurve RunCurve(const PlotRun& r, std::size_t i, const std::string& y) {
  return PlotCurve{
      r.data_file,  Col("t"),    y,      r.label, r.color.empty() ? PlotColor(i) : r.color,
      PlotWidth(i), PlotDash(i), "lines"};
}

PlotCurve ZeroLine(const std::string& title) {
  return PlotCurve{"", "", "0", title, "#000000", 1.0, 2, "lines"};
}

}  // namespace

PlotFigure AbsErrorFigure(const std::string& name, const std::string& title,
                          const std::vector<PlotRun>& runs) {
  PlotFigure f;
  f.name = name;
  f.title = title;
  PlotPanel p;
  const SignalUnits U = runs.empty() ? SignalUnits() : runs[0].units;
  p.xlabel = PlotAxis("t", PlotQuantity::kTime, U);
  p.ylabel = PlotAxis("|e| = |x_1 - r|", PlotQuantity::kX1, U);
  p.log_y = true;
  // Appended piecewise: `"literal" + std::string` trips GCC 12's false -Wrestrict (PR 105651).
  std::string e = "abs($";
  e += Col("e_r");
  e += ")";
  std::string y = "(";
  y += e;
  y += " > 0 ? ";
  y += e;
  y += " : 1/0)";
  for (std::size_t i = 0; i < runs.size(); ++i) p.curves.push_back(RunCurve(runs[i], i, y));
  f.panels.push_back(p);
  return f;
}

PlotFigure TransientFigure(const std::string& name, const std::string& title,
                           const std::vector<PlotRun>& runs, double t_end) {
  PlotFigure f;
  f.name = name;
  f.title = title;
  PlotPanel top, bottom;
  const SignalUnits U = runs.empty() ? SignalUnits() : runs[0].units;
  top.ylabel = PlotAxis("e = x_1 - r", PlotQuantity::kX1, U);
  bottom.xlabel = PlotAxis("t", PlotQuantity::kTime, U);
  bottom.ylabel = PlotAxis("u", PlotQuantity::kU, U);
  for (PlotPanel* p : {&top, &bottom}) {
    p->x_min = 0.0;
    p->x_max = t_end;
  }
  for (std::size_t i = 0; i < runs.size(); ++i) {
    top.curves.push_back(RunCurve(runs[i], i, Col("e_r")));
    bottom.curves.push_back(RunCurve(runs[i], i, Col("u")));
  }
  f.panels = {top, bottom};
  return f;
}

std::string PlotDifferenceText(const std::vector<Sample>& a, const std::vector<Sample>& b,
                               const SignalUnits& units) {
  const std::size_t n = std::min(a.size(), b.size());
  std::vector<std::vector<double>> cols(3);
  for (std::size_t k = 0; k < n; ++k) {
    cols[0].push_back(a[k].t);
    cols[1].push_back((a[k].x1 - a[k].r) - (b[k].x1 - b[k].r));
    cols[2].push_back(a[k].u - b[k].u);
  }
  std::vector<std::string> header;
  for (const PlotColumnDef& c : kPlotDifferenceTable) header.push_back(PlotColumnHeader(c, units));
  return PlotTableText(header, cols, MinMaxRows(cols));
}

PlotFigure DifferenceFigure(const std::string& name, const std::string& title,
                            const std::vector<PlotRun>& runs) {
  PlotFigure f;
  f.name = name;
  f.title = title;
  PlotPanel top, bottom;
  const SignalUnits U = runs.empty() ? SignalUnits() : runs[0].units;
  top.ylabel = PlotAxis("difference in e = x_1 - r", PlotQuantity::kX1, U);
  bottom.xlabel = PlotAxis("t", PlotQuantity::kTime, U);
  bottom.ylabel = PlotAxis("difference in u", PlotQuantity::kU, U);
  // Colour and dash of the set (index i + 1: index 0 is the reference run's).
  auto curve = [&](std::size_t i, const char* y) {
    return PlotCurve{runs[i].data_file,
                     "1",
                     y,
                     runs[i].label,
                     runs[i].color.empty() ? PlotColor(i + 1) : runs[i].color,
                     PlotWidth(i + 1),
                     PlotDash(i + 1),
                     "lines"};
  };
  for (std::size_t i = 0; i < runs.size(); ++i) {
    top.curves.push_back(curve(i, "2"));
    bottom.curves.push_back(curve(i, "3"));
  }
  top.curves.push_back(ZeroLine("no difference"));
  bottom.curves.push_back(ZeroLine("no difference"));
  f.panels = {top, bottom};
  return f;
}

}  // namespace smctune
