#include "tuner/parameter_space.hpp"

#include <algorithm>
#include <cmath>

#include "core/math.hpp"
#include "core/parameters.hpp"

namespace smctune {

namespace {

const ParameterInfo& Info(const std::string& canonical_name) {
  return ParameterNamed(canonical_name);
}

std::vector<std::string> AllNames() {
  std::vector<std::string> n;
  for (const ParameterInfo& p : GainParameters()) n.emplace_back(p.name);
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
  if (const ParameterInfo* p = FindParameter(name)) return std::string(p->name);
  throw InputError("parameter \"" + name + "\" is not one of: " + Join(AllNames()));
}

std::vector<std::string> ParameterSpace::ApplicableNames(const ControllerConfig& c) {
  std::vector<std::string> out;
  for (const ParameterInfo& p : GainParameters())
    if (AppliesTo(p, c)) out.emplace_back(p.name);
  return out;
}

std::vector<std::string> ParameterSpace::DefaultFree(const ControllerConfig& c) {
  std::vector<std::string> out;
  for (const ParameterInfo& p : GainParameters())
    if (p.tuning.free_by_default && AppliesTo(p, c)) out.emplace_back(p.name);
  return out;
}

FreeParameter ParameterSpace::DefaultBounds(const std::string& name) {
  const ParameterInfo& p = Info(Canonical(name));
  return {std::string(p.name), p.tuning.lo, p.tuning.hi, p.tuning.scale};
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
    // The searched coordinate's domain (the parameter table's rule), so no candidate breaks it.
    const ParameterInfo& info = Info(p.name);
    const bool offset = !info.greater_than.empty();
    const Domain dom = offset ? Domain::Positive() : info.domain;
    const std::string rule =
        dom.Rule(offset ? std::string(info.name) + " - " + std::string(info.greater_than)
                        : std::string(info.name));
    const bool lo_ok = dom.Contains(p.lo), hi_ok = dom.Contains(p.hi);
    if (std::isfinite(dom.lo) && std::isfinite(dom.hi) && !(lo_ok && hi_ok))
      throw InputError(b + " = " + FormatValue(p.lo) + ":" + FormatValue(p.hi) + " violates " +
                       rule);
    if (!lo_ok) throw InputError(b + ": lo = " + FormatValue(p.lo) + " violates " + rule);
    if (!hi_ok) throw InputError(b + ": hi = " + FormatValue(p.hi) + " violates " + rule);
    info_.push_back(&info);
  }
}

ControllerConfig ParameterSpace::Decode(const std::vector<double>& u) const {
  if (u.size() != free_.size())
    throw InputError("point has " + std::to_string(u.size()) + " coordinates, space has " +
                     std::to_string(free_.size()));
  std::vector<double> v(free_.size());
  for (std::size_t i = 0; i < free_.size(); ++i) v[i] = FromUnit(free_[i], u[i]);
  return WithSearched(v);
}

ControllerConfig ParameterSpace::WithSearched(const std::vector<double>& v) const {
  if (v.size() != free_.size())
    throw InputError("point has " + std::to_string(v.size()) + " values, space has " +
                     std::to_string(free_.size()));
  ControllerConfig c = base_;
  // Plain values first, then every "> other" entry as other + delta: delta from v when the
  // entry is free, else the base's delta (gamma follows a free q_over_p and stays above it).
  for (std::size_t i = 0; i < free_.size(); ++i)
    if (info_[i]->greater_than.empty()) info_[i]->Set(c, v[i]);
  for (const ParameterInfo& p : GainParameters()) {
    if (p.greater_than.empty() || !AppliesTo(p, base_)) continue;
    const ParameterInfo& other = ParameterNamed(p.greater_than);
    double delta = p.Get(base_) - other.Get(base_);
    for (std::size_t i = 0; i < free_.size(); ++i)
      if (info_[i] == &p) delta = v[i];
    p.Set(c, other.Get(c) + delta);
  }
  return c;
}

std::vector<double> ParameterSpace::Encode(const ControllerConfig& c) const {
  std::vector<double> u = Searched(c);
  for (std::size_t i = 0; i < free_.size(); ++i) u[i] = ToUnit(free_[i], u[i]);
  return u;
}

std::vector<double> ParameterSpace::Searched(const ControllerConfig& c) const {
  std::vector<double> v(free_.size());
  for (std::size_t i = 0; i < free_.size(); ++i) {
    const ParameterInfo& p = *info_[i];
    v[i] = p.greater_than.empty() ? p.Get(c) : p.Get(c) - ParameterNamed(p.greater_than).Get(c);
  }
  return v;
}

std::vector<double> ParameterSpace::Values(const ControllerConfig& c) const {
  std::vector<double> v(free_.size());
  for (std::size_t i = 0; i < free_.size(); ++i) v[i] = info_[i]->Get(c);
  return v;
}

}  // namespace smctune
