#include "results/json_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "core/math.hpp"

namespace smctune {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Throw(const std::string& message) { throw InputError(message); }

std::string ErrnoText(int err) { return std::generic_category().message(err); }

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) {
    if (!out.empty()) out += ", ";
    out += s;
  }
  return out;
}

std::string Child(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string Index(const std::string& parent, std::size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return s;
}

bool Contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// ---- typed readers: every message names the field path --------------------------------------

void RequireObject(const Json& j, const std::string& path) {
  if (!j.is_object()) Throw(path + " must be an object, got " + j.type_name());
}

/// Rejects keys of obj that are not in known ("<path.key> is not a known key (valid: ...)").
void CheckKnownKeys(const Json& obj, const std::string& path,
                    const std::vector<std::string>& known) {
  for (const auto& item : obj.items())
    if (!Contains(known, item.key()))
      Throw(Child(path, item.key()) + " is not a known key (valid: " + Join(known) + ")");
}

double GetNumber(const Json& v, const std::string& path) {
  if (!v.is_number()) Throw(path + " must be a number, got " + v.type_name());
  const double d = v.get<double>();
  if (!std::isfinite(d)) Throw(path + " = " + FormatValue(d) + " must be finite");
  return d;
}

std::string GetString(const Json& v, const std::string& path) {
  if (!v.is_string()) Throw(path + " must be a string, got " + v.type_name());
  return v.get<std::string>();
}

bool GetBool(const Json& v, const std::string& path) {
  if (!v.is_boolean()) Throw(path + " must be a boolean, got " + v.type_name());
  return v.get<bool>();
}

/// Overwrites out with obj[key] if present.
void ReadNumber(const Json& obj, const std::string& path, const char* key, double& out) {
  if (auto it = obj.find(key); it != obj.end()) out = GetNumber(*it, Child(path, key));
}

std::vector<double> GetNumberArray(const Json& v, const std::string& path) {
  if (!v.is_array()) Throw(path + " must be an array of numbers, got " + v.type_name());
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out.push_back(GetNumber(v[i], Index(path, i)));
  return out;
}

std::array<double, 2> GetPair(const Json& v, const std::string& path) {
  if (!v.is_array() || v.size() != 2)
    Throw(path + " must be an array of 2 numbers, got " +
          (v.is_array() ? "an array of " + std::to_string(v.size()) : std::string(v.type_name())));
  return {GetNumber(v[0], Index(path, 0)), GetNumber(v[1], Index(path, 1))};
}

std::uint64_t GetUnsigned64(const Json& v, const std::string& path) {
  if (v.is_number_unsigned()) return v.get<std::uint64_t>();
  if (v.is_number_integer()) {
    const std::int64_t i = v.get<std::int64_t>();
    if (i >= 0) return static_cast<std::uint64_t>(i);
    Throw(path + " = " + std::to_string(i) + " must be a non-negative integer");
  }
  if (v.is_number_float()) {
    // Accepts integral values that a double holds exactly (e.g. from --set noise.seed=7.0).
    const double d = v.get<double>();
    if (std::isfinite(d) && d >= 0.0 && d == std::floor(d) && d <= 9007199254740992.0)
      return static_cast<std::uint64_t>(d);
    Throw(path + " = " + FormatValue(d) + " must be a non-negative integer");
  }
  Throw(path + " must be a non-negative integer, got " + v.type_name());
}

// ---- structure names -------------------------------------------------------------------------

SurfaceKind SurfaceKindFromString(const std::string& s, const std::string& path) {
  if (s == "ntsm") return SurfaceKind::kNtsm;
  if (s == "nftsm") return SurfaceKind::kNftsm;
  Throw(path + " = \"" + s + "\" is not one of: ntsm, nftsm");
}

ReachingKind ReachingKindFromString(const std::string& s, const std::string& path) {
  if (s == "exponential") return ReachingKind::kExponential;
  if (s == "second_power") return ReachingKind::kSecondPower;
  Throw(path + " = \"" + s + "\" is not one of: exponential, second_power");
}

ModelKind ModelKindFromString(const std::string& s, const std::string& path) {
  if (s == "exact") return ModelKind::kExact;
  if (s == "rbf") return ModelKind::kRbf;
  Throw(path + " = \"" + s + "\" is not one of: exact, rbf");
}

// ---- gain-set keys ---------------------------------------------------------------------------

const std::vector<std::string> kGainSetKeys = {
    "controller", "structure", "reference_filter", "gains", "observer", "rbf", "differentiator"};
const std::vector<std::string> kStructureKeys = {"surface", "reaching_law", "model", "observer"};
const std::vector<std::string> kGainKeys = {"alpha1", "alpha2", "gamma", "q_over_p", "beta", "w",
                                            "rho",    "k3",     "k4",    "c2",       "c3",   "k"};
const std::vector<std::string> kNftsmKeys = {"alpha1", "alpha2", "gamma", "q_over_p"};
const std::vector<std::string> kNtsmKeys = {"q_over_p", "beta"};
const std::vector<std::string> kExponentialKeys = {"w", "rho"};
const std::vector<std::string> kSecondPowerKeys = {"k3", "k4", "c2", "c3"};
const std::vector<std::string> kObserverKeys = {"R", "a1", "a2", "b1", "b2", "model"};
const std::vector<std::string> kRbfKeys = {"centres", "widths", "w0", "v0", "r1", "r2", "b_floor"};
const std::vector<std::string> kDifferentiatorKeys = {"R", "a0", "a1", "a2", "a3", "b"};

const std::string kNoObserver = "without the observer (structure.observer = false)";

/// Why gains.<key> does not apply to c, or "" if it does.
std::string GainInapplicability(const ControllerConfig& c, const std::string& key) {
  const bool ntsm = c.surface.kind == SurfaceKind::kNtsm;
  const bool exponential = c.reaching.kind == ReachingKind::kExponential;
  if (Contains(kNftsmKeys, key) || Contains(kNtsmKeys, key)) {
    if (!Contains(ntsm ? kNtsmKeys : kNftsmKeys, key))
      return "to surface " + ToString(c.surface.kind);
    return "";
  }
  if (Contains(kExponentialKeys, key) || Contains(kSecondPowerKeys, key)) {
    if (!Contains(exponential ? kExponentialKeys : kSecondPowerKeys, key))
      return "to reaching_law " + ToString(c.reaching.kind);
    return "";
  }
  if (key == "k" && !c.use_observer) return kNoObserver;
  return "";
}

void ReadGains(const Json& g, ControllerConfig& c) {
  const std::string path = "gains";
  RequireObject(g, path);
  for (const auto& item : g.items()) {
    const std::string& key = item.key();
    if (!Contains(kGainKeys, key))
      Throw(Child(path, key) + " is not a known key (valid: " + Join(kGainKeys) + ")");
    const std::string why = GainInapplicability(c, key);
    if (!why.empty()) Throw(Child(path, key) + " does not apply " + why);
  }
  ReadNumber(g, path, "alpha1", c.surface.alpha1);
  ReadNumber(g, path, "alpha2", c.surface.alpha2);
  ReadNumber(g, path, "gamma", c.surface.gamma);
  ReadNumber(g, path, "q_over_p", c.surface.q_over_p);
  ReadNumber(g, path, "beta", c.surface.beta);
  ReadNumber(g, path, "w", c.reaching.w);
  ReadNumber(g, path, "rho", c.reaching.rho);
  ReadNumber(g, path, "k3", c.reaching.k3);
  ReadNumber(g, path, "k4", c.reaching.k4);
  ReadNumber(g, path, "c2", c.reaching.c2);
  ReadNumber(g, path, "c3", c.reaching.c3);
  ReadNumber(g, path, "k", c.k);
}

void ReadObserver(const Json& o, ObserverParams& p) {
  const std::string path = "observer";
  RequireObject(o, path);
  CheckKnownKeys(o, path, kObserverKeys);
  ReadNumber(o, path, "R", p.R);
  ReadNumber(o, path, "a1", p.a1);
  ReadNumber(o, path, "a2", p.a2);
  ReadNumber(o, path, "b1", p.b1);
  ReadNumber(o, path, "b2", p.b2);
  if (auto it = o.find("model"); it != o.end()) {
    const std::string s = GetString(*it, "observer.model");
    p.model = ObserverModelFromString(s);  // names observer.model
  }
}

void ReadRbf(const Json& r, RbfParams& p) {
  const std::string path = "rbf";
  RequireObject(r, path);
  CheckKnownKeys(r, path, kRbfKeys);
  if (auto it = r.find("centres"); it != r.end()) {
    const std::string cp = "rbf.centres";
    if (!it->is_array()) Throw(cp + " must be an array of [c1, c2] pairs, got " + it->type_name());
    std::vector<std::array<double, 2>> centres;
    centres.reserve(it->size());
    for (std::size_t i = 0; i < it->size(); ++i) centres.push_back(GetPair((*it)[i], Index(cp, i)));
    p.centres = std::move(centres);
  }
  if (auto it = r.find("widths"); it != r.end()) p.widths = GetNumberArray(*it, "rbf.widths");
  ReadNumber(r, path, "w0", p.w0);
  ReadNumber(r, path, "v0", p.v0);
  ReadNumber(r, path, "r1", p.r1);
  ReadNumber(r, path, "r2", p.r2);
  ReadNumber(r, path, "b_floor", p.b_floor);
}

void ReadDifferentiator(const Json& d, DifferentiatorParams& p) {
  const std::string path = "differentiator";
  RequireObject(d, path);
  CheckKnownKeys(d, path, kDifferentiatorKeys);
  ReadNumber(d, path, "R", p.R);
  ReadNumber(d, path, "a0", p.a0);
  ReadNumber(d, path, "a1", p.a1);
  ReadNumber(d, path, "a2", p.a2);
  ReadNumber(d, path, "a3", p.a3);
  ReadNumber(d, path, "b", p.b);
}

// ---- scenario keys ---------------------------------------------------------------------------

const std::vector<std::string> kScenarioKeys = {"name",      "plant",    "disturbance",
                                                "x0",        "duration", "sample_time",
                                                "reference", "noise",    "metrics"};
const std::vector<std::string> kPlantKeys = {"type", "mc", "mp", "l", "g"};
const std::vector<std::string> kDisturbanceKeys = {"state_gain", "amplitude", "omega", "offset"};
const std::vector<std::string> kReferenceKeys = {"type", "value"};
const std::vector<std::string> kNoiseKeys = {"eta", "seed"};
const std::vector<std::string> kMetricsKeys = {"t0", "arrival_band"};

// ---- --set helpers ---------------------------------------------------------------------------

/// Number (strtod over the whole text, so nan/inf too), else JSON, else the bare text.
Json ParseSetValue(const std::string& text, const std::string& assignment) {
  if (!text.empty()) {
    char* end = nullptr;
    const double d = std::strtod(text.c_str(), &end);
    if (end != text.c_str() && *end == '\0') {
      // Prefer nlohmann's reading when it accepts the text, so that integers stay integers
      // (noise.seed=7); it falls back to strtod for nan, inf, hex floats and overflow.
      try {
        Json parsed = Json::parse(text);
        if (parsed.is_number()) return parsed;
      } catch (const nlohmann::json::exception&) {
      }
      return Json(d);
    }
  }
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::parse_error&) {
    return Json(text);
  } catch (const nlohmann::json::exception& e) {
    Throw("--set " + assignment + ": cannot read the value: " + e.what());
  }
}

