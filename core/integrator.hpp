#pragma once
// Integrators for the augmented closed-loop state between two control instants.
//
// The control period Ts belongs to the controller (u is held over it); the integrator step is a
// numerical choice. Two schemes, one interface (Advance from t0 to t1):
//
//  - kRk4:    classical 4th-order Runge-Kutta with `substeps` equal steps per call.
//             Stability region on the negative real axis: |lambda h| < 2.785
//             (kRk4RealStabilityLimit).
//  - kDopri5: Dormand-Prince 5(4) embedded pair with local error control
//             err = max_i |e_i| / (atol + rtol max(|y_i|, |y_new_i|)) <= 1, step factor
//             0.9 err^{-1/5} clamped to [0.2, 5]; the last accepted step size is kept between
//             calls. A step below h_min is a failure (kStepTooSmall), reported, never hidden.
//
// The right-hand side is any callable f(t, const double* y, double* dydt). Advance() is a template
// so the call inlines; statistics (accepted/rejected steps, RHS evaluations, smallest/largest step)
// accumulate in IntegratorStats, which tells the caller about stiffness.
// Reference: Hairer, Norsett, Wanner, Solving ODEs I, sec. II.4-II.5 (Dormand-Prince coefficients).

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/enum_names.hpp"
#include "core/law_parts.hpp"

namespace smctune {

/// Real-axis stability limit of classical RK4: |R(z)| = 1 at z = -2.7853 (HNW I, Fig. II.2.1).
inline constexpr double kRk4RealStabilityLimit = 2.785293563405282;

enum class IntegratorKind { kRk4, kDopri5 };
inline constexpr EnumName<IntegratorKind> kIntegratorKindNames[] = {
    {IntegratorKind::kRk4, "rk4"}, {IntegratorKind::kDopri5, "dopri5"}};
constexpr EnumTable<IntegratorKind> EnumNames(IntegratorKind) { return kIntegratorKindNames; }

struct IntegratorOptions {
  IntegratorKind kind = IntegratorKind::kRk4;
  int substeps = 1;          ///< RK4 steps per control period, >= 1
  double rtol = 1e-9;        ///< dopri5 relative tolerance, in (0, 1)
  double atol = 1e-12;       ///< dopri5 absolute tolerance, > 0
  double h_min = 1e-12;      ///< dopri5 smallest allowed step, s, > 0
  long max_steps = 1000000;  ///< dopri5 step budget per Advance() call, >= 1

  bool IsValid(std::string* error) const;
};

struct IntegratorStats {
  long accepted = 0;   ///< steps accepted (RK4: every step)
  long rejected = 0;   ///< dopri5 steps rejected by the error test
  long rhs_evals = 0;  ///< right-hand-side evaluations
  double h_smallest = std::numeric_limits<double>::infinity();
  double h_largest = 0.0;
};

enum class AdvanceStatus { kOk, kStepTooSmall, kTooManySteps };

class Integrator {
 public:
  Integrator(const IntegratorOptions& opt, std::size_t n)
      : opt_(opt), n_(n), k_(7, std::vector<double>(n)), tmp_(n), ynew_(n) {}

  /// Advances y (size n) from t0 to t1 in place.
  template <class F>
  AdvanceStatus Advance(F& f, double t0, double t1, double* y) {
    if (opt_.kind == IntegratorKind::kRk4) {
      const double h = (t1 - t0) / opt_.substeps;
      // The last stage lands exactly on t1, so time-only terms cached by the caller hit.
      for (int i = 0; i < opt_.substeps; ++i)
        Rk4Step(f, t0 + i * h, h, i + 1 == opt_.substeps ? t1 : t0 + (i + 1) * h, y);
      return AdvanceStatus::kOk;
    }
    return Dopri5(f, t0, t1, y);
  }

  const IntegratorStats& stats() const { return stats_; }

 private:
  template <class F>
  void Rk4Step(F& f, double t, double h, double t_end, double* y) {
    double* k1 = k_[0].data();
    double* k2 = k_[1].data();
    double* k3 = k_[2].data();
    double* k4 = k_[3].data();
    double* yt = tmp_.data();
    law::Rk4Step(
        [&](int stage, const double* ys, double* dy) {
          f(stage == 0 ? t : stage == 3 ? t_end : t + 0.5 * h, ys, dy);
        },
        n_, h, y, k1, k2, k3, k4, yt);
    stats_.accepted += 1;
    stats_.rhs_evals += 4;
    stats_.h_smallest = std::min(stats_.h_smallest, h);
    stats_.h_largest = std::max(stats_.h_largest, h);
  }

