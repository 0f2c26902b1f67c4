#include "results/plots.hpp"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>
#include <stdexcept>

#include "core/math.hpp"
#include "objectives/evaluate.hpp"
#include "results/json_io.hpp"

namespace smctune {

std::string PlotColor(std::size_t i) {
  static const char* palette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                  "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  return palette[i % std::size(palette)];
}

int PlotDash(std::size_t i) {
  static const int dashes[] = {1, 2, 4, 5, 3};
  return dashes[i % std::size(dashes)];
}

double PlotWidth(std::size_t i) { return std::max(1.2, 2.8 - 0.6 * static_cast<double>(i)); }

namespace {

std::string Quote(const std::string& s) { return GnuplotQuote(s); }

std::string Num(double v) { return FormatNumber("%g", v); }

std::string PlotBody(const PlotFigure& f) {
  std::string b;
  const std::size_t n = f.panels.size();
  if (n > 1) {
    // Stacked panels share one legend, drawn under the last panel.
    // Room at the bottom for the legend: two entries per row, ~21 px per row at 600 px.
    const std::size_t rows = (f.panels.back().curves.size() + 1) / 2;
    char margins[96];
    std::snprintf(margins, sizeof margins, " margins 0.09,0.97,%.3f,0.93 spacing 0,0.06",
                  0.13 + 0.036 * static_cast<double>(rows));
    b += "set multiplot layout " + std::to_string(n) + ",1 title " + Quote(f.title) +
         " noenhanced" + margins + "\n";
  } else {
    b += "set title " + Quote(f.title) + " noenhanced\n";
  }
  for (std::size_t k = 0; k < n; ++k) {
    const PlotPanel& p = f.panels[k];
    if (n > 1 && k + 1 < n) {
      b += "unset key\n";
    } else if (n > 1) {
      b += "set key at screen 0.5,0.01 center bottom horizontal maxcols 2 box samplen 3 width 2 "
           "spacing 1.1\n";
    }
    b += "set xlabel " + Quote(p.xlabel) + "\n";
    b += "set ylabel " + Quote(p.ylabel) + "\n";
    if (p.y_axis)
      b += GnuplotAxis("y", *p.y_axis) + "set format y\n";
    else
      b += p.log_y ? "set logscale y\nset format y \"10^{%L}\"\n"
                   : "unset logscale y\nset format y\n";
    if (p.x_axis)
      b += GnuplotAxis("x", *p.x_axis);
    else if (std::isfinite(p.x_min) && std::isfinite(p.x_max))
      b += "unset logscale x\nset xrange [" + Num(p.x_min) + ":" + Num(p.x_max) + "]\n";
    else
      b += "unset logscale x\nset autoscale x\n";
    b += "plot \\\n";
    for (std::size_t i = 0; i < p.curves.size(); ++i) {
      const PlotCurve& c = p.curves[i];
      b += "  " + (c.data_file.empty() ? c.y : Quote(c.data_file) + " using " + c.x + ":" + c.y) +
           " with " + c.style + " lw " + Num(c.width) + " dt " + std::to_string(c.dash) +
           " lc rgb " + Quote(c.color) + " title " + Quote(c.title) + " noenhanced";
      b += i + 1 < p.curves.size() ? ", \\\n" : "\n";
    }
  }
  if (n > 1) b += "unset multiplot\n";
  return b;
}

}  // namespace

std::string GnuplotScript(const PlotFigure& f) {
  return GnuplotScriptFromBody(f.name, PlotBody(f));
}

std::string GnuplotScriptFromBody(const std::string& name, const std::string& body) {
  std::string s =
      "# smctune figure " + name + ": cd to this directory and run gnuplot " + name + ".gp\n";
  s += "reset\n";
  s += "set datafile commentschars \"#\"\n";
  s += "set grid lc rgb \"#d0d0d0\"\n";
  // The legend above the plot: gnuplot 5.4 draws a key placed below onto the x label.
  s += "set key outside top center horizontal box samplen 3 spacing 1.2 width 2\n";
  s += "set border lw 1\n";
  s += "set xtics nomirror\nset ytics nomirror\n";
  s += "set offsets graph 0, graph 0, graph " + Num(kPlotYMargin) + ", graph " + Num(kPlotYMargin) +
       "\n";
  s += "set terminal pngcairo size 1000,600 enhanced font \"sans,11\"\n";
  s += "set output " + Quote(name + ".png") + "\n";
  s += body;
  s += "set terminal svg size 1000,600 dynamic enhanced font \"sans,11\" background \"white\"\n";
  s += "set output " + Quote(name + ".svg") + "\n";
  s += body;
  s += "unset output\n";
  return s;
}

namespace {

PlotCurve Curve(const PlotRun& r, std::size_t i, const std::string& x, const std::string& y,
                const std::string& title) {
  return PlotCurve{
      r.data_file,  x,           y,      title, r.color.empty() ? PlotColor(i) : r.color,
      PlotWidth(i), PlotDash(i), "lines"};
}

std::string Col(const std::string& name) { return std::to_string(PlotColumn(name)); }

const char* kRefColor = "#000000";

}  // namespace

std::vector<PlotFigure> StandardFigures(const std::string& prefix, const std::string& title,
                                        const std::vector<PlotRun>& runs,
                                        const std::vector<std::string>& which) {
  const std::vector<std::string> all = {"angle", "rate", "s", "u", "phase", "dhat"};
  const std::vector<std::string>& kinds = which.empty() ? all : which;
  std::vector<PlotFigure> figs;
  if (runs.empty()) return figs;
  const std::string t = Col("t");
  const SignalUnits& U = runs[0].units;
  const std::string t_axis = PlotAxis("t", PlotQuantity::kTime, U);
  for (const std::string& kind : kinds) {
    PlotFigure f;
    f.name = prefix + "_" + kind;
    PlotPanel p;
    p.xlabel = t_axis;
    if (kind == "angle" || kind == "rate") {
      const bool angle = kind == "angle";
      f.title = title + ": " + (angle ? U.x1_name + " and reference" : U.x2_name);
      p.ylabel =
          angle ? PlotAxis("x_1", PlotQuantity::kX1, U) : PlotAxis("x_2", PlotQuantity::kX2, U);
      for (std::size_t i = 0; i < runs.size(); ++i)
        p.curves.push_back(Curve(runs[i], i, t, Col(angle ? "x1" : "x2"),
                                 (angle ? "x1 " : "x2 ") + runs[i].label));
      PlotCurve ref{runs[0].data_file,
                    t,
                    Col(angle ? "r" : "r_dot"),
                    angle ? "reference r" : "reference rate dr/dt",
                    kRefColor,
                    1.2,
                    2};
      p.curves.push_back(ref);
    } else if (kind == "s") {
      f.title = title + ": sliding variable s";
      p.ylabel = "s";
      for (std::size_t i = 0; i < runs.size(); ++i)
        p.curves.push_back(Curve(runs[i], i, t, Col("s"), runs[i].label));
    } else if (kind == "u") {
      f.title = title + ": control input u";
      p.ylabel = PlotAxis("u", PlotQuantity::kU, U);
      for (std::size_t i = 0; i < runs.size(); ++i)
        p.curves.push_back(Curve(runs[i], i, t, Col("u"), runs[i].label));
    } else if (kind == "phase") {
      f.title = title + ": phase portrait of the tracking errors (e1, e2)";
      p.xlabel = PlotAxis("e_1", PlotQuantity::kX1, U);
      p.ylabel = PlotAxis("e_2", PlotQuantity::kX2, U);
      for (std::size_t i = 0; i < runs.size(); ++i)
        p.curves.push_back(Curve(runs[i], i, Col("e1"), Col("e2"), runs[i].label));
    } else if (kind == "dhat") {
      // Top: the estimates with the true d; bottom: each run's estimation error d_hat - d
      // (the estimates nearly coincide, so the error is what tells them apart).
      f.title = title + ": disturbance observer estimate d_hat against the true d";
      p.xlabel = "";
      p.ylabel = PlotAxis("d, d_{hat}", PlotQuantity::kD, U);
      PlotPanel err;
      err.xlabel = t_axis;
      err.ylabel = PlotAxis("d_{hat} - d", PlotQuantity::kD, U);
      const PlotRun* first = nullptr;
      for (std::size_t i = 0; i < runs.size(); ++i) {
        if (!runs[i].has_observer) continue;
        if (first == nullptr) first = &runs[i];
        p.curves.push_back(Curve(runs[i], i, t, Col("d_hat"), "d_hat " + runs[i].label));
        err.curves.push_back(Curve(runs[i], i, t, Col("d_err"), runs[i].label));
      }
      if (first == nullptr) continue;
      p.curves.push_back(PlotCurve{first->data_file, t, Col("d"), "true d", kRefColor, 1.2, 2});
      err.curves.push_back(PlotCurve{"", "", "0", "true d, zero error", kRefColor, 1.2, 2});
      f.panels.push_back(p);
      f.panels.push_back(err);
      figs.push_back(f);
      continue;
    } else {
      throw std::logic_error("unknown figure kind " + kind);
    }
    f.panels.push_back(p);
    figs.push_back(f);
  }
  return figs;
}

PlotFigure TrackingFigure(const std::string& name, const std::string& title,
                          const std::vector<PlotRun>& runs) {
  PlotFigure f;
  f.name = name;
  f.title = title;
  PlotPanel top, bottom;
  top.xlabel = "";  // shares the time axis of the panel below
  const SignalUnits U = runs.empty() ? SignalUnits() : runs[0].units;
  top.ylabel = PlotAxis("x_1", PlotQuantity::kX1, U);
  bottom.xlabel = PlotAxis("t", PlotQuantity::kTime, U);
  bottom.ylabel = PlotAxis("e_1 = x_1 - r", PlotQuantity::kX1, U);
  const std::string t = Col("t");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    top.curves.push_back(Curve(runs[i], i, t, Col("x1"), runs[i].label));
    bottom.curves.push_back(Curve(runs[i], i, t, Col("e_r"), runs[i].label));
  }
  if (!runs.empty()) {
    top.curves.push_back(
        PlotCurve{runs[0].data_file, t, Col("r"), "clean reference r", kRefColor, 1.2, 2});
    // The shared legend is the bottom panel's: the zero line there stands for r above.
    bottom.curves.push_back(PlotCurve{"", "", "0", "reference r, zero error", kRefColor, 1.2, 2});
  }
  f.panels = {top, bottom};
  return f;
}

