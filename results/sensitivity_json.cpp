#include <algorithm>
#include <cmath>
#include <numeric>

#include "results/sensitivity_report.hpp"

namespace smctune {

namespace {

Json Num(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json ParametersJson(const SensitivityStudy& s) {
  Json a = Json::array();
  for (std::size_t i = 0; i < s.parameters.size(); ++i) {
    const SensitivityParameter& p = s.parameters[i];
    const LocalAxis& ax = s.local_design.axes[i];
    a.push_back({{"name", p.name},
                 {"value", p.value},
                 {"theta", p.searched},
                 {"offset", p.offset},
                 {"lo", p.lo},
                 {"hi", p.hi},
                 {"scale", ToString(p.scale)},
                 {"kind", ToString(ax.kind())},
                 {"range", ax.range},
                 {"stencil", ToString(s.local_design.stencils[i])}});
  }
  return a;
}

Json LocalJson(const SensitivityStudy& s) {
  Json entries = Json::array();
  for (std::size_t i = 0; i < s.parameters.size(); ++i)
    for (std::size_t o = 0; o < s.outputs.size(); ++o) {
      const LocalEntry& e = s.local.entries[i][o];
      const bool ok = e.outcome == LocalOutcome::kOk;
      entries.push_back({{"parameter", s.parameters[i].name},
                         {"output", s.outputs[o].label},
                         {"outcome", ToString(e.outcome)},
                         {"failure", ok ? Json(nullptr) : Json(e.failure)},
                         {"s_h", ok ? Num(e.s_h) : Json(nullptr)},
                         {"s_h2", ok ? Num(e.s_h2) : Json(nullptr)},
                         {"value", ok ? Num(e.s_h2) : Json(nullptr)},
                         {"error", ok ? Num(e.error) : Json(nullptr)}});
    }
  return {
      {"step", s.local_design.step}, {"half_step", s.local_design.step / 2}, {"entries", entries}};
}

Json MorrisJson(const SensitivityStudy& s) {
  if (!s.morris) return nullptr;
  const MorrisOptions& mo = s.morris_design->options;
  Json entries = Json::array();
  for (std::size_t i = 0; i < s.parameters.size(); ++i)
    for (std::size_t o = 0; o < s.outputs.size(); ++o) {
      const MorrisEntry& e = s.morris->entries[i][o];
      const MorrisEntry& l = s.morris_log->entries[i][o];
      const double base = s.local.base[o];
      const bool any = e.effects > 0, any_log = l.effects > 0;
      entries.push_back(
          {{"parameter", s.parameters[i].name},
           {"output", s.outputs[o].label},
           {"effects", e.effects},
           {"mu", any ? Num(e.mu) : Json(nullptr)},
           {"mu_star", any ? Num(e.mu_star) : Json(nullptr)},
           {"sigma", e.sigma ? Num(*e.sigma) : Json(nullptr)},
           {"mu_star_rel", any && base > 0.0 ? Num(e.mu_star / base) : Json(nullptr)},
           {"sigma_rel", e.sigma && base > 0.0 ? Num(*e.sigma / base) : Json(nullptr)},
           {"effects_log", l.effects},
           {"mu_log", any_log ? Num(l.mu) : Json(nullptr)},
           {"mu_star_log", any_log ? Num(l.mu_star) : Json(nullptr)},
           {"sigma_log", l.sigma ? Num(*l.sigma) : Json(nullptr)}});
    }
  return {{"trajectories", mo.trajectories},
          {"levels", mo.levels},
          {"delta", mo.delta()},
          {"seed", mo.seed},
          {"points", s.morris_design->points.size()},
          {"failed_points", s.morris->failed_points},
          {"failures", s.morris->failures},
          {"failure_counts", s.morris->failure_counts},
          {"entries", entries}};
}

// Parameter names of output o ordered by key (descending), entries without a key left out.
template <class Key>
Json Ranked(const SensitivityStudy& s, Key key) {
  std::vector<std::pair<double, std::size_t>> v;
  for (std::size_t i = 0; i < s.parameters.size(); ++i) {
    const double k = key(i);
    if (std::isfinite(k)) v.push_back({k, i});
  }
  std::stable_sort(v.begin(), v.end(), [](auto& a, auto& b) { return a.first > b.first; });
  Json names = Json::array();
  for (const auto& [k, i] : v) names.push_back(s.parameters[i].name);
  return names;
}

}  // namespace

Json SensitivityJson(const SensitivityStudy& s) {
  Json j;
  j["report"] = "smctune sensitivity";
  j["controller"] = s.controller;
  j["objectives"] = s.options.objectives;
  Json outs = Json::array();
  for (std::size_t o = 0; o < s.outputs.size(); ++o)
    outs.push_back({{"label", s.outputs[o].label},
                    {"group", s.outputs[o].group},
                    {"metric", s.outputs[o].metric},
                    {"base", s.local.base[o]}});
  j["outputs"] = outs;
  j["parameters"] = ParametersJson(s);
  j["local"] = LocalJson(s);
  j["morris"] = MorrisJson(s);
  Json ranking = Json::array();
  const double nan = std::nan("");
  for (std::size_t o = 0; o < s.outputs.size(); ++o) {
    Json r;
    r["output"] = s.outputs[o].label;
    r["local"] = Ranked(s, [&](std::size_t i) {
      const LocalEntry& e = s.local.entries[i][o];
      return e.outcome == LocalOutcome::kOk ? std::abs(e.s_h2) : nan;
    });
    r["morris"] = s.morris ? Ranked(s,
                                    [&](std::size_t i) {
                                      const MorrisEntry& e = s.morris_log->entries[i][o];
                                      return e.effects > 0 ? e.mu_star : nan;
                                    })
                           : Json(nullptr);
    ranking.push_back(r);
  }
  j["ranking"] = ranking;
  j["simulations"] = s.simulations;
  j["scenario_runs"] = s.scenario_runs;
  return j;
}

}  // namespace smctune
