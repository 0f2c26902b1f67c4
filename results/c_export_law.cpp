// The exported controller's law functions (results/c_export_generator.hpp): the design model's
// f and b, the RBF basis, the derivative with every input held and its RK4 advance, and the
// step, each restating the simulator's operations in their order.
#include <cmath>
#include <string>
#include <variant>

#include "results/c_export_generator.hpp"

namespace smctune::c_export {

std::string Generator::DesignFunction() const {
  std::string out =
      "/* The design model's f and b at the measurement (docs/spec.md section 2). */\n"
      "static void smc_design(@R x1, @R x2, @R *f, @R *b) {\n  (void)x1;\n  (void)x2;\n";
  if (std::holds_alternative<InvertedPendulum::Params>(sc_.DesignModelSpec())) {
    out += R"(  {
    const @R inv_m = (@R)1 / (plant_mc + plant_mp);
    @R sn, cs, inv_den;
)";
    out += d_.is_float ? "    sn = sinf(x1);\n    cs = cosf(x1);\n"
                       : "    smc_sincos(x1, &sn, &cs);\n";
    out += R"(    inv_den = (@R)1 / (plant_l * ((@R)4 / (@R)3 - plant_mp * cs * cs * inv_m));
    *f = (plant_g * sn - plant_mp * plant_l * x2 * x2 * cs * sn * inv_m) * inv_den;
    *b = cs * inv_m * inv_den;
  }
}
)";
    return out;
  }
  return out + "  *f = " + f_.text + ";\n  *b = " + b_.text + ";\n}\n";
}

std::string Generator::RbfFunctions() const {
  const std::string m = std::to_string(l_.m);
  return "/* RBF basis h_j(x) = exp(-|x - c_j|^2 / (2 g_j^2)) and a^T h (docs/spec.md section 6;\n"
         " * core/law_parts.hpp RbfBasis, RbfDot). */\n"
         "static void smc_basis(@R x1, @R x2, @R *h) {\n  int j;\n  for (j = 0; j < " +
         m +
         "; ++j) {\n    const @R d1 = x1 - rbf_c1[j];\n    const @R d2 = x2 - rbf_c2[j];\n"
         "    h[j] = smc_exp(-(d1 * d1 + d2 * d2) * rbf_inv_two_g2[j]);\n  }\n}\n"
         "static @R smc_dot(const @R *a, const @R *h) {\n  @R s = 0;\n  int j;\n"
         "  for (j = 0; j < " +
         m + "; ++j) s += a[j] * h[j];\n  return s;\n}\n";
}

std::string Generator::Derivative() const {
  std::string out =
      "/* The inputs held over the period: measurement, command, reference sample, G s. */\n"
      "typedef struct {\n  @R x1, x2, u, v, gs, f, b;\n";
  if (l_.rbf) out += "  @R h[" + std::to_string(l_.m) + "];\n";
  out +=
      "} smc_held;\n\n/* z' with every input held (core/discrete_realisation.hpp "
      "HeldControllerDerivative). */\n"
      "static void smc_derivative(const smc_held *hd, const @R *z, @R *dz) {\n"
      "  (void)z; /* W and V alone do not read the state */\n";
  if (l_.rbf)
    out +=
        "  {\n    const @R kw = rbf_r1 * hd->gs, kv = rbf_r2 * hd->gs * hd->u;\n    int j;\n"
        "    for (j = 0; j < " +
        std::to_string(l_.m) +
        "; ++j) {\n"
        "      dz[" +
        Idx(l_.w, 0) +
        " + j] = kw * hd->h[j];\n"
        "      dz[" +
        Idx(l_.v, 0) + " + j] = kv * hd->h[j];\n    }\n  }\n";
  if (l_.observer) {
    const std::string o0 = Idx(l_.obs, 0), o1 = Idx(l_.obs, 1);
    out += l_.estimated ? "  {\n    const @R mf = smc_dot(z + " + Idx(l_.w, 0) +
                              ", hd->h);\n    const @R mb = smc_max2(smc_dot(z + " + Idx(l_.v, 0) +
                              ", hd->h), rbf_b_floor);\n"
                        : "  {\n    const @R mf = hd->f, mb = hd->b;\n";
    // core/law_parts.hpp ObserverDerivative, with Derive's 1 / R.
    out +=
        "    const @R inv_r = (@R)1 / observer_R;\n"
        "    dz[" +
        o0 + "] = mf + mb * hd->u + z[" + o1 + "];\n    dz[" + o1 +
        "] = -observer_R * observer_R *\n             (observer_a1 * smc_tanh(observer_b1 * (z[" +
        o0 + "] - hd->x2)) +\n              observer_a2 * smc_tanh(observer_b2 * z[" + o1 +
        "] * inv_r));\n  }\n";
  }
  if (l_.atd_on) {
    auto z = [&](int i) { return "z[" + Idx(l_.atd, i) + "]"; };
    auto dz = [&](int i) { return "dz[" + Idx(l_.atd, i) + "]"; };
    // core/law_parts.hpp AtdDerivative, with Derive's b / 2, 1 / R and R^2.
    out +=
        "  {\n    const @R hb = (@R)0.5 * differentiator_b;\n"
        "    const @R ir = (@R)1 / differentiator_R;\n"
        "    const @R r2 = differentiator_R * differentiator_R;\n"
        "    const @R sum = (@R)0.5 * (differentiator_a0 * smc_tanh(hb * (" +
        z(0) + " - " + z(4) +
        ")) +\n                              differentiator_a1 * smc_tanh(hb * " + z(1) +
        " * ir) +\n                              differentiator_a2 * smc_tanh(hb * " + z(2) +
        " * ir * ir) +\n                              differentiator_a3 * smc_tanh(hb * " + z(3) +
        " * ir * ir * ir));\n" + "    " + dz(0) + " = " + z(1) + ";\n    " + dz(1) + " = " + z(2) +
        ";\n    " + dz(2) + " = " + z(3) + ";\n    " + dz(3) + " = -r2 * r2 * sum;\n    " + dz(4) +
        " = hd->v;\n  }\n";
  }
  out += "}\n\n";
  out +=
      R"(/* One classical RK4 step of length Ts with the inputs held (core/law_parts.hpp Rk4Step). */
static void smc_advance(@R *z, const smc_held *hd) {
  @R k1[@P_STATES], k2[@P_STATES], k3[@P_STATES], k4[@P_STATES], zt[@P_STATES];
  int i;
  smc_derivative(hd, z, k1);
  for (i = 0; i < @P_STATES; ++i) zt[i] = z[i] + (@R)0.5 * @P_SAMPLE_TIME * k1[i];
  smc_derivative(hd, zt, k2);
  for (i = 0; i < @P_STATES; ++i) zt[i] = z[i] + (@R)0.5 * @P_SAMPLE_TIME * k2[i];
  smc_derivative(hd, zt, k3);
  for (i = 0; i < @P_STATES; ++i) zt[i] = z[i] + @P_SAMPLE_TIME * k3[i];
  smc_derivative(hd, zt, k4);
  for (i = 0; i < @P_STATES; ++i)
    z[i] += @P_SAMPLE_TIME / (@R)6 * (k1[i] + (@R)2 * (k2[i] + k3[i]) + k4[i]);
}

)";
  return out;
}

