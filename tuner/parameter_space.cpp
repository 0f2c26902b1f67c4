#include "tuner/parameter_space.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/math.hpp"

namespace smctune {

std::string ToString(Scale s) { return s == Scale::kLinear ? "linear" : "log"; }

namespace {

// Accessor of one gain inside a ControllerConfig.
double* Field(ControllerConfig& c, const std::string& n) {
  if (n == "alpha1") return &c.surface.alpha1;
  if (n == "alpha2") return &c.surface.alpha2;
  if (n == "gamma") return &c.surface.gamma;
  if (n == "q_over_p") return &c.surface.q_over_p;
  if (n == "beta") return &c.surface.beta;
  if (n == "w") return &c.reaching.w;
  if (n == "rho") return &c.reaching.rho;
  if (n == "k3") return &c.reaching.k3;
  if (n == "k4") return &c.reaching.k4;
  if (n == "c2") return &c.reaching.c2;
  if (n == "c3") return &c.reaching.c3;
  if (n == "k") return &c.k;
  if (n == "observer.R") return &c.observer.R;
  if (n == "observer.a1") return &c.observer.a1;
  if (n == "observer.a2") return &c.observer.a2;
  if (n == "observer.b1") return &c.observer.b1;
  if (n == "observer.b2") return &c.observer.b2;
  if (n == "r1") return &c.rbf.r1;
  if (n == "r2") return &c.rbf.r2;
  if (n == "differentiator.R") return &c.differentiator.R;
  if (n == "differentiator.a0") return &c.differentiator.a0;
  if (n == "differentiator.a1") return &c.differentiator.a1;
  if (n == "differentiator.a2") return &c.differentiator.a2;
  if (n == "differentiator.a3") return &c.differentiator.a3;
  if (n == "differentiator.b") return &c.differentiator.b;
  return nullptr;
}

const std::vector<std::string>& AllNames() {
  static const std::vector<std::string> n = {"alpha1",
                                             "alpha2",
                                             "gamma",
                                             "q_over_p",
                                             "beta",
                                             "w",
                                             "rho",
                                             "k3",
                                             "k4",
                                             "c2",
                                             "c3",
                                             "k",
                                             "observer.R",
                                             "observer.a1",
                                             "observer.a2",
                                             "observer.b1",
                                             "observer.b2",
                                             "r1",
                                             "r2",
                                             "differentiator.R",
                                             "differentiator.a0",
                                             "differentiator.a1",
                                             "differentiator.a2",
                                             "differentiator.a3",
                                             "differentiator.b"};
  return n;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

double FromUnit(const FreeParameter& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  if (p.scale == Scale::kLinear) return p.lo + u * (p.hi - p.lo);
  return p.lo * std::pow(p.hi / p.lo, u);
}

double ToUnit(const FreeParameter& p, double v) {
  double u = p.scale == Scale::kLinear ? (v - p.lo) / (p.hi - p.lo)
                                       : std::log(v / p.lo) / std::log(p.hi / p.lo);
  if (!std::isfinite(u)) u = 0.0;
  return std::clamp(u, 0.0, 1.0);
}

}  // namespace

std::string ParameterSpace::Canonical(const std::string& name) {
  std::string n = name;
  if (n.rfind("gains.", 0) == 0) n = n.substr(6);
  if (n.rfind("rbf.", 0) == 0) n = n.substr(4);
  for (const auto& a : AllNames())
    if (a == n) return n;
  throw InputError("parameter \"" + name + "\" is not one of: " + Join(AllNames()));
}

std::vector<std::string> ParameterSpace::ApplicableNames(const ControllerConfig& c) {
  std::vector<std::string> out;
  if (c.surface.kind == SurfaceKind::kNtsm) {
    out = {"q_over_p", "beta"};
  } else {
    out = {"alpha1", "alpha2", "gamma", "q_over_p"};
  }
  if (c.reaching.kind == ReachingKind::kExponential) {
    out.insert(out.end(), {"w", "rho"});
  } else {
    out.insert(out.end(), {"k3", "k4", "c2", "c3"});
  }
  if (c.use_observer)
    out.insert(out.end(),
               {"k", "observer.R", "observer.a1", "observer.a2", "observer.b1", "observer.b2"});
  if (c.model == ModelKind::kRbf) out.insert(out.end(), {"r1", "r2"});
  if (c.reference_filter == ReferenceFilter::kAtd)
    out.insert(out.end(), {"differentiator.R", "differentiator.a0", "differentiator.a1",
                           "differentiator.a2", "differentiator.a3", "differentiator.b"});
  return out;
}

std::vector<std::string> ParameterSpace::DefaultFree(const ControllerConfig& c) {
  std::vector<std::string> out;
  if (c.surface.kind == SurfaceKind::kNtsm)
    out = {"beta"};
  else
    out = {"alpha1", "alpha2"};
  if (c.reaching.kind == ReachingKind::kExponential)
    out.insert(out.end(), {"w", "rho"});
  else
    out.insert(out.end(), {"k3", "k4", "c2", "c3"});
  if (c.use_observer)
    out.insert(out.end(),
               {"k", "observer.R", "observer.a1", "observer.a2", "observer.b1", "observer.b2"});
  return out;
}

FreeParameter ParameterSpace::DefaultBounds(const std::string& name) {
  // Around the paper's values (Table 2, Table 4, docs/spec.md section 15) by one to two decades,
  // inside each gain's structural domain; log scale for positive scale-free gains.
  static const std::map<std::string, FreeParameter> d = {
      {"alpha1", {"alpha1", 0.005, 2.0, Scale::kLog}},          // paper 0.1
      {"alpha2", {"alpha2", 0.001, 0.5, Scale::kLog}},          // paper 0.02
      {"gamma", {"gamma", 0.01, 1.5, Scale::kLog}},             // delta = gamma - q/p; paper 6/19
      {"q_over_p", {"q_over_p", 1.02, 1.98, Scale::kLinear}},   // paper 21/19
      {"beta", {"beta", 1.0, 100.0, Scale::kLog}},              // paper 10
      {"w", {"w", 10.0, 1e4, Scale::kLog}},                     // paper 1000
      {"rho", {"rho", 0.01, 20.0, Scale::kLog}},                // paper 1
      {"k3", {"k3", 1.0, 2000.0, Scale::kLog}},                 // paper 100
      {"k4", {"k4", 1e-3, 20.0, Scale::kLog}},                  // paper 1 or 0.1
      {"c2", {"c2", 0.05, 0.95, Scale::kLinear}},               // paper 0.5
      {"c3", {"c3", 1.05, 3.0, Scale::kLinear}},                // paper 1.5
      {"k", {"k", 0.01, 2.0, Scale::kLog}},                     // paper 0.291
      {"observer.R", {"observer.R", 5.0, 500.0, Scale::kLog}},  // 50
      {"observer.a1", {"observer.a1", 0.1, 10.0, Scale::kLog}},
      {"observer.a2", {"observer.a2", 0.1, 10.0, Scale::kLog}},
      {"observer.b1", {"observer.b1", 0.1, 10.0, Scale::kLog}},
      {"observer.b2", {"observer.b2", 0.1, 10.0, Scale::kLog}},
      {"r1", {"r1", 0.0, 100.0, Scale::kLinear}},                           // 10
      {"r2", {"r2", 0.0, 20.0, Scale::kLinear}},                            // 1
      {"differentiator.R", {"differentiator.R", 5.0, 200.0, Scale::kLog}},  // 25
      {"differentiator.a0", {"differentiator.a0", 0.1, 100.0, Scale::kLog}},
      {"differentiator.a1", {"differentiator.a1", 0.1, 100.0, Scale::kLog}},
      {"differentiator.a2", {"differentiator.a2", 0.1, 100.0, Scale::kLog}},
      {"differentiator.a3", {"differentiator.a3", 0.1, 100.0, Scale::kLog}},
      {"differentiator.b", {"differentiator.b", 1.0, 100.0, Scale::kLog}},
  };
  return d.at(Canonical(name));
}

ParameterSpace::ParameterSpace(ControllerConfig base, std::vector<FreeParameter> free)
    : base_(std::move(base)), free_(std::move(free)) {
  std::string err;
  if (!base_.IsValid(&err)) throw InputError(err);
  const std::vector<std::string> applicable = ApplicableNames(base_);
  for (std::size_t i = 0; i < free_.size(); ++i) {
    FreeParameter& p = free_[i];
    p.name = Canonical(p.name);
    if (std::find(applicable.begin(), applicable.end(), p.name) == applicable.end())
      throw InputError("parameter " + p.name + " does not apply to " + base_.name +
                       " (applicable: " + Join(applicable) + ")");
    for (std::size_t j = 0; j < i; ++j)
      if (free_[j].name == p.name) throw InputError("parameter " + p.name + " is freed twice");
    const std::string b = "bounds of " + p.name;
    if (!std::isfinite(p.lo) || !std::isfinite(p.hi) || !(p.lo < p.hi))
      throw InputError(b + " = " + FormatValue(p.lo) + ":" + FormatValue(p.hi) +
                       " violates lo < hi (both finite)");
    if (p.scale == Scale::kLog && !(p.lo > 0.0))
      throw InputError(b + ": lo = " + FormatValue(p.lo) + " violates lo > 0 (log scale)");
    // Structural domains (docs/spec.md section 13).
    if (p.name == "q_over_p" && !(p.lo > 1.0 && p.hi < 2.0))
      throw InputError(b + " = " + FormatValue(p.lo) + ":" + FormatValue(p.hi) +
                       " violates 1 < q_over_p < 2");
    if (p.name == "c2" && !(p.lo > 0.0 && p.hi < 1.0))
      throw InputError(b + " = " + FormatValue(p.lo) + ":" + FormatValue(p.hi) +
                       " violates 0 < c2 < 1");
    if (p.name == "c3" && !(p.lo > 1.0))
      throw InputError(b + ": lo = " + FormatValue(p.lo) + " violates c3 > 1");
    if ((p.name == "r1" || p.name == "r2") && !(p.lo >= 0.0))
      throw InputError(b + ": lo = " + FormatValue(p.lo) + " violates " + p.name + " >= 0");
    if (p.name != "q_over_p" && p.name != "c2" && p.name != "c3" && p.name != "r1" &&
        p.name != "r2" && !(p.lo > 0.0))
      throw InputError(b + ": lo = " + FormatValue(p.lo) + " violates " +
                       (p.name == "gamma" ? "gamma - q_over_p > 0" : p.name + " > 0"));
    if (p.name == "gamma") gamma_index_ = static_cast<int>(i);
    if (p.name == "q_over_p") q_over_p_index_ = static_cast<int>(i);
  }
}

ControllerConfig ParameterSpace::Decode(const std::vector<double>& u) const {
  if (u.size() != free_.size())
    throw InputError("point has " + std::to_string(u.size()) + " coordinates, space has " +
                     std::to_string(free_.size()));
  ControllerConfig c = base_;
  const double delta = gamma_index_ >= 0 ? FromUnit(free_[gamma_index_], u[gamma_index_]) : 0.0;
  for (std::size_t i = 0; i < free_.size(); ++i) {
    if (static_cast<int>(i) == gamma_index_) continue;
    *Field(c, free_[i].name) = FromUnit(free_[i], u[i]);
  }
  if (gamma_index_ >= 0) c.surface.gamma = c.surface.q_over_p + delta;
  return c;
}

std::vector<double> ParameterSpace::Encode(const ControllerConfig& c) const {
  std::vector<double> u(free_.size());
  ControllerConfig cc = c;
  for (std::size_t i = 0; i < free_.size(); ++i) {
    const double v = static_cast<int>(i) == gamma_index_ ? c.surface.gamma - c.surface.q_over_p
                                                         : *Field(cc, free_[i].name);
    u[i] = ToUnit(free_[i], v);
  }
  return u;
}

std::vector<double> ParameterSpace::Values(const ControllerConfig& c) const {
  std::vector<double> v(free_.size());
  ControllerConfig cc = c;
  for (std::size_t i = 0; i < free_.size(); ++i) v[i] = *Field(cc, free_[i].name);
  return v;
}

}  // namespace smctune