  template <class F>
  AdvanceStatus Dopri5(F& f, double t0, double t1, double* y);

  IntegratorOptions opt_;
  std::size_t n_;
  std::vector<std::vector<double>> k_;
  std::vector<double> tmp_, ynew_;
  IntegratorStats stats_;
  double h_next_ = 0.0;
};

// Longer than 80 lines: the tableau and the seven Dormand-Prince stages, in their order.
template <class F>
AdvanceStatus Integrator::Dopri5(F& f, double t0, double t1, double* y) {
  // Dormand-Prince 5(4) tableau.
  constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  constexpr double a21 = 1.0 / 5;
  constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                   a54 = -212.0 / 729;
  constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                   a65 = -5103.0 / 18656;
  constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                   b6 = 11.0 / 84;
  constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                   e6 = 22.0 / 525, e7 = -1.0 / 40;
  const std::size_t n = n_;
  double *k1 = k_[0].data(), *k2 = k_[1].data(), *k3 = k_[2].data(), *k4 = k_[3].data(),
         *k5 = k_[4].data(), *k6 = k_[5].data(), *k7 = k_[6].data();
  double* yt = tmp_.data();
  double* yn = ynew_.data();

  const double span = t1 - t0;
  double h = h_next_ > 0.0 ? std::min(h_next_, span) : span;
  double t = t0;
  bool have_k1 = false;  // first-same-as-last only within one call: u jumps between calls
  long steps = 0;
  while (t < t1) {
    if (++steps > opt_.max_steps) return AdvanceStatus::kTooManySteps;
    bool last = false;
    if (t + h >= t1 || t1 - (t + h) < 1e-12 * span) {
      h = t1 - t;
      last = true;
    }
    if (!have_k1) {
      f(t, y, k1);
      stats_.rhs_evals += 1;
      have_k1 = true;
    }
    for (std::size_t i = 0; i < n; ++i) yt[i] = y[i] + h * a21 * k1[i];
    f(t + c2 * h, yt, k2);
    for (std::size_t i = 0; i < n; ++i) yt[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
    f(t + c3 * h, yt, k3);
    for (std::size_t i = 0; i < n; ++i)
      yt[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
    f(t + c4 * h, yt, k4);
    for (std::size_t i = 0; i < n; ++i)
      yt[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
    f(t + c5 * h, yt, k5);
    for (std::size_t i = 0; i < n; ++i)
      yt[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
    f(t + h, yt, k6);
    for (std::size_t i = 0; i < n; ++i)
      yn[i] = y[i] + h * (b1 * k1[i] + b3 * k3[i] + b4 * k4[i] + b5 * k5[i] + b6 * k6[i]);
    f(t + h, yn, k7);
    stats_.rhs_evals += 6;
    double err = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double ei =
          h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
      const double sc = opt_.atol + opt_.rtol * std::max(std::abs(y[i]), std::abs(yn[i]));
      const double q = std::abs(ei) / sc;
      if (!(q <= err)) err = q;  // unlike std::max, lets a NaN through to the test below
    }
    if (!std::isfinite(err)) err = 1e10;  // reject and shrink; repeated, h falls below h_min
    if (err <= 1.0) {
      t = last ? t1 : t + h;
      std::copy(yn, yn + n, y);
      std::swap(k_[0], k_[6]);  // FSAL
      k1 = k_[0].data();
      k7 = k_[6].data();
      stats_.accepted += 1;
      stats_.h_smallest = std::min(stats_.h_smallest, h);
      stats_.h_largest = std::max(stats_.h_largest, h);
      const double fac = err == 0.0 ? 5.0 : std::clamp(0.9 * std::pow(err, -0.2), 0.2, 5.0);
      if (!last || fac < 1.0) h_next_ = h * fac;
      h *= fac;
      // Accepted steps may shrink too: below h_min the problem is too stiff (or blowing up)
      // for the tolerance, and grinding on would only hide it.
      if (t < t1 && h < opt_.h_min) return AdvanceStatus::kStepTooSmall;
    } else {
      stats_.rejected += 1;
      h *= std::clamp(0.9 * std::pow(err, -0.2), 0.2, 1.0);
      if (h < opt_.h_min) return AdvanceStatus::kStepTooSmall;
    }
  }
  return AdvanceStatus::kOk;
}

}  // namespace smctune
