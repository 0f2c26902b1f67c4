#include "core/parameters.hpp"

#include "core/parameter_table.hpp"

#include <cmath>
#include <cstdlib>
#include <vector>

#include "core/math.hpp"

namespace smctune {

std::string ToString(Scale s) { return s == Scale::kLinear ? "linear" : "log"; }

namespace {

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

std::span<const ParameterInfo> GainParameters() { return kParameterTable; }

GainArray GainsOf(const ControllerConfig& c) {
  GainArray g;
  for (std::size_t i = 0; i < kNumGains; ++i) g[i] = kParameterTable[i].Get(c);
  return g;
}

const ParameterInfo* FindParameter(std::string_view name_or_path) {
  for (const ParameterInfo& p : kParameterTable)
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
  for (const ParameterInfo& p : kParameterTable)
    if (selected(p) && !CheckDomain(p, p.Get(c), error)) return false;
  for (const ParameterInfo& p : kParameterTable) {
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
