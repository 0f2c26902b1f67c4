#include "objectives/cost.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/math.hpp"

namespace smctune {

namespace {
std::string Trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

bool ParseDouble(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

void CheckObjectiveMetric(const std::string& name, const std::string& where) {
  if (FindDesignMetric(name))
    throw InputError(where + ": " + name +
                     " is a design metric of the gains; it can be constrained (--constraint), "
                     "not minimised");
  if (!IsMetricName(name))
    throw InputError(where + ": metric \"" + name + "\" is not one of: " + MetricNameList());
}

void CheckConstraintMetric(const std::string& name, const std::string& where) {
  if (!IsMetricName(name) && !FindDesignMetric(name))
    throw InputError(where + ": metric \"" + name + "\" is not one of: " + MetricNameList() + ", " +
                     DesignMetricNameList());
}
}  // namespace

std::string MetricConstraint::ToString() const {
  return metric + (aggregate ? "@" + aggregate->ToString() : std::string()) +
         (sense == ConstraintSense::kAtLeast ? ">=" : "<=") + FormatValue(limit) +
         (relative_to_paper ? "x" : "");
}

double MetricConstraint::Violation(double m, double L) const {
  return sense == ConstraintSense::kAtLeast ? 1.0 - m / L : m / L - 1.0;
}

bool CostSpec::IsValid(std::string* error) const {
  if (terms.empty()) {
    if (error) *error = "objective has no terms";
    return false;
  }
  for (const CostTerm& t : terms)
    if (!CheckPositive(error, "objective weight of " + t.metric, t.weight)) return false;
  for (const MetricConstraint& c : constraints)
    if (!CheckPositive(error, "constraint limit of " + c.metric, c.limit)) return false;
  return true;
}

double CostSpec::WeightSum() const {
  double s = 0.0;
  for (const CostTerm& t : terms) s += t.weight;
  return s;
}

std::string CostSpec::ObjectiveString() const {
  std::string s;
  for (const CostTerm& t : terms)
    s += (s.empty() ? "" : ",") + t.metric + "=" + FormatValue(t.weight);
  return s;
}

std::vector<CostTerm> ParseObjective(const std::string& text) {
  std::vector<CostTerm> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item = Trim(item);
    if (item.empty()) continue;
    CostTerm t;
    const auto eq = item.find('=');
    t.metric = Trim(item.substr(0, eq));
    if (eq != std::string::npos) {
      const std::string w = Trim(item.substr(eq + 1));
      if (!ParseDouble(w, &t.weight) || !std::isfinite(t.weight) || !(t.weight > 0.0))
        throw InputError("--objective term \"" + item + "\": weight must be a finite number > 0");
    }
    CheckObjectiveMetric(t.metric, "--objective term \"" + item + "\"");
    for (const CostTerm& o : out)
      if (o.metric == t.metric) throw InputError("--objective names " + t.metric + " twice");
    out.push_back(t);
  }
  if (out.empty()) throw InputError("--objective \"" + text + "\" has no terms");
  return out;
}

MetricConstraint ParseConstraint(const std::string& text) {
  const std::string t = Trim(text);
  const std::string where = "--constraint \"" + text + "\"";
  const auto le = t.find("<="), ge = t.find(">=");
  if ((le == std::string::npos) == (ge == std::string::npos))
    throw InputError(where +
                     " must read METRIC<=LIMIT, METRIC>=LIMIT, METRIC<=FACTORx or "
                     "METRIC>=FACTORx");
  const auto op = le == std::string::npos ? ge : le;
  MetricConstraint c;
  c.sense = le == std::string::npos ? ConstraintSense::kAtLeast : ConstraintSense::kAtMost;
  c.metric = Trim(t.substr(0, op));
  if (const auto at = c.metric.find('@'); at != std::string::npos) {
    const std::string agg = Trim(c.metric.substr(at + 1));
    c.metric = Trim(c.metric.substr(0, at));
    try {
      c.aggregate = ParseAggregation(agg);
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
  }
  CheckConstraintMetric(c.metric, where);
  if (c.aggregate && c.design())
    throw InputError(where + ": a design metric is a property of the gains, not of a sample; " +
                     "it takes no @aggregate");
  std::string lim = Trim(t.substr(op + 2));
  if (!lim.empty() && (lim.back() == 'x' || lim.back() == 'X')) {
    c.relative_to_paper = true;
    lim.pop_back();
  }
  // L = 0 is refused for both senses (cost.hpp): every metric is >= 0.
  if (!ParseDouble(lim, &c.limit) || !std::isfinite(c.limit) || !(c.limit > 0.0))
    throw InputError(where + ": limit must be a finite number > 0");
  return c;
}

double ConstraintLimit(const MetricConstraint& c, const Metrics& paper, double duration) {
  return c.relative_to_paper ? c.limit * paper.Get(c.metric, duration) : c.limit;
}

ConstraintReading ReadConstraint(const MetricConstraint& c, const Metrics& m, const Metrics& paper,
                                 double duration) {
  ConstraintReading r;
  r.value = m.Get(c.metric, duration);
  r.limit = ConstraintLimit(c, paper, duration);
  r.g = c.Violation(r.value, r.limit);
  return r;
}

ConstraintReading ReadDesignConstraint(const MetricConstraint& c, const ControllerConfig& candidate,
                                       const ControllerConfig& paper, double ts) {
  const DesignMetricDef* d = c.design();
  if (!d) throw InputError("constraint " + c.ToString() + " is not on a design metric");
  const std::string where = "constraint " + c.ToString();
  RequireDesignMetric(*d, candidate, where);
  ConstraintReading r;
  r.value = *d->eval(candidate, ts);
  r.limit = c.limit;
  if (c.relative_to_paper) {
    RequireDesignMetric(*d, paper, where);
    r.limit *= *d->eval(paper, ts);
  }
  r.g = c.Violation(r.value, r.limit);
  return r;
}

double CompositeCost(const CostSpec& spec, const std::vector<Metrics>& m,
                     const std::vector<Metrics>& paper, const std::vector<double>& durations) {
  double j = 0.0;
  for (std::size_t s = 0; s < m.size(); ++s)
    for (const CostTerm& t : spec.terms)
      j += t.weight * m[s].Get(t.metric, durations[s]) / paper[s].Get(t.metric, durations[s]);
  return j / static_cast<double>(m.size());
}

}  // namespace smctune
