#pragma once
// Figures rendered with gnuplot: data files, one script per figure, and the call to gnuplot.
//
// Layout of a plots directory (every path inside a script is relative to it, so the directory
// can be moved and re-rendered with `cd DIR && gnuplot NAME.gp`):
//   RUN.dat    one per simulated run, whitespace separated, a "#" header naming the columns
//              with their units as NAME[UNIT] (see kPlotColumnTable): every one of the first
//              kPlotDenseHead control instants (the initial transient), then, per bin of
//              kPlotBin instants, the samples holding the minimum and the maximum of every
//              column (in time order), and the last instant (MinMaxRows)
//   NAME.gp    one per figure; writes NAME.png (pngcairo 1000x600) and NAME.svg
//   NAME.png, NAME.svg   rendered by gnuplot when it is on PATH
//
// Decimation never drops an extreme: a column's maximum and minimum over a bin are among the
// kept samples, so the plotted envelope, and in particular the plotted peak of |u|, is the
// simulated one (u_max of the metrics table). The metrics are computed from every instant.
//
// Units of the data columns and axis labels are the scenario's (core/units.hpp: the pendulum's
// rad, rad/s, N, s; an expression plant's as its scenario's "units" declares them, none by
// default). A column's unit is a quantity of kPlotColumnTable resolved against them.
//
// Everything that reaches a gnuplot script from outside (titles, legend entries, file names)
// goes through one quoting function, GnuplotQuote. It emits a single-quoted gnuplot string,
// inside which gnuplot expands nothing (no backquoted command, no macro), doubles ' and turns
// every control character (bytes 0x00-0x1f and 0x7f) into visible text ("\n", "\x01"), so no
// input can end a string or a command line of the script, nor run a command.

#include <cmath>
#include <iosfwd>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/simulator.hpp"
#include "core/units.hpp"
#include "results/plot_axes.hpp"