std::vector<std::string> KeysOf(const Json& obj) {
  std::vector<std::string> keys;
  for (const auto& item : obj.items()) keys.push_back(item.key());
  return keys;
}

std::atomic<unsigned long> g_temp_counter{0};

std::string UniqueSuffix() {
  return std::to_string(::getpid()) + "." + std::to_string(g_temp_counter.fetch_add(1));
}

}  // namespace

// ---- gain sets -------------------------------------------------------------------------------

Json GainSetToJson(const ControllerConfig& c) {
  Json j;
  j["controller"] = c.name;
  j["structure"] = {{"surface", ToString(c.surface.kind)},
                    {"reaching_law", ToString(c.reaching.kind)},
                    {"model", ToString(c.model)},
                    {"observer", c.use_observer}};
  j["reference_filter"] = ToString(c.reference_filter);

  Json g = Json::object();
  if (c.surface.kind == SurfaceKind::kNtsm) {
    g["q_over_p"] = c.surface.q_over_p;
    g["beta"] = c.surface.beta;
  } else {
    g["alpha1"] = c.surface.alpha1;
    g["alpha2"] = c.surface.alpha2;
    g["gamma"] = c.surface.gamma;
    g["q_over_p"] = c.surface.q_over_p;
  }
  if (c.reaching.kind == ReachingKind::kExponential) {
    g["w"] = c.reaching.w;
    g["rho"] = c.reaching.rho;
  } else {
    g["k3"] = c.reaching.k3;
    g["k4"] = c.reaching.k4;
    g["c2"] = c.reaching.c2;
    g["c3"] = c.reaching.c3;
  }
  if (c.use_observer) g["k"] = c.k;
  j["gains"] = std::move(g);

  if (c.use_observer) {
    j["observer"] = {{"R", c.observer.R},   {"a1", c.observer.a1},
                     {"a2", c.observer.a2}, {"b1", c.observer.b1},
                     {"b2", c.observer.b2}, {"model", ToString(c.observer.model)}};
  }
  if (c.model == ModelKind::kRbf) {
    Json centres = Json::array();
    for (const auto& cj : c.rbf.centres) centres.push_back(Json::array({cj[0], cj[1]}));
    Json widths = Json::array();
    for (double w : c.rbf.widths) widths.push_back(w);
    j["rbf"] = {{"centres", std::move(centres)},
                {"widths", std::move(widths)},
                {"w0", c.rbf.w0},
                {"v0", c.rbf.v0},
                {"r1", c.rbf.r1},
                {"r2", c.rbf.r2},
                {"b_floor", c.rbf.b_floor}};
  }
  if (c.reference_filter == ReferenceFilter::kAtd) {
    const DifferentiatorParams& d = c.differentiator;
    j["differentiator"] = {{"R", d.R},   {"a0", d.a0}, {"a1", d.a1},
                           {"a2", d.a2}, {"a3", d.a3}, {"b", d.b}};
  }
  return j;
}

