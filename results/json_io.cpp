// Scenario JSON (layout: results/json_io.hpp). Gain sets: gain_set_json.cpp; files and --set:
// json_files.cpp; typed readers shared by the three: json_detail.hpp.
#include "results/json_io.hpp"

#include <string>
#include <vector>

#include "core/math.hpp"
#include "results/json_detail.hpp"

namespace smctune {
namespace {

using namespace json_detail;

// ---- scenario keys ---------------------------------------------------------------------------

const std::vector<std::string> kScenarioKeys = {"name",      "plant",    "disturbance",
                                                "x0",        "duration", "sample_time",
                                                "reference", "noise",    "metrics"};
const std::vector<std::string> kPlantKeys = {"type", "mc", "mp", "l", "g"};
const std::vector<std::string> kDisturbanceKeys = {"state_gain", "amplitude", "omega", "offset"};
const std::vector<std::string> kReferenceKeys = {"type", "value"};
const std::vector<std::string> kNoiseKeys = {"eta", "seed"};
const std::vector<std::string> kMetricsKeys = {"t0", "arrival_band"};

}  // namespace

// ---- scenarios -------------------------------------------------------------------------------

Json ScenarioToJson(const Scenario& s) {
  Json j;
  j["name"] = s.name;
  j["plant"] = {{"type", "inverted_pendulum"},
                {"mc", s.plant.mc},
                {"mp", s.plant.mp},
                {"l", s.plant.l},
                {"g", s.plant.g}};
  j["disturbance"] = {{"state_gain", s.disturbance.state_gain},
                      {"amplitude", s.disturbance.amplitude},
                      {"omega", s.disturbance.omega},
                      {"offset", s.disturbance.offset}};
  j["x0"] = Json::array({s.x0[0], s.x0[1]});
  j["duration"] = s.duration;
  j["sample_time"] = s.sample_time;
  if (s.reference.kind == ReferenceKind::kConstant)
    j["reference"] = {{"type", ToString(s.reference.kind)}, {"value", s.reference.value}};
  else
    j["reference"] = {{"type", ToString(s.reference.kind)}};
  j["noise"] = {{"eta", s.noise_eta}, {"seed", s.noise_seed}};
  j["metrics"] = {{"t0", s.metrics.t0}, {"arrival_band", s.metrics.arrival_band}};
  return j;
}

Scenario ScenarioFromJson(const Json& j) {
  const std::string root = "scenario";
  if (!j.is_object()) Throw(root + " must be a JSON object, got " + j.type_name());
  CheckKnownKeys(j, root, kScenarioKeys);

  Scenario s = BuiltinScenario("paper-4.1");
  s.name = "custom";
  if (auto it = j.find("name"); it != j.end()) s.name = GetString(*it, "scenario.name");

  if (auto it = j.find("plant"); it != j.end()) {
    const std::string path = "scenario.plant";
    RequireObject(*it, path);
    CheckKnownKeys(*it, path, kPlantKeys);
    if (auto t = it->find("type"); t != it->end()) {
      const std::string type = GetString(*t, path + ".type");
      if (type != "inverted_pendulum")
        Throw(path + ".type = \"" + type + "\" is not one of: inverted_pendulum");
    }
    ReadNumber(*it, path, "mc", s.plant.mc);
    ReadNumber(*it, path, "mp", s.plant.mp);
    ReadNumber(*it, path, "l", s.plant.l);
    ReadNumber(*it, path, "g", s.plant.g);
  }
  if (auto it = j.find("disturbance"); it != j.end()) {
    const std::string path = "scenario.disturbance";
    RequireObject(*it, path);
    CheckKnownKeys(*it, path, kDisturbanceKeys);
    ReadNumber(*it, path, "state_gain", s.disturbance.state_gain);
    ReadNumber(*it, path, "amplitude", s.disturbance.amplitude);
    ReadNumber(*it, path, "omega", s.disturbance.omega);
    ReadNumber(*it, path, "offset", s.disturbance.offset);
  }
  if (auto it = j.find("x0"); it != j.end()) s.x0 = GetPair(*it, "scenario.x0");
  ReadNumber(j, root, "duration", s.duration);
  ReadNumber(j, root, "sample_time", s.sample_time);
  if (auto it = j.find("reference"); it != j.end()) {
    const std::string path = "scenario.reference";
    RequireObject(*it, path);
    CheckKnownKeys(*it, path, kReferenceKeys);
    if (auto t = it->find("type"); t != it->end()) {
      const std::string type = GetString(*t, path + ".type");
      try {
        s.reference.kind = ReferenceKindFromString(type);
      } catch (const InputError& e) {
        Throw(root + "." + e.what());  // "scenario.reference.type = ... is not one of: ..."
      }
    }
    if (auto v = it->find("value"); v != it->end()) {
      if (s.reference.kind != ReferenceKind::kConstant)
        Throw(path + ".value does not apply to reference type " + ToString(s.reference.kind));
      s.reference.value = GetNumber(*v, path + ".value");
    }
    if (s.reference.kind != ReferenceKind::kConstant) s.reference.value = 0.0;
  }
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

  std::string err;
  if (!s.IsValid(&err)) Throw(err);
  return s;
}

}  // namespace smctune
