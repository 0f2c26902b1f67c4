#include "core/parameters.hpp"

#include <cmath>
#include <cstdlib>
#include <vector>

#include "core/math.hpp"

namespace smctune {

std::string ToString(Scale s) { return s == Scale::kLinear ? "linear" : "log"; }

namespace {

using P = ParameterInfo;
constexpr auto kNftsm = SurfaceKind::kNftsm;
constexpr auto kNtsm = SurfaceKind::kNtsm;
constexpr auto kExp = ReachingKind::kExponential;
constexpr auto kSp = ReachingKind::kSecondPower;
constexpr auto kLog = Scale::kLog;
constexpr auto kLin = Scale::kLinear;

const UsedBy kObs = UsedBy::Observer();
const UsedBy kRbfModel = UsedBy::Model(ModelKind::kRbf);
const UsedBy kAtd = UsedBy::Filter(ReferenceFilter::kAtd);
const UsedBy kNftsmOnly = UsedBy::Surface(kNftsm);
const UsedBy kNtsmOnly = UsedBy::Surface(kNtsm);
const UsedBy kExpOnly = UsedBy::Reaching(kExp);
const UsedBy kSpOnly = UsedBy::Reaching(kSp);

// Bounds: around the paper's values (Table 2, Table 4, docs/spec.md section 15) by one to two
// decades, inside each domain; log scale for positive scale-free gains. Units: e1 in rad, e2 in
// rad/s, s in rad, R(s) and d in rad/s^2, u in N (plant.hpp).
// clang-format off
const std::vector<ParameterInfo>& Table() {
  static const std::vector<ParameterInfo> t = {
    {"alpha1", "gains.alpha1", "rad^(1-gamma)", "weight of sig^gamma(e1) in the NFTSM surface",
     Part::kSurface, kNftsmOnly, Domain::Positive(), "", {0.005, 2.0, kLog, true},
     [](auto& c) -> auto& { return c.surface.alpha1; }},
    {"alpha2", "gains.alpha2", "rad^(1-q/p) s^(q/p)", "weight of sig^(q/p)(e2) in the NFTSM surface",
     Part::kSurface, kNftsmOnly, Domain::Positive(), "", {0.001, 0.5, kLog, true},
     [](auto& c) -> auto& { return c.surface.alpha2; }},
    {"gamma", "gains.gamma", "1", "exponent of e1 in the NFTSM surface (tuned as q_over_p + delta)",
     Part::kSurface, kNftsmOnly, Domain::Real(), "q_over_p", {0.01, 1.5, kLog, false},
     [](auto& c) -> auto& { return c.surface.gamma; }},
    {"q_over_p", "gains.q_over_p", "1", "exponent q/p of e2 in both surfaces",
     Part::kSurface, UsedBy::Any(), Domain::Open(1.0, 2.0), "", {1.02, 1.98, kLin, false},
     [](auto& c) -> auto& { return c.surface.q_over_p; }},
    {"beta", "gains.beta", "rad^(q/p-1) s^(-q/p)", "NTSM surface s = e1 + (1/beta) sig^(q/p)(e2)",
     Part::kSurface, kNtsmOnly, Domain::Positive(), "", {1.0, 100.0, kLog, true},
     [](auto& c) -> auto& { return c.surface.beta; }},
    {"w", "gains.w", "1/s^2", "linear gain of the exponential reaching law w s + rho sgn(s)",
     Part::kReachingLaw, kExpOnly, Domain::Positive(), "", {10.0, 1e4, kLog, true},
     [](auto& c) -> auto& { return c.reaching.w; }},
    {"rho", "gains.rho", "rad/s^2", "switching gain of the exponential reaching law",
     Part::kReachingLaw, kExpOnly, Domain::Positive(), "", {0.01, 20.0, kLog, true},
     [](auto& c) -> auto& { return c.reaching.rho; }},
    {"k3", "gains.k3", "rad^(1-c2)/s^2", "gain of sig^c2(s) in the second-power reaching law",
     Part::kReachingLaw, kSpOnly, Domain::Positive(), "", {1.0, 2000.0, kLog, true},
     [](auto& c) -> auto& { return c.reaching.k3; }},
    {"k4", "gains.k4", "rad^(1-c3)/s^2", "gain of sig^c3(s) in the second-power reaching law",
     Part::kReachingLaw, kSpOnly, Domain::Positive(), "", {1e-3, 20.0, kLog, true},
     [](auto& c) -> auto& { return c.reaching.k4; }},
    {"c2", "gains.c2", "1", "exponent of the near-surface term (finite-time reaching)",
     Part::kReachingLaw, kSpOnly, Domain::Open(0.0, 1.0), "", {0.05, 0.95, kLin, true},
     [](auto& c) -> auto& { return c.reaching.c2; }},
    {"c3", "gains.c3", "1", "exponent of the far-from-surface term (fast reaching)",
     Part::kReachingLaw, kSpOnly, Domain::Above(1.0), "", {1.05, 3.0, kLin, true},
     [](auto& c) -> auto& { return c.reaching.c3; }},
    {"k", "gains.k", "1", "feed-forward gain on the observer's estimate d_hat",
     Part::kController, kObs, Domain::Positive(), "", {0.01, 2.0, kLog, true},
     [](auto& c) -> auto& { return c.k; }},
    {"observer.R", "observer.R", "1/s", "bandwidth scale of the tanh disturbance observer",
     Part::kObserver, kObs, Domain::Positive(), "", {5.0, 500.0, kLog, true},
     [](auto& c) -> auto& { return c.observer.R; }},
    {"observer.a1", "observer.a1", "rad/s", "amplitude of the observer-error tanh term",
     Part::kObserver, kObs, Domain::Positive(), "", {0.1, 10.0, kLog, true},
     [](auto& c) -> auto& { return c.observer.a1; }},
    {"observer.a2", "observer.a2", "rad/s", "amplitude of the d_hat damping tanh term",
     Part::kObserver, kObs, Domain::Positive(), "", {0.1, 10.0, kLog, true},
     [](auto& c) -> auto& { return c.observer.a2; }},
    {"observer.b1", "observer.b1", "s/rad", "slope of the observer-error tanh term",
     Part::kObserver, kObs, Domain::Positive(), "", {0.1, 10.0, kLog, true},
     [](auto& c) -> auto& { return c.observer.b1; }},
    {"observer.b2", "observer.b2", "s/rad", "slope of the d_hat damping tanh term",
     Part::kObserver, kObs, Domain::Positive(), "", {0.1, 10.0, kLog, true},
     [](auto& c) -> auto& { return c.observer.b2; }},
    {"w0", "rbf.w0", "rad/s^2", "initial value of every entry of the RBF weights W (f_hat)",
     Part::kRbf, kRbfModel, Domain::Real(), "", {-10.0, 10.0, kLin, false},
     [](auto& c) -> auto& { return c.rbf.w0; }},
    {"v0", "rbf.v0", "rad/(s^2 N)", "initial value of every entry of the RBF weights V (b_hat)",
     Part::kRbf, kRbfModel, Domain::Real(), "", {0.01, 10.0, kLog, false},
     [](auto& c) -> auto& { return c.rbf.v0; }},
    {"r1", "rbf.r1", "1/s^4", "adaptation gain of W (W' = r1 G s h)",
     Part::kRbf, kRbfModel, Domain::NonNegative(), "", {0.0, 100.0, kLin, false},
     [](auto& c) -> auto& { return c.rbf.r1; }},
    {"r2", "rbf.r2", "1/(s^4 N^2)", "adaptation gain of V (V' = r2 G s h u)",
     Part::kRbf, kRbfModel, Domain::NonNegative(), "", {0.0, 20.0, kLin, false},
     [](auto& c) -> auto& { return c.rbf.r2; }},
    {"b_floor", "rbf.b_floor", "rad/(s^2 N)", "lower bound applied to b_hat",
     Part::kRbf, kRbfModel, Domain::Positive(), "", {0.01, 1.0, kLog, false},
     [](auto& c) -> auto& { return c.rbf.b_floor; }},
    {"differentiator.R", "differentiator.R", "1/s", "time scale of the tracking differentiator",
     Part::kDifferentiator, kAtd, Domain::Positive(), "", {5.0, 200.0, kLog, false},
     [](auto& c) -> auto& { return c.differentiator.R; }},
    {"differentiator.a0", "differentiator.a0", "rad s", "amplitude of the sigmoid on z0 - I",
     Part::kDifferentiator, kAtd, Domain::Positive(), "", {0.1, 100.0, kLog, false},
     [](auto& c) -> auto& { return c.differentiator.a0; }},
    {"differentiator.a1", "differentiator.a1", "rad s", "amplitude of the sigmoid on z1/R",
     Part::kDifferentiator, kAtd, Domain::Positive(), "", {0.1, 100.0, kLog, false},
     [](auto& c) -> auto& { return c.differentiator.a1; }},
    {"differentiator.a2", "differentiator.a2", "rad s", "amplitude of the sigmoid on z2/R^2",
     Part::kDifferentiator, kAtd, Domain::Positive(), "", {0.1, 100.0, kLog, false},
     [](auto& c) -> auto& { return c.differentiator.a2; }},
    {"differentiator.a3", "differentiator.a3", "rad s", "amplitude of the sigmoid on z3/R^3",
     Part::kDifferentiator, kAtd, Domain::Positive(), "", {0.1, 100.0, kLog, false},
     [](auto& c) -> auto& { return c.differentiator.a3; }},
    {"differentiator.b", "differentiator.b", "1/(rad s)", "slope of every sigmoid",
     Part::kDifferentiator, kAtd, Domain::Positive(), "", {1.0, 100.0, kLog, false},
     [](auto& c) -> auto& { return c.differentiator.b; }},
  };
  return t;
}
// clang-format on

std::string Bound(double v) { return FormatValue(v); }

}  // namespace

bool Domain::Contains(double v) const {
  // Subnormal values (0 < |v| < DBL_MIN) are no gain: their reciprocals overflow (1/beta of the
  // NTSM surface is inf and inf * 0 = NaN at e2 = 0), so every domain excludes them.
  if (!std::isfinite(v) || (v != 0.0 && !std::isnormal(v))) return false;
  if (lo_closed ? !(v >= lo) : !(v > lo)) return false;
  if (hi_closed ? !(v <= hi) : !(v < hi)) return false;
  return true;
}

std::string Domain::Rule(std::string_view name) const {
  const std::string n(name);
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi)
    return Bound(lo) + (lo_closed ? " <= " : " < ") + n + (hi_closed ? " <= " : " < ") + Bound(hi);
  if (has_lo) return n + (lo_closed ? " >= " : " > ") + Bound(lo);
  if (has_hi) return n + (hi_closed ? " <= " : " < ") + Bound(hi);
  return "";
}

