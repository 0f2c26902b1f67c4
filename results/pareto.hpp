#pragma once
// A Pareto front of gain sets (`smctune pareto`, tuner/pareto.hpp computes it) as plain data,
// and what is written from it: front.json, front.csv, report.md and the plots.
//
// Objectives are metrics of the metric table (objectives/metric_table.hpp), each minimised and
// normalised by the paper's gains like the tuning cost (objectives/cost.hpp with one term of
// weight 1): ratio_k = (1/G) sum_g A_g(m_k) / A_g(m_k of the paper's gains) over the G scenario
// groups (a plain scenario is a group of one), so the paper's gains sit at ratio 1 in every
// objective. Raw values are the aggregates A_g(m_k) in the metric's units, one per group and
// objective; their column name is the metric's ("iae") with one group, "GROUP.iae" with several
// (RawColumnName).
//
// front.json layout:
//   {"objectives": ["iae", ...], "raw_columns": [...], "groups": [...],
//    "paper": {"ratio": {"iae": 1, ...}, "raw": {COLUMN: value}, "free": {PATH: value}},
//    "hypervolume": {"value", "reference": [1.1, ...], "paper": 0.1^K, "points_inside"},
//    "knee": {"index" (null without a knee), "method", "distance", "region"},
//    "dominating_paper": [index, ...],
//    "free_parameters": [{"name", "path", "lo", "hi", "scale", "paper"}],
//    "constraints": ["u_max<=50", ...], "run": {algorithm, budget, seed, population, ...},
//    "scenarios": [scenario JSON], "simulation": {...}, "provenance": {...},
//    "points": [{"index", "evaluation", "dominates_paper", "ratio": {...}, "raw": {...},
//                "constraints": [{"name", "value", "limit", "margin", "g"}],
//                "free": {PATH: value}, "gains": {complete gain set}}]}
// A point's "gains" is a gain set that `smctune simulate --gains` reads; with the point's
// scenario (front.json "scenarios") and simulation settings it reproduces "raw".

#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/controller.hpp"
#include "core/scenario.hpp"
#include "core/simulator.hpp"
#include "results/json_io.hpp"
#include "results/plots.hpp"

namespace smctune {

/// One metric constraint of a point, for one group: value m (the group's aggregate, metric
/// units), limit L, margin L - m (>= 0 where met) and g = m / L - 1 (what the optimiser sees).
struct ParetoConstraintValue {
  std::string name;  ///< "GROUP: u_max<=50"
  double value = 0.0, limit = 0.0, margin = 0.0, g = 0.0;
};

struct ParetoPoint {
  long evaluation = 0;              ///< 0-based index in the run's evaluation order
  ControllerConfig gains;           ///< complete gain set
  std::vector<double> ratio;        ///< per objective (ParetoFront::objectives)
  std::vector<double> raw;          ///< per raw column (ParetoFront::raw_columns)
  std::vector<double> free_values;  ///< free gains in gain units (ParetoFront::free_paths)
  std::vector<double> free_unit;    ///< the same as search coordinates in [0, 1]
  std::vector<ParetoConstraintValue> constraints;
  bool dominates_paper = false;
};

struct ParetoFreeParameter {
  std::string name, path;  ///< "k3", "gains.k3"
  double lo = 0.0, hi = 1.0;
  std::string scale;  ///< "linear" | "log"
  double paper = 0.0;
  double paper_unit = 0.0;  ///< the paper's value as a search coordinate
};

/// What the run was (for the report and front.json "run").
struct ParetoRunInfo {
  std::string algorithm;
  long budget = 0;
  unsigned long long seed = 0;
  int threads = 1;
  long population = 0, generations = 0;
  long evaluations = 0, feasible = 0;
  std::map<std::string, long> failures;  ///< typed failure label -> count
  long infeasible = 0;                   ///< evaluated but a constraint violated
  double seconds = 0.0;
};

struct ParetoFront {
  std::vector<std::string> objectives;   ///< metric names, >= 2
  std::vector<std::string> groups;       ///< scenario group names
  std::vector<std::string> raw_columns;  ///< objective-major within group-major: g * K + k
  std::vector<double> paper_raw;
  std::vector<ParetoFreeParameter> free;
  std::vector<std::string> constraints;  ///< "u_max<=50", ...
  std::vector<ParetoPoint> points;       ///< sorted by the first objective's ratio, then index
  double hypervolume = 0.0;
  double hv_reference = 1.1;     ///< in every objective
  double paper_hypervolume = 0;  ///< (reference - 1)^K: the paper's point alone
  long hv_points = 0;            ///< front points strictly inside the reference box
  std::optional<std::size_t> knee;
  std::string knee_method;  ///< "hyperplane", "ideal-distance", "single", "none"
  std::string knee_region;  ///< "reference box" or "whole front" (tuner/pareto.hpp)
  double knee_distance = 0.0;
  std::vector<std::size_t> dominating;  ///< indices of points that dominate the paper's gains
  ParetoRunInfo run;
  std::vector<Scenario> scenarios;
  SimOptions sim;
};

/// "iae" with one group, "GROUP.iae" with several.
std::string RawColumnName(const std::string& group, const std::string& metric, bool several);

Json ParetoFrontJson(const ParetoFront& f);
/// Columns: index, the raw columns, the free gains by path (%.17g).
std::string ParetoFrontCsv(const ParetoFront& f);
/// report.md: verdict first (points dominating the paper, hypervolume, the knee's ratios), then
/// the knee's gains, the front table, how the front was made and the files.
std::string ParetoReportMarkdown(const ParetoFront& f);

/// Figures (results/plots.hpp) of a front: "front_A_vs_B" for every pair of objectives (the
/// ratios of the front points, the paper's point at (1, 1) and the knee marked), the same as
/// "front_A_vs_B_box" for the points inside the reference box (every ratio < 1.1), and
/// "gains_parallel" (parallel coordinates: every free gain as its search coordinate in [0, 1]
/// along the front, the paper's gains and the knee drawn thick). Data files and figures.
struct ParetoPlots {
  std::vector<std::pair<std::string, std::string>> data_files;
  std::vector<PlotFigure> figures;
};
ParetoPlots ParetoFigures(const ParetoFront& f);

/// The gain set of point `index` with a "tuning.pareto" annotation (where it came from, its
/// ratios and raw values): what `smctune pareto --pick` writes as gains.json.
Json PickedGainSetJson(const Json& front_json, std::size_t index, const std::string& from);

}  // namespace smctune
