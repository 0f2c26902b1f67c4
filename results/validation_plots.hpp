#pragma once
// Figures of `smctune validate`, written into DIR/plots/ through results/plots.hpp (data files,
// one gnuplot script per figure, NAME.png 1000x600 and NAME.svg when gnuplot is on PATH; every
// path in a script is relative to the plots directory). Sets are named by their validation id
// (paper, set1, ...) in file names and on axes; titles and legends add the label.
//
// Every axis range is fitted to the data it shows (FitAxis, results/plot_axes.hpp: linear, or
// logarithmic when the values span a decade or more).
//
//   iae_cdf          empirical CDF of IAE of every set. Data cdf_ID.dat, columns
//                    "iae F": one row per successful sample, IAE ascending, F = rank / (all
//                    samples) - the fraction of samples with an ok run and IAE <= x, so a set
//                    with failures ends below 1. A set without a successful sample has no curve.
//   iae_paired_ID    per set with a paper set: IAE of the paper's gains (x) against the set's
//                    (y) on each paired sample (PairedSamples, results/validation.hpp), log-log
//                    on one range for both axes, with the line y = x (below it the set is
//                    better). Data paired_ID.dat, columns "sample iae_paper iae_set iae_ratio"
//                    (ratio = set / paper), then one column per drawn path in ensemble order
//                    ("nan" where not a number).
//   effort_tv_u_box  box plots of effort (left) and tv_u (right), one box per set over its
//                    successful samples (BoxStatistics): the box spans Q1..Q3 with a line at the
//                    median (type-7 quantiles, objectives/aggregate.hpp); whiskers reach the
//                    most extreme values within 1.5 IQR of the box (Tukey's rule); values beyond
//                    are drawn as circles; the y axis fitted to the panel's values. Data
//                    box_METRIC.dat, columns "x id n min whisker_low q1 median q3 whisker_high
//                    max outliers" (one row per set with n > 0, x = 1, 2, ...), and
//                    box_METRIC_outliers.dat "x value".
//   influence_ID     per set with a most influential parameter (InfluenceOf): the IAE ratio
//                    set / paper against that parameter's drawn value (its absolute value when
//                    rho of |x| is the larger), with the line ratio = 1 and rho in the title.
//                    Data: paired_ID.dat.
// A figure without data (no paired sample, no successful run) is omitted.

#include <iosfwd>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "results/json_io.hpp"
#include "results/plots.hpp"
#include "results/validation.hpp"

namespace smctune {

/// Tukey box-plot statistics of values (any order, finite).
struct BoxStats {
  long n = 0;
  double min = 0.0, whisker_low = 0.0, q1 = 0.0, median = 0.0, q3 = 0.0, whisker_high = 0.0,
         max = 0.0;
  std::vector<double> outliers;  ///< values outside [Q1 - 1.5 IQR, Q3 + 1.5 IQR], ascending
};
/// n = 0 leaves every field zero.
BoxStats BoxStatistics(std::span<const double> values);

struct ValidationFigure {
  std::string name;   ///< file stem inside the plots directory
  std::string title;  ///< as the script renders it
  std::string kind;   ///< "cdf", "paired", "box", "influence"
  std::string set;    ///< the set id it shows, "" for a figure of every set
};

struct ValidationPlots {
  std::vector<std::pair<std::string, std::string>> data;     ///< (file name, text)
  std::vector<std::pair<std::string, std::string>> scripts;  ///< (figure name, script)
  std::vector<ValidationFigure> figures;                     ///< same order as scripts
};

/// The metrics of the box plots.
inline const std::vector<std::string> kValidationBoxMetrics = {"effort", "tv_u"};

/// The data files and scripts described above (nothing written).
ValidationPlots MakeValidationPlots(const ValidationData& d);
/// Writes them into plots_dir (which must exist) and renders them (WritePlotScripts).
PlotOutput WriteValidationPlots(const std::string& plots_dir, const ValidationPlots& p,
                                std::ostream& log);
/// validation.json's "plots": {"directory": "plots", "data_files": ["plots/..."],
///   "figures": [{"name", "title", "kind", "set" (null for all sets), "script", "png", "svg"
///   (null when not rendered)}], "cdf", "whiskers" (the rules above, one sentence each),
///   "png_size": [1000, 600], "gnuplot": "found" | "not found", "rendered", "failures"}.
Json ValidationPlotsJson(const ValidationPlots& p, const PlotOutput& out);

}  // namespace smctune
