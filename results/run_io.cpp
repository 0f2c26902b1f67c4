#include "results/run_io.hpp"

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <sstream>

#include "core/math.hpp"
#include "results/json_detail.hpp"

#include "smctune_git_version.h"  // generated at build time by results/git_version.cmake

namespace smctune {

std::string SmctuneVersion() { return SMCTUNE_VERSION; }
std::string SmctuneGitCommit() { return SMCTUNE_GIT_COMMIT; }

Json ProvenanceJson() {
  Json j;
  j["version"] = SmctuneVersion();
  j["git_commit"] = SmctuneGitCommit();
  return j;
}

Json MetricsToJson(const Metrics& m) {
  Json j;
  for (const MetricDef& d : kMetricTable) {
    const std::optional<double> v = m.Value(d.id);
    if (d.needs_observer && !v) continue;      // no observer: no key
    j[d.name] = v ? Json(*v) : Json(nullptr);  // a time that never came: null
  }
  j["samples"] = m.samples;
  return j;
}

Json SimOptionsToJson(const SimOptions& o) {
  Json j;
  j["integrator"] = ToString(o.integrator.kind);
  if (o.integrator.kind == IntegratorKind::kRk4) {
    j["substeps"] = o.integrator.substeps;
  } else {
    j["rtol"] = o.integrator.rtol;
    j["atol"] = o.integrator.atol;
    j["h_min"] = o.integrator.h_min;
  }
  j["fail_on_saturation"] = o.fail_on_saturation;
  j["fail_on_b_floor"] = o.fail_on_b_floor;
  return j;
}

Json SimResultToJson(const SimResult& r) {
  Json j;
  j["outcome"] = ToString(r.outcome);
  j["message"] = r.message;
  j["t_end"] = r.t_end;
  j["control_steps"] = r.control_steps;
  j["b_floor_hits"] = r.b_floor_hits;
  j["saturated_steps"] = r.saturated_steps;
  Json is;
  is["accepted"] = r.integrator.accepted;
  is["rejected"] = r.integrator.rejected;
  is["rhs_evals"] = r.integrator.rhs_evals;
  is["h_smallest"] =
      std::isfinite(r.integrator.h_smallest) ? Json(r.integrator.h_smallest) : Json(nullptr);
  is["h_largest"] = r.integrator.h_largest;
  j["integrator_stats"] = is;
  if (r.jacobian_probes > 0) {
    j["max_jacobian_radius"] = r.max_jacobian_radius;
    j["max_jacobian_radius_t"] = r.max_jacobian_radius_t;
  }
  return j;
}

Json RunSummaryJson(const ControllerConfig& c, const Scenario& sc, const SimOptions& o,
                    const Evaluation& ev) {
  Json j;
  j["smctune"] = ProvenanceJson();
  j["scenario"] = ScenarioToJson(sc);
  // The resolved design model (scenario.design_model, or the plant when absent), so a summary
  // states what the controller's model parts used without the reader applying the default.
  j["design_model"] = PlantSpecToJson(sc.DesignModelSpec());
  j["gain_set"] = GainSetToJson(c);
  j["simulation"] = SimOptionsToJson(o);
  j["result"] = SimResultToJson(ev.sim);
  j["metrics"] = MetricsToJson(ev.metrics);
  return j;
}

const std::vector<std::string>& RunSummaryKeys() {
  static const std::vector<std::string> k = {"smctune",  "scenario",       "design_model",
                                             "gain_set", "simulation",     "result",
                                             "metrics",  "ensemble_sample"};
  return k;
}

std::string TrajectoryCsv(const std::vector<Sample>& samples) {
  std::string out =
      "t,x1,x2,r,v,xd,xd_dot,xd_ddot,e1,e2,u,s,d,d_hat,f_hat,b_hat,x1_meas,x2_meas,u_cmd\n";
  out.reserve(out.size() + samples.size() * 360);
  char buf[32];
  for (const Sample& s : samples) {
    // Shortest round-trip form (std::to_chars): a replay reads back the doubles the controller
    // saw and computed (results/c_export.hpp).
    const double row[] = {s.t,       s.x1,    s.x2,      s.r,       s.v,    s.xd, s.xd_dot,
                          s.xd_ddot, s.e1,    s.e2,      s.u,       s.s,    s.d,  s.d_hat,
                          s.f_hat,   s.b_hat, s.x1_meas, s.x2_meas, s.u_cmd};
    for (std::size_t i = 0; i < std::size(row); ++i) {
      const auto r = std::to_chars(buf, buf + sizeof buf, row[i]);
      out.append(buf, r.ptr);
      out += i + 1 < std::size(row) ? ',' : '\n';
    }
  }
  return out;
}

ControllerConfig LoadGainSetFile(const std::string& path) {
  Json j = ReadJsonFile(path);
  try {
    if (j.is_object() && j.contains("gain_set") && !j.contains("controller")) {
      json_detail::CheckKnownKeys(j, "", RunSummaryKeys());  // a summary: no stray keys
      return GainSetFromJson(j["gain_set"]);
    }
    if (j.is_object()) j.erase(kGainSetAnnotationKey);
    return GainSetFromJson(j);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

Scenario LoadScenario(const std::string& name_or_path) {
  for (const auto& n : BuiltinScenarioNames())
    if (n == name_or_path) return BuiltinScenario(n);
  if (!std::filesystem::exists(name_or_path))
    throw InputError("scenario \"" + name_or_path +
                     "\" is neither a built-in (paper-4.1, paper-4.2) nor an existing file");
  Json j = ReadJsonFile(name_or_path);
  const std::string dir = std::filesystem::path(name_or_path).parent_path().string();
  try {
    if (j.is_object() && j.contains("scenario") && j["scenario"].is_object()) {
      json_detail::CheckKnownKeys(j, "", RunSummaryKeys());  // a summary: no stray keys
      return ScenarioFromJson(j["scenario"], dir);
    }
    return ScenarioFromJson(j, dir);
  } catch (const InputError& e) {
    throw InputError(name_or_path + ": " + e.what());
  }
}

}  // namespace smctune
