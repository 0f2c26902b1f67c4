#pragma once
// The metric table: every metric of a run is defined ONCE, as a per-sample contribution c_k of
// the control instant t_k = k Ts and a fold of those contributions over the instants of the
// scenario's metric window (t_k >= t0; docs/spec.md section 11):
//
//   kSum      m = sum_k c_k                      c_k >= 0 (rectangle sums)
//   kMax      m = max_k c_k                      c_k >= 0; 0 for an empty window
//   kArrival  m = first t_k after which c_j <= band for every later instant j (c_k = |e1|);
//             none if the last instant is outside the band
//   kLast     m = c_K at the window's last instant K; 0 for an empty window
//   kRise     m = t90 - t10, the first instants with c_k >= 0.9 and c_k >= 0.1 (c_k = the
//             fraction of the move covered); none if c never reaches 0.9
//   kRms      m = sqrt(sum_k c_k / n) over the n window instants; 0 for an empty window
//
// Both consumers derive from this one table:
//   (a) the streaming accumulator (objectives/metrics.hpp, MetricAccumulator) folds c_k;
//   (b) the least-squares residuals (objectives/metric_residuals.hpp) of a cost term
//       a m with a = w / (S P) (objectives/cost.hpp: weight w, paper value P, S scenarios):
//         kSum:            one residual per window instant, r_k = sqrt(a c_k), so
//                          sum_k r_k^2 = a m;
//         every other fold: m is not a sum of squares of anything smooth: one residual
//                          r = sqrt(a m) (m >= 0), so r^2 = a m as well.
//
// Per-sample quantities (MetricStep): e1 = x1 - r (clean reference), e_given = x1 - x_d (the
// signal the controller used), u the applied input, du = u_k - u_{k-1} (0 at the window's first
// instant), d_err = d_hat - d (observer estimation error; 0 without observer).
//
// The step-response quantities measure the move from x1 at the window's first instant, x1_0, to
// the target r_T, the clean reference at the window's last instant (MetricTarget): with
// dir = sign(r_T - x1_0), rise = dir (x1 - x1_0) / |r_T - x1_0| (1 when x1_0 = r_T: nothing to
// move) and past = max(0, dir (x1 - r_T)), the excursion beyond the target (0 when x1_0 = r_T);
// MetricMove holds the move's constants.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>

#include "core/simulator.hpp"

