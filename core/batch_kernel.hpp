#pragma once
// Internal interface between the lane-batched simulator's host (core/batch_simulator.cpp,
// compiled for the baseline instruction set) and its SIMD kernel (core/batch_kernel_impl.hpp,
// compiled once per instruction set in core/batch_kernel_<isa>.cpp).
//
// The kernel TUs are built with ISA flags (-mavx2, -mavx512f ...), so anything they define that the
// linker could merge with a baseline copy (inline functions, templates instantiated on plain
// types) would be a hazard: the linker may keep the AVX-512 copy and the baseline path then
// executes AVX-512 instructions. Hence this interface is plain data (arrays of kMaxLanes doubles
// per parameter, enums, pointers) plus one abstract class whose functions are defined in the
// host, and the kernel code lives in a namespace named after its ISA (SMCTUNE_LANE_NS), with
// xsimd types, whose template names carry the architecture.

#include "core/controller.hpp"
#include "core/law_expression.hpp"
#include "core/law_parts.hpp"
#include "core/parameter_table.hpp"

namespace smctune::lanes {

inline constexpr int kMaxLanes = 16;
using LaneArray = double[kMaxLanes];

/// An expression plant's f and b for the kernel (core/law_expression.hpp): the program's
/// instructions, equal for the group, and constant slot j of lane i at consts[j * kMaxLanes + i].
/// code null: the built-in pendulum (GroupSetup's pendulum parameters).
struct ExprSetup {
  const law::ExprInstr* code = nullptr;
  int size = 0;   ///< instructions
  int depth = 0;  ///< stack entries
  int slots = 0;  ///< constants per lane
  const double* consts = nullptr;
  bool sincos_x2 = false;  ///< reads sin/cos of x2
};

/// Everything the kernel needs about one group of runs; per-lane values at index lane (entries
/// past the group's live lanes repeat lane 0's values and are masked out).
struct GroupSetup {
  int lanes = 0;             ///< lanes of the kernel (its batch size)
  law::Structure structure;  ///< equal across lanes
  bool any_sensed = false;
  /// RK4 with one substep: the disturbance's time part comes from one sin/cos per period and a
  /// rotation (sim::DisturbanceClock), computed in the kernel; otherwise Host::TimeParts.
  bool clock_in_kernel = false;
  long steps = 0;
  double ts = 0.0;
  double max_input = 0.0, fall_angle = 0.0, max_rate = 0.0;  ///< SimOptions' limits
  int substeps = 1;
  // Per lane.
  bool sensed[kMaxLanes] = {};
  LaneArray x0_1{}, x0_2{};
  LaneArray g{}, mp{}, l{}, inv_m{};      // true pendulum
  LaneArray dg{}, dmp{}, dl{}, dinv_m{};  // design pendulum
  ExprSetup plant_expr, design_expr;      ///< expression plants instead of the pendulums
  ExprSetup dist_expr;  ///< the disturbance's expression part (code: null if none)
  LaneArray dist_gain{}, dist_offset{};
  LaneArray amp{}, omega{}, rot_c{}, rot_s{};  ///< disturbance time part and its rotation
  LaneArray u_limit{};
  LaneArray gains[kNumGains]{};  ///< every gain of the parameter table, by row
  const double* cx1 = nullptr;   ///< RBF centre j, lane i at [j * kMaxLanes + i]
  const double* cx2 = nullptr;
  const double* rbf_width = nullptr;
};

/// What the host gives at control instant k.
struct InstantIn {
  LaneArray v, x1m, x2m;    ///< sampled reference and measured state
  LaneArray r_dot, r_ddot;  ///< clean reference derivatives (filter kNone)
};

/// What the kernel computed at instant k (true state, controller's values). Both structs are
/// trivial (no member initialisers), so no constructor is emitted in a kernel TU.
struct InstantOut {
  LaneArray x1, x2, sin_x1;  ///< sin_x1: SinCosSmall's sine of the true x1
  LaneArray xd, xd_dot, xd_ddot, e1, e2;
  LaneArray u, s, g, d_hat, f_hat, b_hat;
  LaneArray d_time;  ///< the disturbance's time part at t_k (clock_in_kernel only)
  bool floor[kMaxLanes], saturated[kMaxLanes];
  /// floor, saturated, u not finite or |u| > max_input: the host checks this lane's instant.
  bool check[kMaxLanes];
};

/// Per-lane scalar parts (reference, noise, sensor, actuator, disturbance clock, checks,
/// samples), implemented by the host. alive[i] false: lane i stopped (or is padding).
class Host {
 public:
  virtual ~Host();
  /// Begins period [t, t_next) and fills in (x1, x2: the true state at t).
  virtual void Instant(long k, double t, double t_next, const double* x1, const double* x2,
                       InstantIn* in) = 0;
  /// Applies the actuator (u_plant), streams samples, checks the instant; clears alive[i] for a
  /// lane that stops here.
  virtual void AfterControl(long k, double t, const InstantOut& out, double* u_plant,
                            bool* alive) = 0;
  /// The disturbance's time part of every lane at stage time t (unless clock_in_kernel).
  virtual void TimeParts(double t, double* out) = 0;
  /// After the period: nonfinite[i], some entry of lane i's state is not finite; any_check, some
  /// lane is non-finite, |x1| >= fall_angle or |x2| > max_rate (only then the host looks at
  /// the lanes). Clears alive[i] for a lane that stops here.
  virtual void AfterAdvance(long k, double t, double t_next, const double* x1, const double* x2,
                            const bool* nonfinite, bool any_check, bool* alive) = 0;
};

}  // namespace smctune::lanes

// One kernel per instruction set: RunGroup simulates one group; MathValues computes the law's
// math function fn (smctune::LaneMathFn) of n values, n a multiple of kMaxLanes (for its test).
#define SMCTUNE_LANE_KERNEL(ns)                                    \
  namespace smctune::lanes::ns {                                   \
  void RunGroup(const GroupSetup& setup, Host& host, bool* alive); \
  void MathValues(int fn, const double* x, double* out, long n);   \
  }
SMCTUNE_LANE_KERNEL(sse2)
SMCTUNE_LANE_KERNEL(avx2)
SMCTUNE_LANE_KERNEL(avx512)
SMCTUNE_LANE_KERNEL(avx2x2)
SMCTUNE_LANE_KERNEL(avx512x2)
SMCTUNE_LANE_KERNEL(portable)
#undef SMCTUNE_LANE_KERNEL
