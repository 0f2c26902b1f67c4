#pragma once
// Size limits of one run, checked before it starts so that a mistyped duration or sample time
// is an error message, not a hang, an overflow or a disk filled with a trajectory.
//
//   control periods  round(T / Ts)              <= kMaxControlSteps    (1e8: over a day at 1 ms)
//   RK4 steps        round(T / Ts) * substeps   <= kMaxIntegratorSteps (1e8: about a minute)
//   stored samples   round(T / Ts)              <= kMaxTrajectorySamples (1e6, when a run's
//                                                  trajectory is recorded: ~200 MB of CSV)
//
// dopri5's own step budget per period (IntegratorOptions::max_steps) bounds its work the same
// way. The ratio T / Ts is checked as a double, before any conversion to an integer.

#include <string>

#include "core/integrator.hpp"

namespace smctune {

inline constexpr double kMaxControlSteps = 1e8;
inline constexpr double kMaxIntegratorSteps = 1e8;
inline constexpr double kMaxTrajectorySamples = 1e6;

/// False (with a message naming duration, sample_time and substeps) if a run of `duration`
/// seconds sampled every `sample_time` with `integ` exceeds the limits above; `recorded` adds
/// the trajectory limit. Expects duration > 0 and sample_time > 0 (validated elsewhere).
bool CheckRunSize(double duration, double sample_time, const IntegratorOptions& integ,
                  bool recorded, std::string* error);

}  // namespace smctune
