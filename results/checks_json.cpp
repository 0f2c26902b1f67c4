#include "results/checks_json.hpp"

#include <cmath>
#include <limits>

#include "core/integrator.hpp"
#include "core/math.hpp"

namespace smctune {

namespace {

Json Num(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
Json Pct(double fraction) { return Num(100.0 * fraction); }

const Json& Field(const Json& j, const char* key, const std::string& path) {
  if (!j.is_object()) throw InputError(path + " must be an object");
  if (!j.contains(key)) throw InputError(path + "." + key + " is missing");
  return j[key];
}

double NumberAt(const Json& j, const char* key, const std::string& path) {
  const Json& x = Field(j, key, path);
  if (x.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!x.is_number()) throw InputError(path + "." + key + " must be a number or null");
  return x.get<double>();
}

double PctAt(const Json& j, const char* key, const std::string& path) {
  return NumberAt(j, key, path) / 100.0;
}

bool BoolAt(const Json& j, const char* key, const std::string& path) {
  const Json& x = Field(j, key, path);
  if (!x.is_boolean()) throw InputError(path + "." + key + " must be true or false");
  return x.get<bool>();
}

std::string StringAt(const Json& j, const char* key, const std::string& path) {
  const Json& x = Field(j, key, path);
  if (!x.is_string()) throw InputError(path + "." + key + " must be a string");
  return x.get<std::string>();
}

const Json& ArrayAt(const Json& j, const char* key, const std::string& path) {
  const Json& x = Field(j, key, path);
  if (!x.is_array()) throw InputError(path + "." + key + " must be an array");
  return x;
}

}  // namespace

Json ToJson(const StiffnessReport& r) {
  Json j;
  j["pass"] = r.pass;
  j["applies"] = r.applies;
  j["rk4_step"] = Num(r.step);
  j["margin"] = Num(r.margin);
  j["limit"] = Num(r.limit);
  j["rk4_limit"] = kRk4RealStabilityLimit;
  j["observer_max_abs_lambda_h"] = Num(r.observer_lambda_h);
  j["differentiator_max_abs_lambda_h"] = Num(r.differentiator_lambda_h);
  return j;
}

StiffnessReport StiffnessFromJson(const Json& j, const std::string& path) {
  StiffnessReport r;
  r.pass = BoolAt(j, "pass", path);
  r.applies = BoolAt(j, "applies", path);
  r.step = NumberAt(j, "rk4_step", path);
  r.margin = NumberAt(j, "margin", path);
  r.limit = NumberAt(j, "limit", path);
  r.observer_lambda_h = NumberAt(j, "observer_max_abs_lambda_h", path);
  r.differentiator_lambda_h = NumberAt(j, "differentiator_max_abs_lambda_h", path);
  return r;
}

Json ToJson(const ValidityReport& r) {
  Json j;
  j["pass"] = r.pass;
  j["tolerance_pct"] = Pct(r.tolerance);
  j["max_rel_dev_pct"] = Pct(r.max_rel_dev);
  j["failure"] = r.failure;
  j["metrics"] = r.metrics;
  j["rk4_substeps_factor"] = kValidityRk4SubstepsFactor;
  j["dopri5_rtol"] = kValidityDopri5Rtol;
  j["dopri5_atol"] = kValidityDopri5Atol;
  Json e = Json::array();
  for (const ValidityEntry& x : r.entries)
    e.push_back({{"scenario", x.scenario},
                 {"integrator", x.integrator},
                 {"metric", x.metric},
                 {"reference", Num(x.reference)},
                 {"refined", Num(x.refined)},
                 {"rel_dev_pct", Pct(x.rel_dev)}});
  j["entries"] = e;
  return j;
}

ValidityReport ValidityFromJson(const Json& j, const std::string& path) {
  ValidityReport r;
  r.pass = BoolAt(j, "pass", path);
  r.tolerance = PctAt(j, "tolerance_pct", path);
  r.max_rel_dev = PctAt(j, "max_rel_dev_pct", path);
  r.failure = StringAt(j, "failure", path);
  const Json& m = ArrayAt(j, "metrics", path);
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (!m[i].is_string())
      throw InputError(path + ".metrics." + std::to_string(i) + " must be a string");
    r.metrics.push_back(m[i].get<std::string>());
  }
  const Json& e = ArrayAt(j, "entries", path);
  for (std::size_t i = 0; i < e.size(); ++i) {
    const std::string p = path + ".entries." + std::to_string(i);
    r.entries.push_back({StringAt(e[i], "scenario", p), StringAt(e[i], "integrator", p),
                         StringAt(e[i], "metric", p), NumberAt(e[i], "reference", p),
                         NumberAt(e[i], "refined", p), PctAt(e[i], "rel_dev_pct", p)});
  }
  return r;
}

Json ToJson(const JacobianReport& r) {
  return {{"max_spectral_radius", Num(r.max_radius)},
          {"at_t", Num(r.max_radius_t)},
          {"scenario", r.scenario},
          {"radius_times_h", Num(r.radius_times_h)},
          {"rk4_limit", kRk4RealStabilityLimit}};
}

JacobianReport JacobianFromJson(const Json& j, const std::string& path) {
  JacobianReport r;
  r.max_radius = NumberAt(j, "max_spectral_radius", path);
  r.max_radius_t = NumberAt(j, "at_t", path);
  r.scenario = StringAt(j, "scenario", path);
  r.radius_times_h = NumberAt(j, "radius_times_h", path);
  return r;
}

Json SensitivityToJson(const std::vector<SensitivityEntry>& entries) {
  Json a = Json::array();
  for (const SensitivityEntry& e : entries)
    a.push_back({{"scenario", e.scenario},
                 {"metric", e.metric},
                 {"value", Num(e.value)},
                 {"value_half_ts", Num(e.value_half_ts)},
                 {"rel_change_pct", Pct(e.rel_change)}});
  return a;
}

std::vector<SensitivityEntry> SensitivityFromJson(const Json& j, const std::string& path) {
  if (!j.is_array()) throw InputError(path + " must be an array");
  std::vector<SensitivityEntry> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string p = path + "." + std::to_string(i);
    out.push_back({StringAt(j[i], "scenario", p), StringAt(j[i], "metric", p),
                   NumberAt(j[i], "value", p), NumberAt(j[i], "value_half_ts", p),
                   PctAt(j[i], "rel_change_pct", p)});
  }
  return out;
}

}  // namespace smctune
