#include "core/limits.hpp"

#include "core/math.hpp"

namespace smctune {

bool CheckRunSize(double duration, double sample_time, const IntegratorOptions& integ,
                  bool recorded, std::string* error) {
  const double periods = duration / sample_time;
  const std::string what = "scenario.duration = " + FormatValue(duration) +
                           " s with scenario.sample_time = " + FormatValue(sample_time) + " s";
  auto fail = [&](const std::string& rule) {
    if (error) *error = what + rule;
    return false;
  };
  if (!(periods <= kMaxControlSteps))
    return fail(" is " + FormatValue(periods) + " control periods, above the limit of " +
                FormatValue(kMaxControlSteps));
  if (recorded && periods > kMaxTrajectorySamples)
    return fail(" records " + FormatValue(periods) + " samples, above the trajectory limit of " +
                FormatValue(kMaxTrajectorySamples) + " (run without --out, or shorten it)");
  if (integ.kind == IntegratorKind::kRk4 && periods * integ.substeps > kMaxIntegratorSteps)
    return fail(" and integrator.substeps = " + std::to_string(integ.substeps) + " is " +
                FormatValue(periods * integ.substeps) + " RK4 steps, above the limit of " +
                FormatValue(kMaxIntegratorSteps));
  return true;
}

}  // namespace smctune
