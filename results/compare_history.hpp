#pragma once
// The convergence of a tune, read from its history.csv (results layer: the study store of the
// tuner is not read here).
//
// history.csv (written by `smctune tune`, tuner/tune_report.hpp) has one row per evaluation,
// ordered by (start, index), with the columns
//   start, stage, index, <free parameters>, cost, feasible, outcome, <metrics per scenario>,
//   accepted_best, artefact, wall_seconds
// cost is empty for a failed evaluation (outcome is then the failure kind), feasible is 0 or 1,
// artefact 1 for a best-so-far that failed the integrator-validity check. Only the named
// columns are read; the others may be anything.
//
// The convergence curve of a start is its best FEASIBLE cost so far against the evaluation
// number (index + 1): the running minimum of cost over the rows with outcome "ok", feasible = 1
// and artefact = 0, undefined before the first such row. Stages run one after another within
// a start, so the curve is split into one piece per (start, stage).
//
// `smctune compare` looks for DIR/history.csv beside each --gains DIR/FILE (HistoryBeside).

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "results/json_io.hpp"
#include "results/plot_axes.hpp"
#include "results/plots.hpp"

namespace smctune {

struct HistoryEvaluation {
  int start = 0;
  int stage = 0;
  long index = 0;
  double cost = 0.0;  ///< NaN for a failed evaluation
  bool ok = false;    ///< outcome "ok"
  bool feasible = false;
  bool artefact = false;
  std::vector<double> extra;  ///< the values of TuneHistory::extra_columns (NaN where empty)
  /// Counts toward the convergence curve.
  bool Counts() const { return ok && feasible && !artefact && !std::isnan(cost); }
};

struct TuneHistory {
  std::string file;                        ///< as found
  std::vector<std::string> extra_columns;  ///< further numeric columns read (e.g. free gains)
  std::vector<HistoryEvaluation> rows;
};

/// Largest history.csv read (a tune of 3000 evaluations on 32 training samples writes 20 MB).
inline constexpr long long kMaxHistoryBytes = 1LL << 30;

/// DIR/history.csv for a gain-set path DIR/NAME when that is a regular file, else "".
std::string HistoryBeside(const std::string& gains_path);
/// Reads a history.csv. Throws InputError naming the file, the line and the column for a
/// missing column, a row of the wrong width or a malformed number, and for a file that is not
/// regular or is larger than kMaxHistoryBytes. `extra`: further columns to read as numbers
/// (empty cells give NaN) into each row's `extra`, in that order.
TuneHistory ReadTuneHistory(const std::string& path, const std::vector<std::string>& extra = {});

/// The best feasible cost so far at each row (NaN until the start's first counting row).
std::vector<double> BestSoFar(const TuneHistory& h);

/// The history as comparison.json shows it (results/compare_report.hpp, "convergence"):
///   {"set", "file", "evaluations", "counted", "best_cost", "best_start", "best_index",
///    "annotation_cost" (tuning.cost.tuned or null), "paper_cost" (tuning.cost.paper or null),
///    "starts": [{"start", "evaluations", "best_cost",
///                "stages": [{"stage", "algorithm" (tuning.provenance.stages[stage] or null),
///                            "first_index", "last_index", "best_cost"}]}],
///    "data_file", "figure"}
Json HistoryJson(const std::string& set_id, const TuneHistory& h, const std::optional<Json>& tuning,
                 const std::string& data_file, const std::string& figure);
/// The convergence data file: start stage evaluation cost best (one row per evaluation; cost and
/// best "nan" where undefined).
std::string ConvergenceDataText(const TuneHistory& h);
/// The cost axis of a convergence figure: FitAxis over the counting costs and the paper's cost
/// (NaN: none), so the static figure and the report page show the same range.
AxisFit ConvergenceAxis(const TuneHistory& h, double paper_cost);
/// Best feasible cost so far vs evaluation, one step curve per (start, stage), the feasible
/// evaluations as points, and the paper's cost when known (paper_cost NaN: none), on the cost
/// axis `y` (ConvergenceAxis).
PlotFigure ConvergenceFigure(const std::string& name, const std::string& title,
                             const std::string& data_file, const Json& history_json,
                             double paper_cost, const AxisFit& y);

}  // namespace smctune
