#include "core/sim_parts.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace smctune {
namespace sim {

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

}  // namespace sim

}  // namespace smctune
