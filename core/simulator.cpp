#include "core/simulator.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "core/limits.hpp"
#include "core/math.hpp"

namespace smctune {

std::string ToString(Outcome o) {
  switch (o) {
    case Outcome::kOk:
      return "ok";
    case Outcome::kDiverged:
      return "diverged";
    case Outcome::kFellOver:
      return "fell_over";
    case Outcome::kNonFinite:
      return "non_finite";
    case Outcome::kBHatFloor:
      return "b_hat_floor";
    case Outcome::kStepSizeFailure:
      return "step_size_failure";
    case Outcome::kSaturated:
      return "saturated";
    case Outcome::kLeftValidRegion:
      return "left_valid_region";
  }
  return "?";
}

bool SimOptions::IsValid(std::string* error) const {
  if (!integrator.IsValid(error)) return false;
  if (!(u_limit > 0.0) || std::isnan(u_limit))
    return Fail(error, "u_limit", u_limit, "u_limit > 0");
  if (!CheckPositive(error, "fall_angle", fall_angle) ||
      !CheckPositive(error, "max_rate", max_rate) || !CheckPositive(error, "max_input", max_input))
    return false;
  if (jacobian_probe_every < 0)
    return Fail(error, "jacobian_probe_every", jacobian_probe_every, "jacobian_probe_every >= 0");
  return true;
}

StateLayout StateLayout::For(const ControllerConfig& c) {
  StateLayout L;
  std::size_t n = 2;
  if (c.model == ModelKind::kRbf) {
    L.m = c.rbf.nodes();
    L.w = n;
    L.v = n + L.m;
    n += 2 * L.m;
  }
  if (c.use_observer) {
    L.obs = n;
    n += 2;
  }
  if (c.reference_filter == ReferenceFilter::kAtd) {
    L.atd = n;
    n += 5;
  }
  L.n = n;
  return L;
}

namespace {

double Dot(const double* a, const double* b, std::size_t m) {
  double s = 0.0;
  for (std::size_t j = 0; j < m; ++j) s += a[j] * b[j];
  return s;
}

// Right-hand side of the augmented closed loop over one control period (u, v and the
// controller's reference held).
template <class P>
struct ClosedLoopRhs {
  const P& plant;
  const Disturbance& dist;
  const ControllerConfig& c;
  StateLayout L;
  std::vector<double> h;
  // Held over the period: input, reference sample, and the adaptation drive G(e_k) s_k.
  double u = 0.0, v = 0.0, gs = 0.0;
  double t_cached = std::numeric_limits<double>::quiet_NaN(), d_time_cached = 0.0;
  // Single-substep RK4 evaluates the time part at t_k, t_k + Ts/2 (twice) and t_k + Ts. One
  // sincos at t_k and a rotation by the constant angle omega Ts / 2 give all three (absolute
  // error ~1e-16, below the rounding of sin itself).
  bool rotate = false;
  double rot_c = 1.0, rot_s = 0.0;
  double tk[3] = {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0}, dk[3] = {0.0, 0.0, 0.0};

  // sin and cos of the last x1 seen: RK4's first stage sees the sampled state again.
  double x1_cached = std::numeric_limits<double>::quiet_NaN(), sin_x1 = 0.0, cos_x1 = 1.0;
  void SinCos(double x1) {
    if (x1 != x1_cached) {
      x1_cached = x1;
      SinCosSmall(x1, &sin_x1, &cos_x1);
    }
  }

  void SetupRotation(double ts, const IntegratorOptions& io) {
    rotate = io.kind == IntegratorKind::kRk4 && io.substeps == 1 && dist.amplitude != 0.0;
    rot_c = std::cos(0.5 * dist.omega * ts);
    rot_s = std::sin(0.5 * dist.omega * ts);
  }
  void BeginPeriod(double t0, double t1) {
    if (!rotate) return;
    const double a = dist.omega * t0;
    const double s0 = std::sin(a), c0 = std::cos(a);
    const double sm = s0 * rot_c + c0 * rot_s, cm = c0 * rot_c - s0 * rot_s;
    tk[0] = t0;
    tk[1] = t0 + 0.5 * (t1 - t0);  // the integrator's own expression for the midpoint
    tk[2] = t1;
    dk[0] = dist.amplitude * s0;
    dk[1] = dist.amplitude * sm;
    dk[2] = dist.amplitude * (sm * rot_c + cm * rot_s);
  }

