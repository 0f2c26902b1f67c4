// Scenario JSON (layout: results/json_io.hpp); its reference and units objects:
// scenario_parts_json.cpp. Gain sets: gain_set_json.cpp; files and --set: json_files.cpp; typed
// readers shared by them: json_detail.hpp.
#include "results/json_io.hpp"

#include <limits>
#include <string>
#include <system_error>
#include <type_traits>
#include <unordered_map>
#include <variant>
#include <vector>

#include "core/math.hpp"
#include "results/json_detail.hpp"
#include "results/scenario_parts_json.hpp"

namespace smctune {
namespace {

using namespace json_detail;

// ---- scenario keys ---------------------------------------------------------------------------

const std::vector<std::string> kScenarioKeys = {
    "name",      "plant", "design_model", "disturbance", "x0",     "duration", "sample_time",
    "reference", "noise", "metrics",      "actuator",    "sensor", "units"};
const std::vector<std::string> kPlantKeys = {"type", "mc", "mp", "l", "g"};
const std::vector<std::string> kExpressionPlantKeys = {"type", "parameters", "f", "b", "valid"};
const std::vector<std::string> kDisturbanceKeys = {"state_gain", "amplitude", "omega", "offset",
                                                   "expression"};
const std::vector<std::string> kNoiseKeys = {"eta", "seed"};
const std::vector<std::string> kMetricsKeys = {"t0", "arrival_band"};
const std::vector<std::string> kActuatorKeys = {"u_limit", "rate_limit", "delay"};
const std::vector<std::string> kSensorKeys = {"noise", "resolution"};
const std::vector<std::string> kSensorNoiseKeys = {"type", "x1", "x2", "seed"};

}  // namespace

// ---- plants (scenario "plant" and "design_model") -------------------------------------------

Json PlantSpecToJson(const PlantSpec& spec) {
  return std::visit(
      [](const auto& p) -> Json {
        using T = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<T, InvertedPendulum::Params>) {
          return {
              {"type", "inverted_pendulum"}, {"mc", p.mc}, {"mp", p.mp}, {"l", p.l}, {"g", p.g}};
        } else {
          // Appended in order without a lookup per name (an ordered object's operator[]
          // searches linearly); a spec's names are distinct (ExpressionPlantSpec::IsValid).
          Json params = Json::object();
          auto& items = params.get_ref<Json::object_t&>();
          items.reserve(p.parameters.size());
          for (const auto& [name, value] : p.parameters) items.Container::emplace_back(name, value);
          Json j = {{"type", "expression"}, {"parameters", params}, {"f", p.f}, {"b", p.b}};
          if (!p.valid.empty()) j["valid"] = p.valid;
          return j;
        }
      },
      spec);
}

ExpressionPlantSpec ExpressionPlantFromJson(const Json& j, const std::string& path,
                                            const PlantSpec& base) {
  CheckKnownKeys(j, path, kExpressionPlantKeys);
  ExpressionPlantSpec e;
  if (const auto* b = std::get_if<ExpressionPlantSpec>(&base)) e = *b;
  if (auto it = j.find("parameters"); it != j.end()) {
    const std::string ppath = path + ".parameters";
    RequireObject(*it, ppath);
    // Overlay by name: replace a value or add one (indexed: linear in the number of names).
    std::unordered_map<std::string, std::size_t> at;
    for (std::size_t i = 0; i < e.parameters.size(); ++i) at.emplace(e.parameters[i].first, i);
    for (const auto& item : it->items()) {
      const double v = GetNumber(item.value(), Child(ppath, item.key()));
      if (auto p = at.find(item.key()); p != at.end()) {
        e.parameters[p->second].second = v;
      } else {
        at.emplace(item.key(), e.parameters.size());
        e.parameters.emplace_back(item.key(), v);
      }
    }
  }
  if (auto it = j.find("f"); it != j.end()) e.f = GetString(*it, path + ".f");
  if (auto it = j.find("b"); it != j.end()) e.b = GetString(*it, path + ".b");
  if (auto it = j.find("valid"); it != j.end()) e.valid = GetString(*it, path + ".valid");
  if (e.f.empty()) Throw(path + ".f is required for a plant of type expression");
  if (e.b.empty()) Throw(path + ".b is required for a plant of type expression");
  return e;
}

