#include "core/surface.hpp"

#include <cmath>

#include "core/law_math.hpp"
#include "core/math.hpp"
#include "core/parameters.hpp"

namespace smctune {

bool SurfaceParams::IsValid(std::string* error) const {
  ControllerConfig c;
  c.surface = *this;
  return ValidateParameters(c, error, Part::kSurface);  // rules: core/parameters.cpp
}

SurfaceEval EvalSurface(const SurfaceParams& p, double e1, double e2, bool with_n) {
  SurfaceEval out;
  const double a2 = std::abs(e2);
  // |e2|^{q/p} and |e2|^{2-q/p} share one logarithm.
  double pow_qp = 0.0, pow_qp_m1 = 0.0, pow_2mqp = 0.0;
  if (a2 > 0.0) {
    const double l = law::Log(a2);
    pow_qp = law::Exp(p.q_over_p * l);
    pow_qp_m1 = pow_qp / a2;
    if (with_n) pow_2mqp = a2 * a2 / pow_qp;  // |e2|^{2-q/p} without another exp
  }
  const double sg2 = Sgn(e2);
  if (p.kind == SurfaceKind::kNtsm) {
    const double ib = 1.0 / p.beta;
    out.s = e1 + ib * sg2 * pow_qp;
    out.g = ib * p.q_over_p * pow_qp_m1;
    if (with_n) out.n = p.beta / p.q_over_p * sg2 * pow_2mqp;
    return out;
  }
  const double a1 = std::abs(e1);
  const double pow_g = a1 > 0.0 ? law::Exp(p.gamma * law::Log(a1)) : 0.0;
  out.s = e1 + p.alpha1 * Sgn(e1) * pow_g + p.alpha2 * sg2 * pow_qp;
  out.g = p.alpha2 * p.q_over_p * pow_qp_m1;
  if (with_n) {
    const double pow_gm1 = a1 > 0.0 ? pow_g / a1 : 0.0;  // |e1|^{gamma-1}, gamma > 1
    out.n = sg2 * pow_2mqp / (p.alpha2 * p.q_over_p) * (1.0 + p.alpha1 * p.gamma * pow_gm1);
  }
  return out;
}

}  // namespace smctune