  /// amplitude sin(omega t), cached (RK4 stages 2 and 3 share a time, the sample at t_k
  /// reuses stage 1's value).
  double TimePart(double t) {
    if (t == tk[0]) return dk[0];
    if (t == tk[1]) return dk[1];
    if (t == tk[2]) return dk[2];
    if (t != t_cached) {
      t_cached = t;
      d_time_cached = dist.TimePart(t);
    }
    return d_time_cached;
  }

  void operator()(double t, const double* y, double* dy) {
    const double x1 = y[0], x2 = y[1];
    PlantTerms pt;
    double d_state;
    if constexpr (std::is_same_v<P, InvertedPendulum>) {
      SinCos(x1);  // one sincos for plant and disturbance (and shared with the sample)
      pt = plant.EvalWithSin(x1, x2, sin_x1, cos_x1);
      d_state = dist.StatePartFromSin(sin_x1);
    } else {
      pt = plant.Eval(x1, x2);
      d_state = dist.StatePart(x1);
    }
    dy[0] = x2;
    dy[1] = pt.f + pt.b * u + d_state + TimePart(t);
    double fm = pt.f, bm = pt.b;
    if (L.m > 0) {
      RbfBasis(c.rbf, x1, x2, h);
      const double kw = c.rbf.r1 * gs, kv = c.rbf.r2 * gs * u;
      for (std::size_t j = 0; j < L.m; ++j) {
        dy[L.w + j] = kw * h[j];
        dy[L.v + j] = kv * h[j];
      }
      if (c.use_observer && c.observer.model == ObserverModel::kEstimated) {
        fm = Dot(y + L.w, h.data(), L.m);
        bm = std::max(Dot(y + L.v, h.data(), L.m), c.rbf.b_floor);
      }
    }
    if (L.obs > 0) {
      dy[L.obs] = fm + bm * u + y[L.obs + 1];
      dy[L.obs + 1] = ObserverDhatDot(c.observer, y[L.obs] - x2, y[L.obs + 1]);
    }
    if (L.atd > 0) DifferentiatorDerivative(c.differentiator, y + L.atd, v, dy + L.atd);
  }
};

template <class R>
double JacobianRadius(R& rhs, double t, const std::vector<double>& y) {
  const std::size_t n = y.size();
  Eigen::MatrixXd J(n, n);
  std::vector<double> yp(y), fp(n), fm(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double hj = 1e-6 * std::max(1.0, std::abs(y[j]));
    yp[j] = y[j] + hj;
    rhs(t, yp.data(), fp.data());
    yp[j] = y[j] - hj;
    rhs(t, yp.data(), fm.data());
    yp[j] = y[j];
    for (std::size_t i = 0; i < n; ++i) J(i, j) = (fp[i] - fm[i]) / (2.0 * hj);
  }
  if (!J.allFinite()) return std::numeric_limits<double>::infinity();
  return J.eigenvalues().cwiseAbs().maxCoeff();
}

bool AllFinite(const std::vector<double>& y) {
  return std::all_of(y.begin(), y.end(), [](double a) { return std::isfinite(a); });
}

template <class P>
SimResult SimulateImpl(const P& plant, const ControllerConfig& c, const Scenario& sc,
                       const SimOptions& opt, SampleSink* sink) {
  std::string err;
  if (!c.IsValid(&err) || !sc.IsValid(&err) || !opt.IsValid(&err) ||
      !CheckRunSize(sc.duration, sc.sample_time, opt.integrator, false, &err))
    throw InputError(err);

  const StateLayout L = StateLayout::For(c);
  std::vector<double> y(L.n, 0.0);
  y[0] = sc.x0[0];
  y[1] = sc.x0[1];
  if (L.m > 0) {
    std::fill(y.begin() + L.w, y.begin() + L.w + L.m, c.rbf.w0);
    std::fill(y.begin() + L.v, y.begin() + L.v + L.m, c.rbf.v0);
  }
  if (L.obs > 0) {
    y[L.obs] = sc.x0[1];  // x2_hat(0) = x2(0), d_hat(0) = 0 (docs/spec.md section 15)
    y[L.obs + 1] = 0.0;
  }
  // Differentiator states start at zero.

  ClosedLoopRhs<P> rhs{plant, sc.disturbance, c, L, std::vector<double>(L.m), 0, 0, 0};
  rhs.SetupRotation(sc.sample_time, opt.integrator);
  Integrator integ(opt.integrator, L.n);
  NoiseSource noise(sc.noise_seed);
  const bool noisy = sc.noise_eta > 0.0;
  const double ts = sc.sample_time;
  const long steps = sc.Steps();
  double v1 = 0.0, v2 = 0.0;  // v_{k-1}, v_{k-2} for finite differences

  SimResult res;
  auto stop = [&](Outcome o, double t, const std::string& why) {
    res.outcome = o;
    res.t_end = t;
    res.message = why + " at t = " + FormatValue(t) + " s";
  };

  Sample smp;
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * ts;
    const double t_next = static_cast<double>(k + 1) * ts;
    rhs.BeginPeriod(t, t_next);
    const RefSample ref = sc.reference.Eval(t);
    const double v = ref.r + (noisy ? sc.noise_eta * noise.Next() : 0.0);
    double xd = v, xd_dot = 0.0, xd_ddot = 0.0;
    switch (c.reference_filter) {
      case ReferenceFilter::kNone:
        xd_dot = ref.r_dot;
        xd_ddot = ref.r_ddot;
        break;
      case ReferenceFilter::kFd:
        if (k >= 1) xd_dot = (v - v1) / ts;
        if (k >= 2) xd_ddot = (v - 2.0 * v1 + v2) / (ts * ts);
        break;
      case ReferenceFilter::kAtd:
        xd = y[L.atd + 1];
        xd_dot = y[L.atd + 2];
        xd_ddot = y[L.atd + 3];
        break;
    }
    v2 = v1;
    v1 = v;

    const double x1 = y[0], x2 = y[1];
    ControlInputs in;
    in.e1 = x1 - xd;
    in.e2 = x2 - xd_dot;
    in.xd_ddot = xd_ddot;
    bool floor_active = false;
    double sin_x1 = std::numeric_limits<double>::quiet_NaN();
    if (L.m > 0) {
      RbfBasis(c.rbf, x1, x2, rhs.h);
      in.f_hat = Dot(y.data() + L.w, rhs.h.data(), L.m);
      const double b_raw = Dot(y.data() + L.v, rhs.h.data(), L.m);
      floor_active = !(b_raw >= c.rbf.b_floor);
      in.b_hat = floor_active ? c.rbf.b_floor : b_raw;
    } else {
      PlantTerms pt;
      if constexpr (std::is_same_v<P, InvertedPendulum>) {
        rhs.SinCos(x1);  // shared with the sample's disturbance and RK4's first stage
        sin_x1 = rhs.sin_x1;
        pt = plant.EvalWithSin(x1, x2, sin_x1, rhs.cos_x1);
      } else {
        pt = plant.Eval(x1, x2);
      }
      in.f_hat = pt.f;
      in.b_hat = pt.b;
    }
    in.d_hat = L.obs > 0 ? y[L.obs + 1] : 0.0;
    ControlOutput co = ControlLaw(c, in);
    bool saturated = false;
    if (std::abs(co.u) > opt.u_limit) {
      saturated = true;
      co.u = std::copysign(opt.u_limit, co.u);
    }

    if (sink) {
      smp.k = k;
      smp.t = t;
      smp.x1 = x1;
      smp.x2 = x2;
      smp.r = ref.r;
      smp.r_dot = ref.r_dot;
      smp.v = v;
      smp.xd = xd;
      smp.xd_dot = xd_dot;
      smp.xd_ddot = xd_ddot;
      smp.e1 = in.e1;
      smp.e2 = in.e2;
      smp.u = co.u;
      smp.s = co.s;
      smp.d = (std::isnan(sin_x1) ? sc.disturbance.StatePart(x1)
                                  : sc.disturbance.StatePartFromSin(sin_x1)) +
              rhs.TimePart(t);
      smp.d_hat = in.d_hat;
      smp.f_hat = in.f_hat;
      smp.b_hat = in.b_hat;
      smp.b_floor_active = floor_active;
      smp.saturated = saturated;
      sink->OnSample(smp);
    }
    res.control_steps = k + 1;
    if (floor_active) {
      ++res.b_floor_hits;
      if (opt.fail_on_b_floor) {
        stop(Outcome::kBHatFloor, t, "b_hat fell below its floor " + FormatValue(c.rbf.b_floor));
        break;
      }
    }
    if (saturated) {
      ++res.saturated_steps;
      if (opt.fail_on_saturation) {
        stop(Outcome::kSaturated, t, "|u| exceeded u_limit " + FormatValue(opt.u_limit));
        break;
      }
    }
    if (!std::isfinite(co.u)) {
      stop(Outcome::kNonFinite, t, "control input became non-finite");
      break;
    }
    if (std::abs(co.u) > opt.max_input) {
      stop(Outcome::kDiverged, t, "|u| = " + FormatValue(std::abs(co.u)) + " exceeded max_input");
      break;
    }

    rhs.u = co.u;
    rhs.v = v;
    rhs.gs = co.g * co.s;
    if (opt.jacobian_probe_every > 0 && k % opt.jacobian_probe_every == 0) {
      const double rad = JacobianRadius(rhs, t, y);
      ++res.jacobian_probes;
      if (rad > res.max_jacobian_radius) {
        res.max_jacobian_radius = rad;
        res.max_jacobian_radius_t = t;
      }
    }
    const AdvanceStatus st = integ.Advance(rhs, t, t_next, y.data());
    if (st != AdvanceStatus::kOk) {
      stop(Outcome::kStepSizeFailure, t,
           st == AdvanceStatus::kStepTooSmall ? "dopri5 step fell below h_min"
                                              : "dopri5 exceeded max_steps in one period");
      break;
    }
    if (!AllFinite(y)) {
      stop(Outcome::kNonFinite, t_next, "state became non-finite");
      break;
    }
    if constexpr (!std::is_same_v<P, InvertedPendulum>) {
      if (!plant.IsInValidRegion(y[0], y[1])) {
        stop(Outcome::kLeftValidRegion, t_next,
             "x = [" + FormatValue(y[0]) + ", " + FormatValue(y[1]) +
                 "] left the plant's valid region " + plant.ValidRegionText());
        break;
      }
    }
    if (std::is_same_v<P, InvertedPendulum> && std::abs(y[0]) >= opt.fall_angle) {
      stop(Outcome::kFellOver, t_next,
           "|x1| = " + FormatValue(std::abs(y[0])) + " rad >= fall angle");
      break;
    }
    if (std::abs(y[1]) > opt.max_rate) {
      stop(Outcome::kDiverged, t_next,
           "|x2| = " + FormatValue(std::abs(y[1])) + " rad/s exceeded max_rate");
      break;
    }
    res.t_end = t_next;
  }
  res.integrator = integ.stats();
  return res;
}

}  // namespace

SimResult Simulate(const Plant& plant, const ControllerConfig& c, const Scenario& sc,
                   const SimOptions& opt, SampleSink* sink) {
  // The built-in plant takes a devirtualised, inlined path; any other Plant works through the
  // interface.
  if (const auto* ip = dynamic_cast<const InvertedPendulum*>(&plant))
    return SimulateImpl(*ip, c, sc, opt, sink);
  return SimulateImpl(plant, c, sc, opt, sink);
}

SimResult Simulate(const ControllerConfig& controller, const Scenario& scenario,
                   const SimOptions& options, SampleSink* sink) {
  const auto plant = scenario.MakePlant();
  return Simulate(*plant, controller, scenario, options, sink);
}

}  // namespace smctune
