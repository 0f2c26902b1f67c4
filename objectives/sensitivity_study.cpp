#include "objectives/sensitivity_study.hpp"

#include "core/math.hpp"
#include "objectives/metric_table.hpp"

namespace smctune {

bool SensitivityOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (objectives.empty()) return fail("objectives is empty: name at least one metric");
  for (std::size_t i = 0; i < objectives.size(); ++i) {
    if (!IsMetricName(objectives[i]))
      return fail("objectives: \"" + objectives[i] + "\" is not one of: " + MetricNameList());
    for (std::size_t j = 0; j < i; ++j)
      if (objectives[j] == objectives[i])
        return fail("objectives: " + objectives[i] + " is given twice");
  }
  if (!(step > 0.0 && step <= 0.5))
    return fail("step = " + FormatValue(step) + " violates 0 < step <= 0.5");
  if (morris && !morris_options.IsValid(error)) return false;
  return true;
}

}  // namespace smctune