namespace smctune {

enum class MetricFold { kSum, kMax, kArrival, kLast, kRise, kRms };

/// True for a metric that may never happen in a run (arrival, rise): its value is optional.
constexpr bool MayNeverHappen(MetricFold f) {
  return f == MetricFold::kArrival || f == MetricFold::kRise;
}

/// Index of a metric in kMetricTable (and the order reports use).
enum class MetricId : int {
  kIse,
  kIae,
  kItae,
  kIseGiven,
  kIaeGiven,
  kEffort,
  kUMax,
  kTvU,
  kArrivalTime,
  kObserverIse,
  kOvershoot,
  kRiseTime,
  kSteadyStateError,
  kURms,
};
inline constexpr std::size_t kNumMetrics = 14;

/// What every contribution is a function of, at one window instant.
struct MetricStep {
  double t = 0.0;        ///< t_k, s
  double ts = 0.0;       ///< control period Ts, s
  double e = 0.0;        ///< e1 = x1 - r, rad
  double e_given = 0.0;  ///< x1 - x_d, rad
  double u = 0.0;        ///< input
  double du = 0.0;       ///< u_k - u_{k-1}, 0 at the window's first instant
  double d_err = 0.0;    ///< d_hat - d
  double rise = 0.0;     ///< fraction of the move from x1_0 to the target covered
  double past = 0.0;     ///< excursion beyond the target in the move's direction, >= 0
};

struct MetricDef {
  MetricId id;
  const char* name;
  const char* unit;
  const char* meaning;  ///< one line
  MetricFold fold;
  const char* contribution_text;  ///< c_k, as text ("e1^2 Ts")
  double (*contribution)(const MetricStep&);
  bool needs_observer;  ///< exists only for controllers with an observer
};

namespace metric_contribution {
inline double Ise(const MetricStep& x) { return x.e * x.e * x.ts; }
inline double Iae(const MetricStep& x) { return std::abs(x.e) * x.ts; }
inline double Itae(const MetricStep& x) { return x.t * std::abs(x.e) * x.ts; }
inline double IseGiven(const MetricStep& x) { return x.e_given * x.e_given * x.ts; }
inline double IaeGiven(const MetricStep& x) { return std::abs(x.e_given) * x.ts; }
inline double Effort(const MetricStep& x) { return x.u * x.u * x.ts; }
inline double AbsU(const MetricStep& x) { return std::abs(x.u); }
inline double AbsDu(const MetricStep& x) { return std::abs(x.du); }
inline double AbsE(const MetricStep& x) { return std::abs(x.e); }
inline double ObserverIse(const MetricStep& x) { return x.d_err * x.d_err * x.ts; }
inline double Past(const MetricStep& x) { return x.past; }
inline double Rise(const MetricStep& x) { return x.rise; }
inline double USquared(const MetricStep& x) { return x.u * x.u; }
}  // namespace metric_contribution

// clang-format off
inline constexpr std::array<MetricDef, kNumMetrics> kMetricTable = {{
  {MetricId::kIse, "ise", "(x1 unit)^2 s", "integral of the squared tracking error (clean reference)",
   MetricFold::kSum, "e1^2 Ts", metric_contribution::Ise, false},
  {MetricId::kIae, "iae", "x1 unit s", "integral of the absolute tracking error",
   MetricFold::kSum, "|e1| Ts", metric_contribution::Iae, false},
  {MetricId::kItae, "itae", "x1 unit s^2", "time-weighted integral of the absolute tracking error",
   MetricFold::kSum, "t |e1| Ts", metric_contribution::Itae, false},
  {MetricId::kIseGiven, "ise_given", "(x1 unit)^2 s", "ise against the reference the controller used",
   MetricFold::kSum, "(x1 - x_d)^2 Ts", metric_contribution::IseGiven, false},
  {MetricId::kIaeGiven, "iae_given", "x1 unit s", "iae against the reference the controller used",
   MetricFold::kSum, "|x1 - x_d| Ts", metric_contribution::IaeGiven, false},
  {MetricId::kEffort, "effort", "(input unit)^2 s", "control energy, integral of u^2",
   MetricFold::kSum, "u^2 Ts", metric_contribution::Effort, false},
  {MetricId::kUMax, "u_max", "input unit", "peak input magnitude",
   MetricFold::kMax, "|u|", metric_contribution::AbsU, false},
  {MetricId::kTvU, "tv_u", "input unit", "total variation of u (chattering)",
   MetricFold::kSum, "|u_k - u_{k-1}|", metric_contribution::AbsDu, false},
  {MetricId::kArrivalTime, "arrival_time", "s",
   "settling time: first instant after which |e1| stays in the band",
   MetricFold::kArrival, "|e1| against the band", metric_contribution::AbsE, false},
  {MetricId::kObserverIse, "observer_ise", "(disturbance unit)^2 s",
   "integral of the squared observer estimation error",
   MetricFold::kSum, "(d_hat - d)^2 Ts", metric_contribution::ObserverIse, true},
  {MetricId::kOvershoot, "overshoot", "x1 unit",
   "peak excursion of x1 beyond the target, in the direction of the move",
   MetricFold::kMax, "max(0, dir (x1 - r_T))", metric_contribution::Past, false},
  {MetricId::kRiseTime, "rise_time", "s", "time from 10% to 90% of the move to the target",
   MetricFold::kRise, "dir (x1 - x1_0) / |r_T - x1_0|", metric_contribution::Rise, false},
  {MetricId::kSteadyStateError, "ss_error", "x1 unit",
   "|e1| at the window's last instant (steady-state error)",
   MetricFold::kLast, "|e1|", metric_contribution::AbsE, false},
  {MetricId::kURms, "u_rms", "input unit", "root mean square of the input over the window",
   MetricFold::kRms, "u^2", metric_contribution::USquared, false},
}};
// clang-format on

constexpr const MetricDef& Metric(MetricId id) {
  return kMetricTable[static_cast<std::size_t>(id)];
}
/// The definition of a metric by name. Throws InputError naming the valid metrics.
const MetricDef& MetricByName(const std::string& name);
/// True if name is in the table.
bool IsMetricName(const std::string& name);
/// "ise, iae, ..." (for messages).
std::string MetricNameList();

/// The metric window test, shared by every consumer: t_k >= t0 with a tolerance of 1e-9 Ts so
/// that t0 = k Ts includes the instant k despite the rounding of k * Ts.
inline bool InMetricWindow(double t, double t0, double ts) { return t >= t0 - 1e-9 * ts; }

/// The move a run's step-response metrics measure, fixed at the window's first instant: from
/// x1_0 to the target r_T in the direction dir = sign(r_T - x1_0), scale = 1 / |r_T - x1_0|; when
/// x1_0 = r_T there is nothing to move (dir = 0, scale = 0, bias = 1: every instant has covered
/// the whole move and none is past the target).
struct MetricMove {
  double x1_0 = 0.0, dir = 0.0, scale = 0.0, bias = 1.0;
};
inline MetricMove MakeMetricMove(double x1_0, double target) {
  const double move = target - x1_0;
  if (move == 0.0) return {x1_0, 0.0, 0.0, 1.0};
  const double dir = move > 0.0 ? 1.0 : -1.0;
  return {x1_0, dir, 1.0 / (dir * move), 0.0};
}

/// The MetricStep of a window instant from the sample's fields; first: the window's first
/// instant (du = 0; u_prev is then ignored); mv: the run's move (MakeMetricMove), target: r_T
/// (MetricTarget). The one formula for every consumer.
inline MetricStep MakeMetricStep(double t, double ts, double x1, double r, double xd, double u,
                                 double u_prev, bool first, double d_hat, double d,
                                 const MetricMove& mv, double target) {
  MetricStep x;
  x.t = t;
  x.ts = ts;
  x.e = x1 - r;
  x.e_given = x1 - xd;
  x.u = u;
  const double du = u - u_prev;  // unconditional, then a select (objectives/metrics.hpp)
  x.du = first ? 0.0 : du;
  x.d_err = d_hat - d;
  x.rise = mv.dir * (x1 - mv.x1_0) * mv.scale + mv.bias;
  x.past = std::max(0.0, mv.dir * (x1 - target));
  return x;
}

/// r_T, the clean reference at the scenario's last control instant: the target the
/// step-response metrics measure the move to.
inline double MetricTarget(const Scenario& sc) {
  const long last = sc.Steps() > 0 ? sc.Steps() - 1 : 0;
  return sc.reference.Eval(static_cast<double>(last) * sc.sample_time).r;
}

/// Turns the samples of a run into MetricSteps: skips instants before the window, keeps x1 at
/// the window's first instant and tracks u_{k-1} for du. The one place both the accumulator and
/// the residuals read samples.
class MetricStepper {
 public:
  /// target: r_T, the clean reference at the window's last instant (MetricTarget).
  MetricStepper(double sample_time, double t0, double target)
      : ts_(sample_time), t0_(t0), target_(target) {}
  /// False (x untouched) if s is before the window.
  bool Next(const Sample& s, MetricStep* x) {
    if (!InMetricWindow(s.t, t0_, ts_)) return false;
    if (first_) move_ = MakeMetricMove(s.x1, target_);
    *x = MakeMetricStep(s.t, ts_, s.x1, s.r, s.xd, s.u, u_prev_, first_, s.d_hat, s.d, move_,
                        target_);
    first_ = false;
    u_prev_ = s.u;
    return true;
  }
  double sample_time() const { return ts_; }

 private:
  double ts_, t0_, target_;
  bool first_ = true;
  double u_prev_ = 0.0;
  MetricMove move_;
};

}  // namespace smctune
