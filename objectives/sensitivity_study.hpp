#pragma once
// The data of a sensitivity study (issue 12): what was asked, the parameters and outputs, and
// the local and Morris results. Filled by the tuner (tuner/sensitivity.hpp, which simulates
// the points), written by the results layer (results/sensitivity_report.hpp). The math of the
// local sensitivities and of the Morris screening: objectives/sensitivity_math.hpp.

#include <optional>
#include <string>
#include <vector>

#include "core/parameters.hpp"
#include "objectives/sensitivity_math.hpp"

namespace smctune {

struct SensitivityOptions {
  std::vector<std::string> objectives = {"iae", "effort", "tv_u"};  ///< metric names
  double step = kDefaultLocalStep;  ///< h, in ln theta (0 < h <= 0.5)
  bool morris = true;               ///< false: local sensitivities only
  MorrisOptions morris_options;     ///< r = 10, p = 4, seed 1
  /// Message names the field, the value and the rule.
  bool IsValid(std::string* error) const;
};

/// One output: a metric on a scenario group.
struct SensitivityOutput {
  std::string group;
  std::string metric;
  std::string label;  ///< "iae" with one group, "iae@paper-4.2" with several
};

/// A free parameter: its tuning bounds and scale (Morris's range) and its value in the set.
struct SensitivityParameter {
  std::string name;
  double lo = 0.0, hi = 1.0;
  Scale scale = Scale::kLinear;
  double value = 0.0;     ///< the parameter's value in the gain set (gamma itself)
  double searched = 0.0;  ///< theta: the searched value (gamma - q_over_p for gamma)
  bool offset = false;    ///< theta is an offset (gamma - q_over_p)
};

struct SensitivityStudy {
  std::string controller;
  std::vector<SensitivityParameter> parameters;
  std::vector<SensitivityOutput> outputs;
  SensitivityOptions options;
  LocalDesign local_design;
  LocalResult local;
  std::optional<MorrisDesign> morris_design;
  std::optional<MorrisResult> morris;      ///< elementary effects of m
  std::optional<MorrisResult> morris_log;  ///< elementary effects of ln m (points with m <= 0 fail)
  long simulations = 0;                    ///< candidate evaluations (each runs every scenario)
  long scenario_runs = 0;                  ///< simulations x scenarios
};

}  // namespace smctune
