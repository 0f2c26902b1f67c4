#pragma once
// Lane-batched simulation: W independent closed-loop runs of ONE controller structure advanced
// together in structure-of-arrays form, one SIMD lane per run (docs/spec.md section
// "Simulation" for the loop itself; core/simulator.hpp for the scalar simulator it reproduces).
//
// What may differ between the runs of one call: every gain of the controller (surface, reaching
// law, k, RBF centres, widths and adaptation gains, observer and differentiator gains), the
// plant and design-model parameters (the built-in pendulum's, or an expression plant's), the
// disturbance, x0, the noise stream
// (eta, seed), the actuator (u_limit, rate limit, delay) and the sensor. What must be equal (the
// structure, LaneStructureError names the first difference): the surface and reaching-law kinds,
// model kind and RBF node count, observer on/off and its model, the reference filter, the
// reference, sample_time, duration, the plant and design-model types, for expression plants
// their compiled f and b up to the constants (core/law_expression.hpp: one program per group,
// its constants per lane), and SimOptions (RK4 only, no Jacobian probe).
//
// Each lane computes exactly the scalar simulator's operations in the same order, with the one
// math library of the law (core/law_math.hpp) and no fused multiply-add at any width, masked
// where the scalar code branches: sign, |x|^p at x = 0, the b_hat floor, saturation, sin/cos
// range reduction, tanh's series. So every lane is bit-identical to Simulate() on every kernel
// (tested: every sample and every SimResult field). A lane that stops early (any Outcome but
// kOk) is masked out from that instant on; its SimResult and sample stream are those of the
// scalar run.
//
// Instruction set: the lane kernel is compiled for SSE2 (x86-64 baseline), AVX2 and AVX-512
// (F, CD, BW, DQ) where the compiler accepts the flags, AVX2 and AVX-512 also as two-register
// kernels (avx2x2, avx512x2: every value in two registers side by side, twice the lanes, so that
// the closed loop's dependency chains overlap; core/batch_kernel_vec.hpp), and the widest one the
// running CPU supports is chosen at run time (LaneIsaName()); on other architectures one portable
// build of the kernel is used.
// Runs are grouped into SIMD groups of LaneWidth() in the order given; results are by index and
// independent of the grouping.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "core/controller.hpp"
#include "core/scenario.hpp"
#include "core/simulator.hpp"

namespace smctune {

struct LaneRun {
  ControllerConfig controller;
  Scenario scenario;
};

/// Empty if run `r` can join a batch whose first run is `first` (same structure, supported
/// options); otherwise one line naming the first field that differs or is not supported.
std::string LaneStructureError(const LaneRun& first, const LaneRun& r, const SimOptions& opt);

/// Lanes of the widest kernel: the length of every LaneSamples array.
inline constexpr int kMaxLaneWidth = 16;

/// One control instant of one group of runs, structure of arrays: lane i (0 <= i < count) is
/// runs[first + i] of the SimulateLanes call, and each array holds kMaxLaneWidth entries, lane i
/// at index i. Entries of lanes that are not live (stopped, or past count) hold anything,
/// NaN included.
struct LaneSamples {
  std::size_t first = 0;       ///< the group's first run, a multiple of width
  int width = 0;               ///< the kernel's lanes, equal in every call of one SimulateLanes
  int count = 0;               ///< runs in this group (<= width)
  const bool* live = nullptr;  ///< lane i has a sample at this instant (its run has not stopped)
  long k = 0;
  double t = 0.0;                               ///< equal across the lanes
  const double *r = nullptr, *r_dot = nullptr;  ///< the clean reference of each lane
  const double *x1 = nullptr, *x2 = nullptr, *x1_meas = nullptr, *x2_meas = nullptr;
  const double *v = nullptr, *xd = nullptr, *xd_dot = nullptr, *xd_ddot = nullptr;
  const double *e1 = nullptr, *e2 = nullptr, *u = nullptr, *u_cmd = nullptr, *s = nullptr;
  const double *d = nullptr, *d_hat = nullptr, *f_hat = nullptr, *b_hat = nullptr;
  const bool *b_floor_active = nullptr, *saturated = nullptr;
  /// Lane i's Sample (the fields above at index i), as Simulate() gives it to a SampleSink.
  Sample At(int i) const;
};

/// Receives every control instant of every group of a SimulateLanes call, groups in order of
/// first (each group's instants in order, before the next group's).
class LaneSampleSink {
 public:
  virtual ~LaneSampleSink() = default;
  virtual void OnSamples(const LaneSamples& s) = 0;
};

/// Simulates every run; result i belongs to runs[i]. sinks (empty, or one per run, entries may be
/// null) receive each run's samples exactly as Simulate() would give them. isa: "" for the
/// widest kernel this CPU runs, or one of LaneIsas(). Throws InputError for an invalid run (the
/// scalar simulator's message, prefixed by "runs[i]: "), a structure that LaneStructureError
/// rejects, a sinks count that is neither 0 nor runs.size(), or an unknown isa; numerical
/// failures are typed outcomes per run.
std::vector<SimResult> SimulateLanes(std::span<const LaneRun> runs, const SimOptions& options,
                                     std::span<SampleSink* const> sinks = {},
                                     const std::string& isa = "");

/// The same with every group's samples in one sink (null: none), lane by lane as the per-run
/// sinks above would receive them (LaneSamples::At).
std::vector<SimResult> SimulateLanes(std::span<const LaneRun> runs, const SimOptions& options,
                                     LaneSampleSink* sink, const std::string& isa = "");

/// Runs per SIMD group of a kernel (2 SSE2, 4 AVX2, 8 AVX2 x2 and AVX-512, 16 AVX-512 x2); "" is
/// the default kernel.
int LaneWidth(const std::string& isa = "");
/// The kernel's name: "avx512x2", "avx512", "avx2x2", "avx2", "sse2" or "portable" ("" is the
/// default kernel).
std::string LaneIsaName(const std::string& isa = "");
/// The law's math functions as a kernel computes them, for the test that every kernel gives the
/// scalar instantiation's bits.
enum class LaneMathFn { kExp, kLog, kTanh, kSin, kCos, kSinAny, kCosAny };
/// fn of every x on kernel isa ("" the default).
std::vector<double> LaneMathValues(LaneMathFn fn, std::span<const double> x,
                                   const std::string& isa = "");
/// The kernels this build holds that the running CPU executes, widest (the default) first.
std::vector<std::string> LaneIsas();
/// The kernel for a group of `runs` runs: the narrowest that holds them, the widest if none does
/// (every kernel gives the same bits; a wider one only wastes lanes).
std::string LaneIsaFor(std::size_t runs);

}  // namespace smctune