std::string_view ParameterInfo::Block() const { return path.substr(0, path.find('.')); }
std::string_view ParameterInfo::Key() const { return path.substr(path.find('.') + 1); }

std::string ParameterInfo::RuleText() const {
  std::string r = domain.Rule(name);
  if (!greater_than.empty())
    r += (r.empty() ? "" : ", ") + std::string(name) + " > " + std::string(greater_than);
  return r.empty() ? "finite" : r;
}

std::span<const ParameterInfo> GainParameters() { return Table(); }

const ParameterInfo* FindParameter(std::string_view name_or_path) {
  for (const ParameterInfo& p : Table())
    if (p.name == name_or_path || p.path == name_or_path) return &p;
  return nullptr;
}

const ParameterInfo& ParameterNamed(std::string_view name) {
  const ParameterInfo* p = FindParameter(name);
  if (p == nullptr) std::abort();  // a table row names an entry that does not exist
  return *p;
}

std::string WhyNotApplicable(const ParameterInfo& p, const ControllerConfig& c) {
  const UsedBy& u = p.used_by;
  if (u.surface && *u.surface != c.surface.kind) return "to surface " + ToString(c.surface.kind);
  if (u.reaching && *u.reaching != c.reaching.kind)
    return "to reaching_law " + ToString(c.reaching.kind);
  if (u.observer && !c.use_observer) return "without the observer (structure.observer = false)";
  if (u.model && *u.model != c.model) return "to model " + ToString(c.model);
  if (u.reference_filter && *u.reference_filter != c.reference_filter)
    return "to reference_filter " + ToString(c.reference_filter);
  return "";
}

