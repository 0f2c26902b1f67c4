// The C export (results/c_export.hpp): the state layout, the constants, the design model, the
// held-input derivative, the RK4 advance and the step, assembled from the gain set and the
// scenario. The fixed pieces are in c_export_kernels.cpp.
#include "results/c_export.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <variant>

#include "core/law_parts.hpp"
#include "core/parameters.hpp"
#include "core/plant_expression.hpp"
#include "results/c_export_text.hpp"
#include "results/c_expression.hpp"
#include "results/run_io.hpp"
#include "results/validation.hpp"

namespace smctune {

bool CExportOptions::IsValid(std::string* error) const {
  bool ok =
      !prefix.empty() && prefix.size() <= 40 && std::isalpha(static_cast<unsigned char>(prefix[0]));
  for (char ch : prefix) ok = ok && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_');
  if (ok) return true;
  if (error)
    *error = "--prefix \"" + prefix +
             "\" is not a C identifier of at most 40 characters starting with a letter";
  return false;
}

namespace {

using c_export::Dialect;
using c_export::Subst;

// Shortest round-trip text (std::to_chars) of the value in the real type: 0.1, not
// 0.10000000000000001; a C floating literal (".0" added to an integer).
template <class T>
std::string ShortestLiteral(T v) {
  char buf[48];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}
std::string LiteralDouble(double v) { return ShortestLiteral(v); }
std::string LiteralFloat(double v) { return ShortestLiteral(static_cast<float>(v)) + "f"; }

// Offsets of the controller's ODE states in NAME_state.z (the simulator's block order).
struct Layout {
  std::size_t m = 0;         // RBF nodes (0: exact model)
  std::size_t w = 0, v = 0;  // W, V
  std::size_t obs = 0;       // x2_hat, d_hat
  std::size_t atd = 0;       // z0..z3, I
  std::size_t n = 0;         // total
  bool rbf = false, observer = false, atd_on = false, estimated = false;
};

Layout MakeLayout(const ControllerConfig& c) {
  Layout l;
  l.rbf = c.model == ModelKind::kRbf;
  l.observer = c.use_observer;
  l.estimated = l.observer && c.observer.model == ObserverModel::kEstimated;
  l.atd_on = c.reference_filter == ReferenceFilter::kAtd;
  if (l.rbf) {
    l.m = c.rbf.nodes();
    l.w = 0;
    l.v = l.m;
    l.n = 2 * l.m;
  }
  if (l.observer) {
    l.obs = l.n;
    l.n += 2;
  }
  if (l.atd_on) {
    l.atd = l.n;
    l.n += 5;
  }
  return l;
}

std::string Idx(std::size_t base, std::size_t off) { return std::to_string(base + off); }

class Generator {
 public:
  Generator(const ControllerConfig& c, const Scenario& sc, const CExportOptions& o)
      : c_(c), sc_(sc), o_(o), l_(MakeLayout(c)) {
    d_.is_float = o.real == CReal::kFloat;
    d_.real = d_.is_float ? "float" : "double";
    d_.suffix = d_.is_float ? "f" : "";
    d_.prefix = o.prefix;
    lit_ = d_.is_float ? &LiteralFloat : &LiteralDouble;
    needs_design_ = c.model == ModelKind::kExact || (l_.observer && !l_.estimated);
    if (needs_design_) TranslateDesign();
  }

  CExportFiles Files() {
    CExportFiles f;
    f.header = Subst(Header(), d_);
    f.source = Subst(Source(), d_);
    f.replay = Subst(c_export::ReplayProgram(c_.reference_filter == ReferenceFilter::kNone), d_);
    f.readme = Subst(Readme(), d_);
    return f;
  }

 private:
  std::string L(double v) const { return lit_(v); }

  std::string Provenance() const {
    return " * Exported by smctune " + SmctuneVersion() + " (" + SmctuneGitCommit() +
           ") from the gain set " + o_.gains_label + "\n * (controller " + c_.name +
           ", tuned on the " + ToString(c_.realisation) + " realisation, gain_set_fnv1a64 " +
           GainSetHash(c_) + ") on the scenario " + o_.scenario_label + ".\n";
  }

  std::string Header() const;
  std::string Source() const;
  std::string Readme() const;
  std::string Constants() const;
  std::string DesignFunction() const;
  std::string RbfFunctions() const;
  std::string Derivative() const;
  std::string Step() const;
  void TranslateDesign();