PlantSpec PlantSpecFromJson(const Json& j, const std::string& path, const PlantSpec& base) {
  RequireObject(j, path);
  std::string type = PlantTypeName(base);
  if (auto t = j.find("type"); t != j.end()) {
    type = GetString(*t, path + ".type");
    if (type != "inverted_pendulum" && type != "expression")
      Throw(path + ".type = \"" + type + "\" is not one of: inverted_pendulum, expression");
  }
  if (type == "expression") return ExpressionPlantFromJson(j, path, base);
  CheckKnownKeys(j, path, kPlantKeys);
  InvertedPendulum::Params p;
  if (const auto* b = std::get_if<InvertedPendulum::Params>(&base)) p = *b;
  ReadNumber(j, path, "mc", p.mc);
  ReadNumber(j, path, "mp", p.mp);
  ReadNumber(j, path, "l", p.l);
  ReadNumber(j, path, "g", p.g);
  return p;
}

// ---- scenarios -------------------------------------------------------------------------------

namespace {

/// A limit: null (no limit, stored as infinity) or a number; the validator checks > 0.
void ReadLimit(const Json& obj, const std::string& path, const char* key, double& out) {
  auto it = obj.find(key);
  if (it == obj.end()) return;
  out = it->is_null() ? std::numeric_limits<double>::infinity() : GetNumber(*it, Child(path, key));
}

Json LimitToJson(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

void ReadActuator(const Json& a, ActuatorSpec& spec) {
  const std::string path = "scenario.actuator";
  RequireObject(a, path);
  CheckKnownKeys(a, path, kActuatorKeys);
  ReadLimit(a, path, "u_limit", spec.u_limit);
  ReadLimit(a, path, "rate_limit", spec.rate_limit);
  if (auto it = a.find("delay"); it != a.end()) {
    const std::uint64_t n = GetUnsigned64(*it, path + ".delay");
    if (n > static_cast<std::uint64_t>(ActuatorSpec::kMaxDelay))
      Throw(path + ".delay = " + std::to_string(n) + " violates 0 <= delay <= " +
            std::to_string(ActuatorSpec::kMaxDelay) + " (whole control periods)");
    spec.delay = static_cast<long>(n);
  }
}

void ReadSensor(const Json& s, SensorSpec& spec) {
  const std::string path = "scenario.sensor";
  RequireObject(s, path);
  CheckKnownKeys(s, path, kSensorKeys);
  if (auto it = s.find("noise"); it != s.end()) {
    const std::string np = path + ".noise";
    RequireObject(*it, np);
    CheckKnownKeys(*it, np, kSensorNoiseKeys);
    if (auto t = it->find("type"); t != it->end())
      spec.noise.type = SensorNoiseKindFromString(GetString(*t, np + ".type"));
    ReadNumber(*it, np, "x1", spec.noise.x1);
    ReadNumber(*it, np, "x2", spec.noise.x2);
    if (auto seed = it->find("seed"); seed != it->end())
      spec.noise.seed = GetUnsigned64(*seed, np + ".seed");
  }
  ReadNumber(s, path, "resolution", spec.resolution);
}

}  // namespace

Json ScenarioToJson(const Scenario& s) {
  Json j;
  j["name"] = s.name;
  j["plant"] = PlantSpecToJson(s.plant);
  if (s.design_model) j["design_model"] = PlantSpecToJson(*s.design_model);
  j["disturbance"] = {{"state_gain", s.disturbance.state_gain},
                      {"amplitude", s.disturbance.amplitude},
                      {"omega", s.disturbance.omega},
                      {"offset", s.disturbance.offset}};
  if (s.disturbance.program) j["disturbance"]["expression"] = s.disturbance.expression;
  j["x0"] = Json::array({s.x0[0], s.x0[1]});
  j["duration"] = s.duration;
  j["sample_time"] = s.sample_time;
  j["reference"] = ReferenceToJson(s.reference);
  j["noise"] = {{"eta", s.noise_eta}, {"seed", s.noise_seed}};
  j["metrics"] = {{"t0", s.metrics.t0}, {"arrival_band", s.metrics.arrival_band}};
  // Every field always (null: no limit), so every path exists for --set and the samplers.
  j["actuator"] = {{"u_limit", LimitToJson(s.actuator.u_limit)},
                   {"rate_limit", LimitToJson(s.actuator.rate_limit)},
                   {"delay", s.actuator.delay}};
  j["sensor"] = {{"noise",
                  {{"type", ToString(s.sensor.noise.type)},
                   {"x1", s.sensor.noise.x1},
                   {"x2", s.sensor.noise.x2},
                   {"seed", s.sensor.noise.seed}}},
                 {"resolution", s.sensor.resolution}};
  j["units"] = UnitsToJson(s.units);
  return j;
}

SignalUnits SignalUnitsOf(const Json& scenario) {
  if (!scenario.is_object()) return SignalUnits::Pendulum();
  SignalUnits u = SignalUnits::Pendulum();
  if (auto p = scenario.find("plant");
      p != scenario.end() && p->is_object() && p->value("type", std::string()) == "expression")
    u = SignalUnits::Undeclared();
  if (auto it = scenario.find("units"); it != scenario.end()) u = UnitsFromJson(*it, u);
  return u;
}

Scenario ScenarioFromJson(const Json& j, const std::string& dir) {
  const std::string root = "scenario";
  if (!j.is_object()) Throw(root + " must be a JSON object, got " + j.type_name());
  CheckKnownKeys(j, root, kScenarioKeys);

  Scenario s = BuiltinScenario("paper-4.1");
  s.name = "custom";
  if (auto it = j.find("name"); it != j.end()) s.name = GetName(*it, "scenario.name");

  if (auto it = j.find("plant"); it != j.end())
    s.plant = PlantSpecFromJson(*it, "scenario.plant", s.plant);
  if (auto it = j.find("design_model"); it != j.end())
    s.design_model = PlantSpecFromJson(*it, "scenario.design_model", s.plant);
  // An expression plant takes no pendulum default: no disturbance but the one given (read over
  // zero), and x0 = 0 unless given.
  if (std::holds_alternative<ExpressionPlantSpec>(s.plant)) {
    s.disturbance = Disturbance::None();
    s.x0 = {0.0, 0.0};
    s.units = SignalUnits::Undeclared();
  }
  if (auto it = j.find("units"); it != j.end()) s.units = UnitsFromJson(*it, s.units);
  if (auto it = j.find("disturbance"); it != j.end()) {
    const std::string path = "scenario.disturbance";
    RequireObject(*it, path);
    CheckKnownKeys(*it, path, kDisturbanceKeys);
    // With an expression, the parametric parts are what the file gives (zero otherwise): the
    // expression is the disturbance, not an addition to a default the user never wrote.
    const auto e = it->find("expression");
    if (e != it->end()) s.disturbance = Disturbance::None();
    ReadNumber(*it, path, "state_gain", s.disturbance.state_gain);
    ReadNumber(*it, path, "amplitude", s.disturbance.amplitude);
    ReadNumber(*it, path, "omega", s.disturbance.omega);
    ReadNumber(*it, path, "offset", s.disturbance.offset);
    if (e != it->end()) s.disturbance.SetExpression(GetString(*e, path + ".expression"), path);
  }
  if (auto it = j.find("x0"); it != j.end()) s.x0 = GetPair(*it, "scenario.x0");
  ReadNumber(j, root, "duration", s.duration);
  ReadNumber(j, root, "sample_time", s.sample_time);
  if (auto it = j.find("reference"); it != j.end()) s.reference = ReferenceFromJson(*it, dir);
  if (auto it = j.find("noise"); it != j.end()) {
    const std::string path = "scenario.noise";
    RequireObject(*it, path);
    CheckKnownKeys(*it, path, kNoiseKeys);
    ReadNumber(*it, path, "eta", s.noise_eta);
    if (auto seed = it->find("seed"); seed != it->end())
      s.noise_seed = GetUnsigned64(*seed, path + ".seed");
  }
  if (auto it = j.find("metrics"); it != j.end()) {
    const std::string path = "scenario.metrics";
    RequireObject(*it, path);
    CheckKnownKeys(*it, path, kMetricsKeys);
    ReadNumber(*it, path, "t0", s.metrics.t0);
    ReadNumber(*it, path, "arrival_band", s.metrics.arrival_band);
  }
  if (auto it = j.find("actuator"); it != j.end()) ReadActuator(*it, s.actuator);
  if (auto it = j.find("sensor"); it != j.end()) ReadSensor(*it, s.sensor);

  std::string err;
  if (!s.IsValid(&err)) Throw(err);
  return s;
}

}  // namespace smctune
