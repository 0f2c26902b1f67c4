#pragma once
// Figures rendered with gnuplot: data files, one script per figure, and the call to gnuplot.
//
// Layout of a plots directory (every path inside a script is relative to it, so the directory
// can be moved and re-rendered with `cd DIR && gnuplot NAME.gp`):
//   RUN.dat    one per simulated run, whitespace separated, a "#" header naming the columns
//              (see kPlotColumns); every one of the first kPlotDenseHead control instants
//              (the initial transient, ~0.1 s), then every kPlotDecimation-th, plus the last
//              (8000 instants -> 2076 rows, ~300 kB per run)
//   NAME.gp    one per figure; writes NAME.png (pngcairo 1000x600) and NAME.svg
//   NAME.png, NAME.svg   rendered by gnuplot when it is on PATH
//
// Decimation by 4 (every 2 ms at Ts = 1 ms) keeps the files small and is below the resolution
// of a 1000-pixel-wide 8 s plot (~8 ms per pixel); the metrics are computed from every instant.

#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "core/simulator.hpp"

namespace smctune {

/// Columns of a plot data file, in order (gnuplot column i+1 is kPlotColumns[i]).
/// t s, x1 rad, x2 rad/s, r rad (clean reference), v rad (sampled noisy reference), xd rad
/// (controller's reference), e1 rad, e2 rad/s, u, s, d, d_hat, r_dot rad/s.
inline const std::vector<std::string> kPlotColumns = {"t",  "x1", "x2", "r", "v",     "xd",   "e1",
                                                      "e2", "u",  "s",  "d", "d_hat", "r_dot"};
/// gnuplot column number of a name in kPlotColumns (1-based); throws std::logic_error if unknown.
int PlotColumn(const std::string& name);
inline constexpr int kPlotDecimation = 4;
/// The first kPlotDenseHead control instants (the fast initial transient) are all kept.
inline constexpr std::size_t kPlotDenseHead = 100;

/// The data file text: a header line "# t x1 ..." then one row per kept sample (%.9g).
std::string PlotDataText(const std::vector<Sample>& samples, int decimate = kPlotDecimation);
/// Indices of the samples PlotDataText keeps (0, 1, ..., kPlotDenseHead - 1, then every
/// decimate-th, and the last one).
std::vector<std::size_t> PlotDataRows(std::size_t n, int decimate = kPlotDecimation);

struct PlotCurve {
  std::string data_file;  ///< relative to the plots directory
  std::string x;          ///< gnuplot using-expression: "1" or "($2-$4)"
  std::string y;
  std::string title;   ///< legend entry (rendered literally, no enhanced-text markup)
  std::string color;   ///< "#rrggbb"
  double width = 1.5;  ///< line width
  int dash = 1;        ///< gnuplot dash type (1 solid, 2 dashed, 3 dotted)
  /// gnuplot style: "lines", or e.g. "points pt 7 ps 1" for a scatter
  std::string with = "lines";
};

struct PlotPanel {
  std::string xlabel, ylabel;  ///< gnuplot enhanced text ("x_1 (rad)")
  std::vector<PlotCurve> curves;
};

struct PlotFigure {
  std::string name;               ///< file stem
  std::string title;              ///< rendered literally
  std::vector<PlotPanel> panels;  ///< stacked vertically (one panel: a plain plot)
};

/// The gnuplot script of a figure: pngcairo size 1000,600 to NAME.png, then svg to NAME.svg.
std::string GnuplotScript(const PlotFigure& f);

/// Colour i of the palette used for runs (cycles).
std::string PlotColor(std::size_t i);

/// One run as figures see it.
struct PlotRun {
  std::string label;      ///< legend entry
  std::string data_file;  ///< relative to the plots directory
  bool has_observer = false;
  std::string color;  ///< empty: PlotColor(index)
};

/// The standard figures of a set of runs on one scenario, named PREFIX_KIND:
///   angle (x1 with the clean reference r), rate (x2 with r_dot), s, u, phase (e1 vs e2), and
///   dhat (d_hat against the true d, and below it d_hat - d; only runs with an observer; the
///   figure is omitted if none has one).
/// which: subset of {"angle","rate","s","u","phase","dhat"} in the order wanted (empty: all).
std::vector<PlotFigure> StandardFigures(const std::string& prefix, const std::string& title,
                                        const std::vector<PlotRun>& runs,
                                        const std::vector<std::string>& which = {});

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