  const ControllerConfig& c_;
  const Scenario& sc_;
  const CExportOptions& o_;
  Layout l_;
  Dialect d_;
  std::string (*lit_)(double) = nullptr;
  bool needs_design_ = false;
  // The design model as C: an expression plant's f and b, the parameters they read.
  CExpression f_, b_;
  std::vector<std::pair<std::string, double>> plant_params_;
};

void Generator::TranslateDesign() {
  const PlantSpec& spec = sc_.DesignModelSpec();
  const std::string path = sc_.design_model ? "scenario.design_model" : "scenario.plant";
  if (const auto* p = std::get_if<InvertedPendulum::Params>(&spec)) {
    plant_params_ = {{"mc", p->mc}, {"mp", p->mp}, {"l", p->l}, {"g", p->g}};
    return;
  }
  const auto& e = std::get<ExpressionPlantSpec>(spec);
  // The exported step function is called with the measurement and the reference only: a model
  // that reads the time has no value of t there.
  if (SharedExpressionPlant(e, path)->terms_program().reads_t)
    throw InputError(path + " reads the time t; the exported controller has no clock: give the " +
                     "scenario a design_model over x1 and x2 only");
  CExpressionNames names;
  for (const auto& [name, value] : e.parameters)
    names.parameters.push_back({name, "plant_" + name});
  names.literal = lit_;
  names.math_suffix = d_.suffix;
  f_ = TranslateExpression(e.f, names, path + ".f");
  b_ = TranslateExpression(e.b, names, path + ".b");
  for (const auto& [name, value] : e.parameters)
    if (f_.parameters.count(name) || b_.parameters.count(name))
      plant_params_.push_back({name, value});
}

std::string Generator::Header() const {
  const std::string P = o_.prefix;
  std::string guard = P;
  for (char& ch : guard) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  std::string h =
      "/* @P.h: the discrete-time sliding-mode controller " + c_.name + " (docs/export.md).\n" +
      Provenance() +
      " * Call @P_init once, then @P_step once per sample period @P_SAMPLE_TIME with the\n"
      " * measured x1, x2 and the reference sample r; it returns the command u_k.\n */\n";
  h += "#ifndef " + guard + "_H_\n#define " + guard + "_H_\n\n";
  h += "#define @P_SAMPLE_TIME " + L(sc_.sample_time) + " /* Ts, s */\n";
  const ActuatorSpec& a = sc_.actuator;
  if (std::isfinite(a.u_limit))
    h += "#define @P_U_LIMIT " + L(a.u_limit) + " /* |u| limit applied by @P_step */\n";
  if (std::isfinite(a.rate_limit))
    h += "#define @P_RATE_LIMIT " + L(a.rate_limit) +
         " /* the actuator's |du/dt| limit in the scenario; not applied by @P_step */\n";
  if (a.delay > 0)
    h += "#define @P_DELAY_PERIODS " + std::to_string(a.delay) +
         " /* the actuator's delay in the scenario; not compensated by @P_step */\n";
  h += "#define @P_STATES " + std::to_string(l_.n) + " /* ODE states of the controller */\n\n";
  h += "typedef struct {\n";
  if (l_.n > 0) {
    std::string what;
    if (l_.rbf)
      what += "W[0.." + std::to_string(l_.m) + "), V[" + std::to_string(l_.m) + ".." +
              std::to_string(2 * l_.m) + ")";
    if (l_.observer)
      what += std::string(what.empty() ? "" : ", ") + "x2_hat, d_hat at " + Idx(l_.obs, 0);
    if (l_.atd_on) what += std::string(what.empty() ? "" : ", ") + "z0..z3, I at " + Idx(l_.atd, 0);
    h += "  @R z[@P_STATES]; /* " + what + " */\n";
  }
  if (c_.reference_filter == ReferenceFilter::kFd)
    h += "  @R v1, v2; /* the reference samples r_{k-1}, r_{k-2} */\n";
  h += "  long k; /* control instants so far */\n} @P_state;\n\n";
  h += "/* The state at t = 0. */\nvoid @P_init(@P_state *s);\n";
  h += "/* One period: u_k from (x1, x2, r) and the state, then the state advanced to t_{k+1}. */\n"
       "@R @P_step(@P_state *s, @R x1, @R x2, @R r);\n";
  if (c_.reference_filter == ReferenceFilter::kNone)
    h += "/* Reference filter none: the reference's own derivatives r', r'' are inputs\n"
         " * (@P_step passes 0, 0: a set point). */\n"
         "@R @P_step_ref(@P_state *s, @R x1, @R x2, @R r, @R r_dot, @R r_ddot);\n";
  return h + "\n#endif\n";
}

std::string Generator::Constants() const {
  std::string out = "/* Gains (core/parameters.cpp: name, unit, meaning). */\n";
  for (const ParameterInfo& p : GainParameters()) {
    if (!AppliesTo(p, c_)) continue;
    std::string name(p.path);
    for (char& ch : name)
      if (ch == '.') ch = '_';
    out += "static const @R " + name + " = " + L(p.Get(c_)) + "; /* " + std::string(p.path) + " (" +
           std::string(p.unit) + "): " + std::string(p.meaning) + " */\n";
  }
  if (l_.rbf) {
    std::string c1, c2, g, ig;
    for (std::size_t j = 0; j < l_.m; ++j) {
      const std::string sep = j ? ", " : "";
      c1 += sep + L(c_.rbf.centres[j][0]);
      c2 += sep + L(c_.rbf.centres[j][1]);
      g += sep + L(c_.rbf.widths[j]);
      ig += sep + L(law::RbfInvTwoWidth2(c_.rbf.widths[j]));
    }
    const std::string m = std::to_string(l_.m);
    out += "static const @R rbf_c1[" + m + "] = {" + c1 + "}; /* rbf.centres[j][0] */\n";
    out += "static const @R rbf_c2[" + m + "] = {" + c2 + "}; /* rbf.centres[j][1] */\n";
    // The basis reads 1 / (2 g_j^2), computed once by the law's own function.
    out += "/* 1 / (2 g_j^2) of the widths rbf.widths g_j = {" + g +
           "} (core/law_parts.hpp RbfInvTwoWidth2) */\n";
    out += "static const @R rbf_inv_two_g2[" + m + "] = {" + ig + "};\n";
  }
  if (l_.observer)
    out += "static const @R observer_x2_hat_0 = " + L(sc_.x0[1]) +
           "; /* x2_hat(0) = the scenario's x0[1] */\n";
  if (c_.reference_filter == ReferenceFilter::kFd)
    out += "static const @R fd_ts2 = @P_SAMPLE_TIME * @P_SAMPLE_TIME; /* Ts^2 */\n";
  if (!plant_params_.empty()) {
    const std::string path = sc_.design_model ? "scenario.design_model" : "scenario.plant";
    out += "/* The design model (" + path + ", " + PlantTypeName(sc_.DesignModelSpec()) + "). */\n";
    for (const auto& [name, value] : plant_params_)
      out += "static const @R plant_" + name + " = " + L(value) + ";\n";
  }
  return out + "\n";
}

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

std::string Generator::Source() const {
  std::string src = "/* @P.c: the discrete-time sliding-mode controller " + c_.name +
                    " (docs/export.md); see @P.h.\n" + Provenance() +
                    " * No heap, no I/O, no globals; only <math.h>.\n */\n" +
                    c_export::NoContraction() + "#include <math.h>\n\n#include \"@P.h\"\n\n";
  src += Constants();
  // Helpers, each only where the law calls it (-Wunused-function under -Werror).
  src += c_export::SignHelper();  // the surface's sgn(e2), and sign() in expressions
  if (l_.estimated || f_.helpers.count("smc_max2") || b_.helpers.count("smc_max2"))
    src += c_export::MinMaxHelper(true);
  if (f_.helpers.count("smc_min2") || b_.helpers.count("smc_min2"))
    src += c_export::MinMaxHelper(false);
  src += c_export::BitsHelper(d_) + c_export::ExpHelper(d_) + c_export::LogHelper(d_);
  if (l_.observer || l_.atd_on) src += c_export::TanhHelper(d_);
  const bool pendulum =
      needs_design_ && std::holds_alternative<InvertedPendulum::Params>(sc_.DesignModelSpec());
  const bool sin = f_.helpers.count("smc_sin") || b_.helpers.count("smc_sin");
  const bool cos = f_.helpers.count("smc_cos") || b_.helpers.count("smc_cos");
  if ((pendulum && !d_.is_float) || sin || cos) src += c_export::SinCosHelper(d_, sin, cos);
  src += "\n";
  if (needs_design_) src += DesignFunction() + "\n";
  if (l_.rbf) src += RbfFunctions() + "\n";
  src += c_export::SurfaceFunction(c_.surface.kind == SurfaceKind::kNtsm) + "\n";
  src += c_export::ReachingFunction(c_.reaching.kind == ReachingKind::kExponential) + "\n";
  if (l_.n > 0) src += Derivative();
  src += "void @P_init(@P_state *s) {\n";
  if (l_.rbf)
    src += "  int j;\n  for (j = 0; j < " + std::to_string(l_.m) + "; ++j) {\n    s->z[" +
           Idx(l_.w, 0) + " + j] = rbf_w0;\n    s->z[" + Idx(l_.v, 0) + " + j] = rbf_v0;\n  }\n";
  if (l_.observer)
    src += "  s->z[" + Idx(l_.obs, 0) + "] = observer_x2_hat_0;\n  s->z[" + Idx(l_.obs, 1) +
           "] = 0;\n";
  if (l_.atd_on)
    for (int i = 0; i < 5; ++i) src += "  s->z[" + Idx(l_.atd, i) + "] = 0;\n";
  if (c_.reference_filter == ReferenceFilter::kFd) src += "  s->v1 = 0;\n  s->v2 = 0;\n";
  src += "  s->k = 0;\n}\n\n";
  return src + Step();
}

std::string Generator::Readme() const {
  return c_export::Readme(c_.name, c_.reference_filter == ReferenceFilter::kNone,
                          std::isfinite(sc_.actuator.u_limit),
                          std::isfinite(sc_.actuator.rate_limit), sc_.actuator.delay,
                          ToString(c_.realisation), o_.gains_label, o_.scenario_label);
}

}  // namespace

CExportFiles ExportController(const ControllerConfig& c, const Scenario& sc,
                              const CExportOptions& o) {
  std::string err;
  if (!o.IsValid(&err) || !c.IsValid(&err) || !sc.IsValid(&err)) throw InputError(err);
  return Generator(c, sc, o).Files();
}

}  // namespace smctune