ControllerConfig GainSetFromJson(const Json& j) {
  if (!j.is_object()) Throw(std::string("gain set must be a JSON object, got ") + j.type_name());
  CheckKnownKeys(j, "", kGainSetKeys);

  // 1. The preset the values start from.
  const auto ctrl = j.find("controller");
  if (ctrl == j.end())
    Throw(
        "controller is missing (a preset name: NTSM, NFTSM, SPNFTSM, RBFSPNFTSM, RBFDOSPNFTSM, "
        "or custom)");
  const std::string name = GetString(*ctrl, "controller");
  ControllerConfig c;
  if (Lower(name) == "custom") {
    c = PaperPreset(PaperController::kRbfdospnftsm);
    c.name = "custom";
  } else {
    PaperController which;
    try {
      which = PaperControllerFromString(name);
    } catch (const InputError&) {
      Throw("controller \"" + name +
            "\" is not one of: NTSM, NFTSM, SPNFTSM, RBFSPNFTSM, RBFDOSPNFTSM, custom");
    }
    c = PaperPreset(which);  // c.name is the canonical preset name
  }

  // 2. Structure overrides.
  if (auto it = j.find("structure"); it != j.end()) {
    RequireObject(*it, "structure");
    CheckKnownKeys(*it, "structure", kStructureKeys);
    if (auto s = it->find("surface"); s != it->end())
      c.surface.kind =
          SurfaceKindFromString(GetString(*s, "structure.surface"), "structure.surface");
    if (auto s = it->find("reaching_law"); s != it->end())
      c.reaching.kind =
          ReachingKindFromString(GetString(*s, "structure.reaching_law"), "structure.reaching_law");
    if (auto s = it->find("model"); s != it->end())
      c.model = ModelKindFromString(GetString(*s, "structure.model"), "structure.model");
    if (auto s = it->find("observer"); s != it->end())
      c.use_observer = GetBool(*s, "structure.observer");
  }
  if (auto it = j.find("reference_filter"); it != j.end())
    c.reference_filter = ReferenceFilterFromString(GetString(*it, "reference_filter"));

  // 3. Blocks, each only where the structure uses it.
  if (auto it = j.find("gains"); it != j.end()) ReadGains(*it, c);
  if (auto it = j.find("observer"); it != j.end()) {
    if (!c.use_observer) Throw("observer does not apply " + kNoObserver);
    ReadObserver(*it, c.observer);
  }
  if (auto it = j.find("rbf"); it != j.end()) {
    if (c.model != ModelKind::kRbf) Throw("rbf does not apply to model " + ToString(c.model));
    ReadRbf(*it, c.rbf);
  }
  if (auto it = j.find("differentiator"); it != j.end()) {
    if (c.reference_filter != ReferenceFilter::kAtd)
      Throw("differentiator does not apply to reference_filter " + ToString(c.reference_filter));
    ReadDifferentiator(*it, c.differentiator);
  }

  // 4. Domain constraints (SPEC section 9).
  std::string err;
  if (!c.IsValid(&err)) Throw(err);
  return c;
}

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