namespace smctune {

/// What a data column measures, in the scenario's units (none: a unitless column).
enum class PlotQuantity { kTime, kX1, kX2, kU, kD };
/// The unit of a quantity in units.
std::string PlotUnit(PlotQuantity q, const SignalUnits& units);

struct PlotColumnDef {
  const char* name;
  PlotQuantity unit;
  const char* meaning;
};
/// The columns of a run's data file, in order (gnuplot column i+1 is entry i).
inline constexpr PlotColumnDef kPlotColumnTable[] = {
    {"t", PlotQuantity::kTime, "time of the control instant"},
    {"x1", PlotQuantity::kX1, "angle (true state)"},
    {"x2", PlotQuantity::kX2, "rate (true state)"},
    {"r", PlotQuantity::kX1, "clean reference"},
    {"v", PlotQuantity::kX1, "sampled (noisy) reference given to the controller"},
    {"xd", PlotQuantity::kX1, "the controller's reference"},
    {"e1", PlotQuantity::kX1, "measured x1 minus the controller's reference"},
    {"e2", PlotQuantity::kX2, "measured x2 minus the controller's reference rate"},
    {"u", PlotQuantity::kU, "applied input"},
    {"s", PlotQuantity::kX1, "sliding variable"},
    {"d", PlotQuantity::kD, "true disturbance"},
    {"d_hat", PlotQuantity::kD, "observer estimate (0 without observer)"},
    {"r_dot", PlotQuantity::kX2, "clean reference rate"},
    {"e_r", PlotQuantity::kX1, "x1 - r, the tracking error the metrics use"},
    {"d_err", PlotQuantity::kD, "d_hat - d"},
};
/// The column names of kPlotColumnTable, in order.
inline const std::vector<std::string> kPlotColumns = [] {
  std::vector<std::string> v;
  for (const PlotColumnDef& c : kPlotColumnTable) v.emplace_back(c.name);
  return v;
}();
/// gnuplot column number of a name in kPlotColumns (1-based); throws std::logic_error if unknown.
int PlotColumn(const std::string& name);
/// "NAME[UNIT]", the header token of a column in units ("NAME[]" for an undeclared unit).
std::string PlotColumnHeader(const PlotColumnDef& c, const SignalUnits& units);
/// A gnuplot axis label: "SYMBOL (UNIT)", or SYMBOL when the unit is undeclared.
std::string PlotAxis(const std::string& symbol, PlotQuantity q, const SignalUnits& units);
/// Every one of the first kPlotDenseHead control instants is kept (0.25 s at Ts = 1 ms).
inline constexpr std::size_t kPlotDenseHead = 250;
/// Bin of the min/max decimation after the dense head (16 ms at Ts = 1 ms, 2 pixels of an 8 s
/// figure 1000 pixels wide).
inline constexpr std::size_t kPlotBin = 16;

/// Rows to keep of a table given column-major (columns[c][k], every column n long; columns whose
/// name is time are passed too and are monotone, so they add nothing): 0 .. dense_head - 1, then
/// for each bin of `bin` rows the row of the minimum and the row of the maximum of every column
/// (NaN ignored; the first such row on ties), then the last row; sorted, without duplicates.
std::vector<std::size_t> MinMaxRows(const std::vector<std::vector<double>>& columns,
                                    std::size_t dense_head = kPlotDenseHead,
                                    std::size_t bin = kPlotBin);
/// The table text: "# " then the header tokens, then one row per kept index (%.9g, "nan" for
/// NaN, which gnuplot reads as missing).
std::string PlotTableText(const std::vector<std::string>& header,
                          const std::vector<std::vector<double>>& columns,
                          const std::vector<std::size_t>& rows);
/// A table as PlotTableText writes it, read back: (column name without its [UNIT], values) in
/// header order; "nan" reads as NaN. Throws InputError naming `what` and the line for a row of
/// the wrong width or a cell that is not a number.
std::vector<std::pair<std::string, std::vector<double>>> ParsePlotTable(const std::string& text,
                                                                        const std::string& what);
/// The columns of kPlotColumnTable of a run, column-major.
std::vector<std::vector<double>> PlotColumnsOf(const std::vector<Sample>& samples);
/// A run's data file: the header NAME[UNIT] of kPlotColumnTable and the MinMaxRows of the run.
std::string PlotDataText(const std::vector<Sample>& samples, const SignalUnits& units);
/// Indices of the samples PlotDataText keeps.
std::vector<std::size_t> PlotDataRows(const std::vector<Sample>& samples);

/// A gnuplot single-quoted string holding s literally (see the top of this file).
std::string GnuplotQuote(const std::string& s);

struct PlotCurve {
  std::string data_file;  ///< relative to the plots directory
  std::string x;          ///< gnuplot using-expression: "1" or "($2-$4)"
  std::string y;
  std::string title;   ///< legend entry (rendered literally, no enhanced-text markup)
  std::string color;   ///< "#rrggbb"
  double width = 1.5;  ///< line width
  int dash = 1;        ///< gnuplot dash type (1 solid, 2 dashed, 3 dotted, 4 dash-dot)
  /// gnuplot plot style after "with": "lines", "steps", "points", or e.g. "boxxyerror fs solid
  /// 0.7" (bars; y then holds the further using-columns, "1:(lo):(hi):($1-0.4):($1+0.4):ytic(3)").
  std::string style = "lines";
};

struct PlotPanel {
  std::string xlabel, ylabel;  ///< gnuplot enhanced text ("x_1 (rad)")
  std::vector<PlotCurve> curves;
  bool log_y = false;  ///< logarithmic y axis (curves should give positive values or 1/0)
  double x_min = std::numeric_limits<double>::quiet_NaN();  ///< NaN: autoscale
  double x_max = std::numeric_limits<double>::quiet_NaN();
  /// Ranges fitted to the data (results/plot_axes.hpp); when set, they replace log_y and
  /// x_min / x_max for their axis.
  std::optional<AxisFit> x_axis, y_axis;
};

struct PlotFigure {
  std::string name;               ///< file stem
  std::string title;              ///< rendered literally
  std::vector<PlotPanel> panels;  ///< stacked vertically (one panel: a plain plot)
};

/// The gnuplot script of a figure: pngcairo size 1000,600 to NAME.png, then svg to NAME.svg.
/// Every y range gets a margin of kPlotYMargin of its span above and below (set offsets), so a
/// peak such as u_max is never drawn on the frame.
std::string GnuplotScript(const PlotFigure& f);
/// The same script around a body of gnuplot commands written by the caller (for figures a
/// PlotFigure cannot express: log axes, points, box plots): the common settings, then the body
/// once for NAME.png and once for NAME.svg. GnuplotScript(f) is this with f's panels as body.
std::string GnuplotScriptFromBody(const std::string& name, const std::string& body);
inline constexpr double kPlotYMargin = 0.06;

/// Colour i of the palette used for runs (cycles).
std::string PlotColor(std::size_t i);
/// Line style of run i so that coinciding lines stay visible: run 0 (the paper's gains in a
/// comparison) solid and widest, drawn first; each later run narrower, with its own dash type.
int PlotDash(std::size_t i);
double PlotWidth(std::size_t i);

/// One run as figures see it.
struct PlotRun {
  std::string label;      ///< legend entry
  std::string data_file;  ///< relative to the plots directory
  bool has_observer = false;
  std::string color;  ///< empty: PlotColor(index)
  SignalUnits units;  ///< of the run's scenario: the figures' axis labels (runs[0]'s)
};

/// The standard figures of a set of runs on one scenario, named PREFIX_KIND:
///   angle (x1 with the clean reference r), rate (x2 with r_dot), s, u, phase (e1 vs e2), and
///   dhat (d_hat against the true d, and below it d_hat - d; only runs with an observer; the
///   figure is omitted if none has one).
/// which: subset of {"angle","rate","s","u","phase","dhat"} in the order wanted (empty: all).
std::vector<PlotFigure> StandardFigures(const std::string& prefix, const std::string& title,
                                        const std::vector<PlotRun>& runs,
                                        const std::vector<std::string>& which = {});

/// |e| = |x1 - r| of each run on a logarithmic axis (instants where it is exactly 0 are left out).
PlotFigure AbsErrorFigure(const std::string& name, const std::string& title,
                          const std::vector<PlotRun>& runs);
/// The transient, t in [0, t_end]: e = x1 - r (top) and u (bottom) of each run.
PlotFigure TransientFigure(const std::string& name, const std::string& title,
                           const std::vector<PlotRun>& runs, double t_end);
/// Columns of a difference data file (PlotDifferenceText), with their units.
inline constexpr PlotColumnDef kPlotDifferenceTable[] = {
    {"t", PlotQuantity::kTime, "time of the control instant"},
    {"de_r", PlotQuantity::kX1, "(x1 - r) of the run minus (x1 - r) of the reference run"},
    {"du", PlotQuantity::kU, "u of the run minus u of the reference run"},
};
/// The difference data file of run a minus run b over the instants both reached (the same time
/// grid: the same scenario), min/max decimated like PlotDataText.
std::string PlotDifferenceText(const std::vector<Sample>& a, const std::vector<Sample>& b,
                               const SignalUnits& units);
/// The difference figure: de_r (top) and du (bottom) of each difference file, with zero lines.
/// runs[i].data_file names a PlotDifferenceText file.
PlotFigure DifferenceFigure(const std::string& name, const std::string& title,
                            const std::vector<PlotRun>& runs);

/// True if an executable `gnuplot` is on PATH.
bool GnuplotOnPath();

struct PlotOutput {
  bool gnuplot_found = false;
  std::vector<std::string> scripts, pngs, svgs;  ///< file names relative to the plots directory
  std::vector<std::string> failures;             ///< "NAME.gp: gnuplot exit status N: output"
};

/// Writes every data file (name, text) and every figure's script into plots_dir (which must
/// exist and be writable; files go through WriteFileAtomic), then runs gnuplot on each script
/// from inside plots_dir. Without gnuplot on PATH, prints "gnuplot not found: wrote data and
/// scripts to DIR; install gnuplot-nox to render" to log and renders nothing. A script that
/// gnuplot rejects is listed in failures (and its outputs are not listed). Throws InputError
/// if a file cannot be written.
PlotOutput WritePlots(const std::string& plots_dir,
                      const std::vector<std::pair<std::string, std::string>>& data_files,
                      const std::vector<PlotFigure>& figures, std::ostream& log);
/// WritePlots with each figure given as (NAME, script text): writes NAME.gp, renders NAME.png
/// and NAME.svg (the script must write them, e.g. through GnuplotScriptFromBody).
PlotOutput WritePlotScripts(const std::string& plots_dir,
                            const std::vector<std::pair<std::string, std::string>>& data_files,
                            const std::vector<std::pair<std::string, std::string>>& scripts,
                            std::ostream& log);

/// Regenerates the paper's figures 3-15 with its Table 2 gains into DIR/plots/ (DIR is created):
///   paper-4.1, the five controllers on one figure each: fig03_angle, fig04_rate, fig05_s,
///   fig06_phase, fig07_u, fig08_dhat (RBFDOSPNFTSM, the only one with an observer);
///   paper-4.2, RBFDOSPNFTSM without filter (fd): fig09_angle_fd, fig10_rate_fd; with the
///   differentiator (atd): fig11_angle_atd, fig12_rate_atd, fig13_s_atd, fig14_phase_atd,
///   fig15_u_atd; and fig09_11_tracking (x1 under fd and atd against r, with the error).
/// RK4 with one step per control period. Progress and the file list go to log. Returns the
/// rendering result; throws InputError if DIR cannot be written.
PlotOutput WritePaperFigures(const std::string& dir, std::ostream& log);

/// The "tracking with and without the differentiator" figure: x1 of each run against the
/// clean reference r (top) and the tracking error x1 - r (bottom).
PlotFigure TrackingFigure(const std::string& name, const std::string& title,
                          const std::vector<PlotRun>& runs);

}  // namespace smctune
