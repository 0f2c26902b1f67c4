// The C export (results/c_export.hpp): the state layout, the constants, the design model's
// translation, the header and the assembly of the source, from the gain set and the scenario.
// The law's functions are in c_export_law.cpp, the fixed pieces in c_export_kernels.cpp.
#include "results/c_export.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <variant>

#include "core/law_parts.hpp"
#include "core/parameters.hpp"
#include "core/plant_expression.hpp"
#include "results/c_export_generator.hpp"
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

namespace c_export {
namespace {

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

}  // namespace

Generator::Generator(const ControllerConfig& c, const Scenario& sc, const CExportOptions& o)
    : c_(c), sc_(sc), o_(o), l_(MakeLayout(c)) {
  d_.is_float = o.real == CReal::kFloat;
  d_.real = d_.is_float ? "float" : "double";
  d_.suffix = d_.is_float ? "f" : "";
  d_.prefix = o.prefix;
  lit_ = d_.is_float ? &LiteralFloat : &LiteralDouble;
  needs_design_ = c.model == ModelKind::kExact || (l_.observer && !l_.estimated);
  if (needs_design_) TranslateDesign();
}

CExportFiles Generator::Files() {
  CExportFiles f;
  f.header = Subst(Header(), d_);
  f.source = Subst(Source(), d_);
  f.replay = Subst(ReplayProgram(c_.reference_filter == ReferenceFilter::kNone), d_);
  f.readme = Subst(Readme(), d_);
  return f;
}

std::string Generator::Provenance() const {
  return " * Exported by smctune " + SmctuneVersion() + " (" + SmctuneGitCommit() +
         ") from the gain set " + o_.gains_label + "\n * (controller " + c_.name +
         ", tuned on the " + ToString(c_.realisation) + " realisation, gain_set_fnv1a64 " +
         GainSetHash(c_) + ") on the scenario " + o_.scenario_label + ".\n";
}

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

}  // namespace c_export

CExportFiles ExportController(const ControllerConfig& c, const Scenario& sc,
                              const CExportOptions& o) {
  std::string err;
  if (!o.IsValid(&err) || !c.IsValid(&err) || !sc.IsValid(&err)) throw InputError(err);
  return c_export::Generator(c, sc, o).Files();
}

}  // namespace smctune