// ---- files -----------------------------------------------------------------------------------

namespace {

// Where a parse error happened, as a dotted path ("gains.k3"), for the message.
class PathTracker final : public nlohmann::json_sax<Json> {
 public:
  bool null() override { return Value(); }
  bool boolean(bool) override { return Value(); }
  bool number_integer(number_integer_t) override { return Value(); }
  bool number_unsigned(number_unsigned_t) override { return Value(); }
  bool number_float(number_float_t, const string_t&) override { return Value(); }
  bool string(string_t&) override { return Value(); }
  bool binary(binary_t&) override { return Value(); }
  bool start_object(std::size_t) override {
    Value();
    stack_.push_back({false, 0, ""});
    return true;
  }
  bool key(string_t& k) override {
    stack_.back().key = k;
    return true;
  }
  bool end_object() override { return Pop(); }
  bool start_array(std::size_t) override {
    Value();
    stack_.push_back({true, 0, ""});
    return true;
  }
  bool end_array() override { return Pop(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;
  }
  /// The path of the value being read when the parser stopped ("" at the top level).
  std::string Path() const {
    std::string p;
    for (std::size_t i = 0; i < stack_.size(); ++i) {
      const Level& l = stack_[i];
      if (l.array) {
        // An enclosing array counted the element being read; the innermost one has not yet
        // counted the element that failed to parse.
        const std::size_t index = i + 1 < stack_.size() ? l.index - 1 : l.index;
        p += "[" + std::to_string(index) + "]";
      } else if (!l.key.empty()) {
        p += (p.empty() ? "" : ".") + l.key;
      }
    }
    return p;
  }

 private:
  struct Level {
    bool array;
    std::size_t index;
    std::string key;
  };
  bool Value() {
    if (!stack_.empty() && stack_.back().array) ++stack_.back().index;
    return true;
  }
  bool Pop() {
    stack_.pop_back();
    return true;
  }
  std::vector<Level> stack_;
};

}  // namespace

void CheckJsonDepth(const std::string& text, const std::string& what) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        Throw(what + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

Json ParseJsonText(const std::string& text, const std::string& what) {
  CheckJsonDepth(text, what);
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // Drop nlohmann's "[json.exception.parse_error.101] " prefix; name the field if the
    // document got that far (e.g. a number that overflows a double).
    std::string why = e.what();
    if (!why.empty() && why.front() == '[') {
      if (auto close = why.find("] "); close != std::string::npos) why.erase(0, close + 2);
    }
    PathTracker tracker;
    Json::sax_parse(text, &tracker);
    const std::string at = tracker.Path();
    Throw(what + ": malformed JSON" + (at.empty() ? "" : " at " + at) + ": " + why);
  }
}

Json ReadJsonFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) Throw("cannot open " + path + ": " + ErrnoText(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const int err = errno;
    ::close(fd);
    // Directories, FIFOs, devices (/dev/zero) and sockets: none is an input file.
    Throw("cannot read " + path + ": " +
          (S_ISDIR(st.st_mode) ? ErrnoText(EISDIR)
           : st.st_mode        ? std::string("not a regular file")
                               : ErrnoText(err)));
  }
  if (st.st_size > kMaxInputFileBytes) {
    ::close(fd);
    Throw("cannot read " + path + ": " + std::to_string(st.st_size) + " bytes exceeds the " +
          std::to_string(kMaxInputFileBytes) + "-byte limit of an input file");
  }
  std::string text;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n > 0) {
      text.append(buf, static_cast<std::size_t>(n));
      if (static_cast<long long>(text.size()) > kMaxInputFileBytes) {
        ::close(fd);
        Throw("cannot read " + path + ": it grew past the " + std::to_string(kMaxInputFileBytes) +
              "-byte limit of an input file");
      }
    } else if (n == 0) {
      break;
    } else if (errno != EINTR) {
      const int err = errno;
      ::close(fd);
      Throw("cannot read " + path + ": " + ErrnoText(err));
    }
  }
  ::close(fd);
  return ParseJsonText(text, path);
}

