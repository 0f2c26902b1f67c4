#include "core/sim_parts.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/math.hpp"

namespace smctune {
namespace sim {

LawData::LawData(const ControllerConfig& c)
    : structure(law::StructureOf(c)), gains(GainsOf(c)), derived(law::Derive(gains.data())) {
  if (structure.model != ModelKind::kRbf) return;
  for (std::size_t j = 0; j < c.rbf.nodes(); ++j) {
    cx1.push_back(c.rbf.centres[j][0]);
    cx2.push_back(c.rbf.centres[j][1]);
    inv_two_w2.push_back(law::RbfInvTwoWidth2(c.rbf.widths[j]));
  }
}

DisturbanceClock::DisturbanceClock(const Disturbance& d, double ts, const IntegratorOptions& io)
    : dist_(d),
      rotate_(io.kind == IntegratorKind::kRk4 && io.substeps == 1 && d.amplitude != 0.0),
      rot_c_(std::cos(0.5 * d.omega * ts)),
      rot_s_(std::sin(0.5 * d.omega * ts)) {}

double JacobianRadius(const std::function<void(double, const double*, double*)>& rhs, double t,
                      const std::vector<double>& y) {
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

void Stop(SimResult* res, Outcome o, double t, const std::string& why) {
  res->outcome = o;
  res->t_end = t;
  res->message = why + " at t = " + FormatValue(t) + " s";
}

bool CheckInstant(bool floor_active, bool saturated, double u, double b_floor, double u_limit,
                  const SimOptions& opt, double t, SimResult* res) {
  if (floor_active) {
    ++res->b_floor_hits;
    if (opt.fail_on_b_floor) {
      Stop(res, Outcome::kBHatFloor, t, "b_hat fell below its floor " + FormatValue(b_floor));
      return false;
    }
  }
  if (saturated) {
    ++res->saturated_steps;
    if (opt.fail_on_saturation) {
      Stop(res, Outcome::kSaturated, t,
           "|u| exceeded scenario.actuator.u_limit " + FormatValue(u_limit));
      return false;
    }
  }
  if (!std::isfinite(u)) {
    Stop(res, Outcome::kNonFinite, t, "control input became non-finite");
    return false;
  }
  if (std::abs(u) > opt.max_input) {
    Stop(res, Outcome::kDiverged, t, "|u| = " + FormatValue(std::abs(u)) + " exceeded max_input");
    return false;
  }
  return true;
}

bool CheckPeriodEnd(bool finite, double x1, double x2, const Plant* region, const SimOptions& opt,
                    double t_next, SimResult* res) {
  if (!finite) {
    Stop(res, Outcome::kNonFinite, t_next, "state became non-finite");
    return false;
  }
  if (!region) {
    if (std::abs(x1) >= opt.fall_angle) {
      Stop(res, Outcome::kFellOver, t_next,
           "|x1| = " + FormatValue(std::abs(x1)) + " rad >= fall angle");
      return false;
    }
  } else if (!region->IsInValidRegion(x1, x2, t_next)) {
    Stop(res, Outcome::kLeftValidRegion, t_next,
         "x = [" + FormatValue(x1) + ", " + FormatValue(x2) + "] left the plant's valid region " +
             region->ValidRegionText());
    return false;
  }
  if (std::abs(x2) > opt.max_rate) {
    Stop(res, Outcome::kDiverged, t_next,
         "|x2| = " + FormatValue(std::abs(x2)) + " rad/s exceeded max_rate");
    return false;
  }
  return true;
}

}  // namespace sim

}  // namespace smctune