bool AppliesTo(const ParameterInfo& p, const ControllerConfig& c) {
  const UsedBy& u = p.used_by;  // the same tests as WhyNotApplicable, without building text
  return (!u.surface || *u.surface == c.surface.kind) &&
         (!u.reaching || *u.reaching == c.reaching.kind) && (!u.observer || c.use_observer) &&
         (!u.model || *u.model == c.model) &&
         (!u.reference_filter || *u.reference_filter == c.reference_filter);
}

std::string UsedByText(const UsedBy& u) {
  std::string out;
  auto add = [&](const std::string& s) { out += (out.empty() ? "" : ", ") + s; };
  if (u.surface) add("surface " + ToString(*u.surface));
  if (u.reaching) add("reaching_law " + ToString(*u.reaching));
  if (u.observer) add("observer");
  if (u.model) add("model " + ToString(*u.model));
  if (u.reference_filter) add("reference_filter " + ToString(*u.reference_filter));
  return out.empty() ? "all" : out;
}

bool CheckDomain(const ParameterInfo& p, double v, std::string* error) {
  if (p.domain.Contains(v)) return true;  // the common case builds no text
  const std::string path(p.path);
  if (!CheckFinite(error, path, v)) return false;
  if (v != 0.0 && !std::isnormal(v))
    return Fail(error, path, v,
                "|" + std::string(p.name) +
                    "| >= " + FormatValue(std::numeric_limits<double>::min()) + " (subnormal)");
  return Fail(error, path, v, p.domain.Rule(p.name));
}

bool ValidateParameters(const ControllerConfig& c, std::string* error, std::optional<Part> part) {
  auto selected = [&](const ParameterInfo& p) {
    return (!part || p.part == *part) && AppliesTo(p, c);
  };
  for (const ParameterInfo& p : Table())
    if (selected(p) && !CheckDomain(p, p.Get(c), error)) return false;
  for (const ParameterInfo& p : Table()) {
    if (!selected(p) || p.greater_than.empty()) continue;
    const double other = ParameterNamed(p.greater_than).Get(c);
    if (!(p.Get(c) > other))
      return Fail(error, std::string(p.path), p.Get(c),
                  std::string(p.name) + " > " + std::string(p.greater_than) +
                      " (= " + FormatValue(other) + ")");
  }
  return true;
}

}  // namespace smctune