void ApplySetOverride(Json& j, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos)
    Throw("--set \"" + assignment + "\": expected PATH=VALUE (e.g. gains.k3=50)");
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  if (path.empty()) Throw("--set \"" + assignment + "\": the path before '=' is empty");

  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }

  Json* cur = &j;
  std::string walked;  // the path so far, for messages
  for (const std::string& part : parts) {
    const std::string where = walked.empty() ? "the top level" : walked;
    if (part.empty()) Throw("--set " + path + ": empty path component");
    if (cur->is_object()) {
      auto it = cur->find(part);
      if (it == cur->end())
        Throw("--set " + path + ": no key " + part + " in " + where +
              " (valid: " + Join(KeysOf(*cur)) + ")");
      cur = &*it;
    } else if (cur->is_array()) {
      const bool digits = std::all_of(part.begin(), part.end(),
                                      [](unsigned char ch) { return std::isdigit(ch) != 0; });
      const std::size_t size = cur->size();
      if (!digits || part.size() > 18 || std::stoull(part) >= size)
        Throw("--set " + path + ": " + part + " is not an index of " + where + " (size " +
              std::to_string(size) + ")");
      cur = &(*cur)[static_cast<std::size_t>(std::stoull(part))];
    } else {
      Throw("--set " + path + ": " + where + " is a " + cur->type_name() + ", it has no key " +
            part);
    }
    walked = Child(walked, part);
  }

  if (cur->is_string()) {
    // A string field takes the text as it is (observer.model=true is "true", not a boolean),
    // unless the text is itself a JSON string literal.
    try {
      Json parsed = Json::parse(text);
      *cur = parsed.is_string() ? parsed : Json(text);
    } catch (const nlohmann::json::exception&) {
      *cur = text;
    }
    return;
  }
  *cur = ParseSetValue(text, assignment);
}