bool GnuplotOnPath() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::string p = path;
  std::size_t start = 0;
  while (start <= p.size()) {
    std::size_t end = p.find(':', start);
    if (end == std::string::npos) end = p.size();
    std::string dir = p.substr(start, end - start);
    if (dir.empty()) dir = ".";
    const std::string exe = dir + "/gnuplot";
    struct stat st {};
    if (::stat(exe.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(exe.c_str(), X_OK) == 0)
      return true;
    start = end + 1;
  }
  return false;
}

namespace {

std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) {
    if (ch == '\'')
      q += "'\\''";
    else
      q += ch;
  }
  return q + "'";
}

// Runs gnuplot on one script from inside dir; returns "" on success, else the reason.
std::string RunGnuplot(const std::string& dir, const std::string& script) {
  const std::string cmd = "cd " + ShellQuote(dir) + " && gnuplot " + ShellQuote(script) + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return "cannot start gnuplot";
  std::string output;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) output += buf;
  const int status = ::pclose(p);
  if (status == 0) return "";
  while (!output.empty() && (output.back() == '\n' || output.back() == ' ')) output.pop_back();
  for (char& ch : output)
    if (ch == '\n') ch = ' ';
  std::string why = WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                      : "status " + std::to_string(status);
  return why + (output.empty() ? "" : ": " + output);
}

}  // namespace