std::string Generator::Step() const {
  const ReferenceFilter rf = c_.reference_filter;
  std::string out;
  if (rf == ReferenceFilter::kNone)
    out += "@R @P_step_ref(@P_state *s, @R x1, @R x2, @R r, @R r_dot, @R r_ddot) {\n";
  else
    out += "@R @P_step(@P_state *s, @R x1, @R x2, @R r) {\n";
  out += "  @R xd, xd_dot, xd_ddot, e1, e2, f_hat, b_hat, sv, g, nn, bracket, u;\n";
  if (l_.observer) out += "  @R d_hat;\n";
  if (l_.n > 0) out += "  smc_held hd;\n";
  out += "  /* The reference triple (docs/spec.md section 8). */\n";
  if (rf == ReferenceFilter::kNone) {
    out += "  xd = r;\n  xd_dot = r_dot;\n  xd_ddot = r_ddot;\n";
  } else if (rf == ReferenceFilter::kFd) {
    out +=
        "  xd = r;\n  xd_dot = 0;\n  xd_ddot = 0;\n"
        "  if (s->k >= 1) xd_dot = (r - s->v1) / @P_SAMPLE_TIME;\n"
        "  if (s->k >= 2) xd_ddot = (r - (@R)2 * s->v1 + s->v2) / fd_ts2;\n"
        "  s->v2 = s->v1;\n  s->v1 = r;\n";
  } else {
    out += "  xd = s->z[" + Idx(l_.atd, 1) + "];\n  xd_dot = s->z[" + Idx(l_.atd, 2) +
           "];\n  xd_ddot = s->z[" + Idx(l_.atd, 3) + "];\n";
  }
  out +=
      "  e1 = x1 - xd;\n  e2 = x2 - xd_dot;\n  /* f_hat, b_hat (docs/spec.md sections 5, 6). */\n";
  if (l_.rbf) {
    out += "  smc_basis(x1, x2, hd.h);\n  {\n    const @R b_raw = smc_dot(s->z + " + Idx(l_.v, 0) +
           ", hd.h);\n    b_hat = !(b_raw >= rbf_b_floor) ? rbf_b_floor : b_raw;\n  }\n"
           "  f_hat = smc_dot(s->z + " +
           Idx(l_.w, 0) + ", hd.h);\n";
    out += needs_design_ ? "  smc_design(x1, x2, &hd.f, &hd.b);\n" : "  hd.f = 0;\n  hd.b = 0;\n";
  } else {
    out += "  smc_design(x1, x2, &f_hat, &b_hat);\n";
    if (l_.n > 0) out += "  hd.f = f_hat;\n  hd.b = b_hat;\n";
  }
  out +=
      "  /* The control law (docs/spec.md section 5). */\n  smc_surface(e1, e2, &sv, &g, &nn);\n"
      "  bracket = f_hat + nn + smc_reaching(sv) - xd_ddot;\n";
  if (l_.observer)
    out += "  d_hat = s->z[" + Idx(l_.obs, 1) + "];\n  bracket += gains_k * d_hat;\n";
  out += "  u = -bracket / b_hat;\n";
  if (std::isfinite(sc_.actuator.u_limit))
    out += "  if (fabs@f(u) > @P_U_LIMIT) u = copysign@f(@P_U_LIMIT, u);\n";
  if (l_.n > 0)
    out +=
        "  /* z_k -> z_{k+1} from the sampled data (core/discrete_realisation.hpp). */\n"
        "  hd.x1 = x1;\n  hd.x2 = x2;\n  hd.u = u;\n  hd.v = r;\n  hd.gs = g * sv;\n"
        "  smc_advance(s->z, &hd);\n";
  else
    out += "  (void)g; /* G drives the adaptation only */\n";
  out += "  ++s->k;\n  return u;\n}\n";
  if (rf == ReferenceFilter::kNone)
    out +=
        "\n@R @P_step(@P_state *s, @R x1, @R x2, @R r) { return @P_step_ref(s, x1, x2, r, 0, 0); "
        "}\n";
  return out;
}

}  // namespace smctune::c_export