void EnsureOutputDir(const std::string& dir) {
  auto fail = [&](const std::string& why) {
    Throw("cannot write to output directory " + dir + ": " + why);
  };
  if (dir.empty()) fail("the path is empty");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) fail(ec.message());
  if (!fs::is_directory(dir, ec)) fail(ec ? ec.message() : "it is not a directory");

  const std::string probe = (fs::path(dir) / (".smctune-write-probe." + UniqueSuffix())).string();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) fail(ErrnoText(errno));
  const char byte = '\n';
  const bool wrote = ::write(fd, &byte, 1) == 1;
  const int write_err = errno;
  const bool closed = ::close(fd) == 0;
  const int close_err = errno;
  const bool removed = ::unlink(probe.c_str()) == 0;
  const int unlink_err = errno;
  if (!wrote) fail(ErrnoText(write_err));
  if (!closed) fail(ErrnoText(close_err));
  if (!removed) fail("cannot remove the probe file " + probe + ": " + ErrnoText(unlink_err));
}

void WriteFileAtomic(const std::string& path, const std::string& content) {
  if (path.empty()) Throw("cannot write file: the path is empty");
  // The counter keeps concurrent writers of one path in this process on separate temp files.
  const std::string tmp = path + ".tmp." + UniqueSuffix();
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    Throw("cannot write " + path + ": cannot create temporary file " + tmp + ": " +
          ErrnoText(errno));
  auto fail = [&](const std::string& what, int err) {
    ::unlink(tmp.c_str());
    Throw("cannot write " + path + ": " + what + ": " + ErrnoText(err));
  };
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      fail("writing " + tmp + " failed", err);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) fail("closing " + tmp + " failed", errno);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    ::unlink(tmp.c_str());
    Throw("cannot write " + path + ": renaming " + tmp + " failed: " + ec.message());
  }
}

}  // namespace smctune