PlotOutput WritePlots(const std::string& plots_dir,
                      const std::vector<std::pair<std::string, std::string>>& data_files,
                      const std::vector<PlotFigure>& figures, std::ostream& log) {
  std::vector<std::pair<std::string, std::string>> scripts;
  for (const PlotFigure& f : figures) scripts.emplace_back(f.name, GnuplotScript(f));
  return WritePlotScripts(plots_dir, data_files, scripts, log);
}

PlotOutput WritePlotScripts(const std::string& plots_dir,
                            const std::vector<std::pair<std::string, std::string>>& data_files,
                            const std::vector<std::pair<std::string, std::string>>& scripts,
                            std::ostream& log) {
  PlotOutput out;
  for (const auto& [name, text] : data_files) WriteFileAtomic(plots_dir + "/" + name, text);
  for (const auto& [name, text] : scripts) {
    WriteFileAtomic(plots_dir + "/" + name + ".gp", text);
    out.scripts.push_back(name + ".gp");
  }
  out.gnuplot_found = GnuplotOnPath();
  if (!out.gnuplot_found) {
    log << "gnuplot not found: wrote data and scripts to " << plots_dir
        << "; install gnuplot-nox to render\n";
    return out;
  }
  for (const auto& [name, text] : scripts) {
    const std::string why = RunGnuplot(plots_dir, name + ".gp");
    if (!why.empty()) {
      out.failures.push_back(name + ".gp: gnuplot " + why);
      continue;
    }
    out.pngs.push_back(name + ".png");
    out.svgs.push_back(name + ".svg");
  }
  return out;
}

