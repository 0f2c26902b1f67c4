// The one verdict rule of every report (results/verdict_rule.hpp).
#include "results/verdict_rule.hpp"

#include <algorithm>
#include <cmath>

#include "core/math.hpp"

namespace smctune {

const std::vector<std::string>& VerdictDefaultMetrics() {
  static const std::vector<std::string> k = {"iae", "effort"};
  return k;
}

std::optional<bool> VerdictLimit::Within() const {
  if (!reading || !std::isfinite(*reading)) return std::nullopt;
  const double slack = source == "default" ? kVerdictDefaultTolerance : 0.0;
  return sense == ConstraintSense::kAtMost ? *reading <= limit * (1.0 + slack)
                                           : *reading >= limit * (1.0 - slack);
}

std::vector<VerdictLimit> VerdictLimits(const std::vector<std::string>& tuned,
                                        const std::vector<std::string>& user,
                                        const VerdictReader& read) {
  std::vector<VerdictLimit> out;
  std::vector<std::string> named;
  auto add = [&](const MetricConstraint& c, const std::string& text, const std::string& source) {
    named.push_back(c.metric);
    const std::optional<VerdictReading> r = read(c.metric);
    if (!r) return;
    VerdictLimit l;
    l.metric = c.metric;
    l.constraint = text;
    l.source = source;
    l.relative = c.relative_to_paper;
    l.sense = c.sense;
    l.limit = c.limit;
    l.reading = c.relative_to_paper ? r->ratio : r->value;
    out.push_back(std::move(l));
  };
  for (const std::string& t : tuned) add(ParseConstraint(t), t, "tuned");
  for (const std::string& t : user) add(ParseConstraint(t), t, "user");
  for (const std::string& m : VerdictDefaultMetrics())
    if (std::find(named.begin(), named.end(), m) == named.end()) {
      MetricConstraint c;
      c.metric = m;
      c.limit = 1.0;
      c.relative_to_paper = true;
      add(c, m + "<=1x", "default");
    }
  return out;
}

namespace {

std::string Figure(double v) { return FormatNumber("%.4g", v); }

// "p90 effort 18.65x the paper's (limit 1x)", "p90 u_max 164 (limit 50)".
std::string Exceeded(const VerdictLimit& l, const std::string& prefix) {
  const std::string op = l.sense == ConstraintSense::kAtMost ? "" : "at least ";
  if (l.relative)
    return prefix + l.metric + " " + Figure(*l.reading) + "x the paper's (limit " + op +
           Figure(l.limit) + "x)";
  return prefix + l.metric + " " + Figure(*l.reading) + " (limit " + op + Figure(l.limit) + ")";
}

}  // namespace

SetVerdict JudgeSet(VerdictPrimary primary, std::vector<VerdictLimit> limits,
                    const std::string& reading_prefix, const std::string& neutral) {
  SetVerdict v;
  std::string exceeded;
  for (const VerdictLimit& l : limits)
    if (l.Within() == false)
      exceeded += (exceeded.empty() ? "" : ", ") + Exceeded(l, reading_prefix);
  switch (primary) {
    case VerdictPrimary::kNoData:
      v.word = "no data";
      break;
    case VerdictPrimary::kWins:
      v.word = exceeded.empty() ? "better" : "trades";
      break;
    case VerdictPrimary::kLoses:
      v.word = "worse";
      break;
    case VerdictPrimary::kNeutral:
      v.word = exceeded.empty() ? neutral : "worse";
      break;
  }
  v.text = v.word + (exceeded.empty() || primary == VerdictPrimary::kNoData ? "" : ": " + exceeded);
  v.limits = std::move(limits);
  return v;
}

Json SetVerdictJson(const SetVerdict& v) {
  Json limits = Json::array();
  for (const VerdictLimit& l : v.limits) {
    const std::optional<bool> w = l.Within();
    limits.push_back(
        {{"metric", l.metric},
         {"constraint", l.constraint},
         {"source", l.source},
         {"relative", l.relative},
         {"limit", l.limit},
         {"reading", l.reading && std::isfinite(*l.reading) ? Json(*l.reading) : Json(nullptr)},
         {"within", w ? Json(*w) : Json(nullptr)}});
  }
  return {{"verdict", v.word}, {"text", v.text}, {"limits", limits}};
}

}  // namespace smctune