PlotOutput WritePaperFigures(const std::string& dir, std::ostream& log) {
  const std::string plots = dir + "/plots";
  EnsureOutputDir(plots);
  const SimOptions opt;  // RK4, one step per control period
  std::vector<std::pair<std::string, std::string>> data;
  std::vector<PlotRun> runs41;
  const Scenario s41 = BuiltinScenario("paper-4.1");
  for (PaperController pc : AllPaperControllers()) {
    const ControllerConfig c = PaperPreset(pc);
    const Evaluation ev = Evaluate(c, s41, opt, /*record=*/true);
    const std::string file = "paper-4.1_" + ToString(pc) + ".dat";
    data.emplace_back(file, PlotDataText(ev.trajectory, s41.units));
    std::string label = ToString(pc);
    if (!ev.sim.ok()) label += " (" + ToString(ev.sim.outcome) + ")";
    runs41.push_back({label, file, c.use_observer, "", s41.units});
  }
  std::vector<PlotFigure> figs;
  const std::string t41 = "paper-4.1, Table 2 gains";
  const std::vector<std::pair<std::string, std::string>> f41 = {
      {"fig03", "angle"}, {"fig04", "rate"}, {"fig05", "s"},
      {"fig06", "phase"}, {"fig07", "u"},    {"fig08", "dhat"}};
  for (const auto& [num, kind] : f41) {
    auto f = StandardFigures(num, "Fig. " + std::to_string(std::stoi(num.substr(3))) + ": " + t41,
                             runs41, {kind});
    for (PlotFigure& x : f) figs.push_back(x);
  }
  const Scenario s42 = BuiltinScenario("paper-4.2");
  PlotRun fd, atd;
  for (ReferenceFilter filt : {ReferenceFilter::kFd, ReferenceFilter::kAtd}) {
    ControllerConfig c = PaperPreset(PaperController::kRbfdospnftsm);
    c.reference_filter = filt;
    const Evaluation ev = Evaluate(c, s42, opt, /*record=*/true);
    const bool is_fd = filt == ReferenceFilter::kFd;
    const std::string file =
        std::string("paper-4.2_RBFDOSPNFTSM_") + (is_fd ? "fd" : "atd") + ".dat";
    data.emplace_back(file, PlotDataText(ev.trajectory, s42.units));
    std::string label =
        is_fd ? "RBFDOSPNFTSM without filter (fd)" : "RBFDOSPNFTSM with the differentiator (atd)";
    if (!ev.sim.ok()) label += " (" + ToString(ev.sim.outcome) + ")";
    (is_fd ? fd : atd) = PlotRun{label, file, c.use_observer, PlotColor(is_fd ? 1 : 0), s42.units};
  }
  const std::string t42 = ": paper-4.2 (noisy reference)";
  for (const auto& [num, kind] :
       std::vector<std::pair<std::string, std::string>>{{"fig09", "angle"}, {"fig10", "rate"}}) {
    PlotFigure f = StandardFigures(
        num, "Fig. " + std::to_string(std::stoi(num.substr(3))) + t42 + ", without filter", {fd},
        {kind})[0];
    f.name += "_fd";
    figs.push_back(f);
  }
  for (const auto& [num, kind] :
       std::vector<std::pair<std::string, std::string>>{{"fig11", "angle"},
                                                        {"fig12", "rate"},
                                                        {"fig13", "s"},
                                                        {"fig14", "phase"},
                                                        {"fig15", "u"}}) {
    PlotFigure f = StandardFigures(
        num, "Fig. " + std::to_string(std::stoi(num.substr(3))) + t42 + ", with the differentiator",
        {atd}, {kind})[0];
    f.name += "_atd";
    figs.push_back(f);
  }
  figs.push_back(TrackingFigure("fig09_11_tracking",
                                "paper-4.2: RBFDOSPNFTSM tracking with and without the "
                                "differentiator",
                                {atd, fd}));
  log << "[paper] rendering " << figs.size() << " figures into " << plots << "\n";
  PlotOutput out = WritePlots(plots, data, figs, log);
  for (const std::string& f : out.failures) log << "[paper] " << f << "\n";
  if (out.gnuplot_found)
    log << "[paper] wrote " << out.pngs.size() << " PNG and " << out.svgs.size() << " SVG files to "
        << plots << "\n";
  return out;
}

}  // namespace smctune
