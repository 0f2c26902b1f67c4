// Gain-set JSON (layout: results/json_io.hpp). The scalar keys, their blocks, their
// applicability and their rules all come from the parameter table (core/parameters.hpp); this
// file adds the structure choices, observer.model and the RBF node arrays.
#include <string>
#include <vector>

#include "core/enum_names.hpp"
#include "core/math.hpp"
#include "core/parameters.hpp"
#include "results/json_detail.hpp"
#include "results/json_io.hpp"

namespace smctune {
namespace {

using namespace json_detail;

// ---- blocks ----------------------------------------------------------------------------------

const std::vector<std::string> kGainSetKeys = {"controller",  "structure",     "reference_filter",
                                               "realisation", "gains",         "observer",
                                               "rbf",         "differentiator"};
const std::vector<std::string> kStructureKeys = {"surface", "reaching_law", "model", "observer"};

/// A block of the gain set: the table entries whose path starts with its name, plus keys that
/// are not scalar gains (written before or after the table's keys).
struct Block {
  std::string name;
  std::vector<std::string> extra_before, extra_after;
};

const std::vector<Block>& Blocks() {
  static const std::vector<Block> b = {{"gains", {}, {}},
                                       {"observer", {}, {"model"}},
                                       {"rbf", {"centres", "widths"}, {}},
                                       {"differentiator", {}, {}}};
  return b;
}

std::vector<const ParameterInfo*> EntriesOf(const std::string& block) {
  std::vector<const ParameterInfo*> out;
  for (const ParameterInfo& p : GainParameters())
    if (p.Block() == block) out.push_back(&p);
  return out;
}

std::vector<std::string> KnownKeys(const Block& b) {
  std::vector<std::string> keys = b.extra_before;
  for (const ParameterInfo* p : EntriesOf(b.name)) keys.emplace_back(p->Key());
  keys.insert(keys.end(), b.extra_after.begin(), b.extra_after.end());
  return keys;
}

/// Why a whole block does not apply to c ("" if one of its entries applies; gains always do).
std::string BlockInapplicability(const Block& b, const ControllerConfig& c) {
  const std::vector<const ParameterInfo*> entries = EntriesOf(b.name);
  if (b.name == "gains" || entries.empty()) return "";
  for (const ParameterInfo* p : entries)
    if (AppliesTo(*p, c)) return "";
  return WhyNotApplicable(*entries.front(), c);
}

void ReadExtras(const Block& b, const Json& o, ControllerConfig& c) {
  if (b.name == "observer") {
    if (auto it = o.find("model"); it != o.end()) {
      const std::string s = GetString(*it, "observer.model");
      c.observer.model = ObserverModelFromString(s);  // names observer.model
    }
  } else if (b.name == "rbf") {
    if (auto it = o.find("centres"); it != o.end()) {
      const std::string cp = "rbf.centres";
      if (!it->is_array())
        Throw(cp + " must be an array of [c1, c2] pairs, got " + it->type_name());
      std::vector<std::array<double, 2>> centres;
      centres.reserve(it->size());
      for (std::size_t i = 0; i < it->size(); ++i)
        centres.push_back(GetPair((*it)[i], Index(cp, i)));
      c.rbf.centres = std::move(centres);
    }
    if (auto it = o.find("widths"); it != o.end()) c.rbf.widths = GetNumberArray(*it, "rbf.widths");
  }
}

void WriteExtras(const std::vector<std::string>& keys, const ControllerConfig& c, Json& o) {
  for (const std::string& k : keys) {
    if (k == "model") {
      o["model"] = ToString(c.observer.model);
    } else if (k == "centres") {
      Json centres = Json::array();
      for (const auto& cj : c.rbf.centres) centres.push_back(Json::array({cj[0], cj[1]}));
      o["centres"] = std::move(centres);
    } else if (k == "widths") {
      Json widths = Json::array();
      for (double w : c.rbf.widths) widths.push_back(w);
      o["widths"] = std::move(widths);
    }
  }
}

/// Reads one block: unknown keys, keys the structure does not use, then the values.
void ReadBlock(const Block& b, const Json& o, ControllerConfig& c) {
  if (const std::string why = BlockInapplicability(b, c); !why.empty())
    Throw(b.name + " does not apply " + why);
  RequireObject(o, b.name);
  CheckKnownKeys(o, b.name, KnownKeys(b));
  for (const ParameterInfo* p : EntriesOf(b.name)) {
    const auto it = o.find(std::string(p->Key()));
    if (it == o.end()) continue;
    const std::string path(p->path);
    if (const std::string why = WhyNotApplicable(*p, c); !why.empty())
      Throw(path + " does not apply " + why);
    p->Set(c, GetNumber(*it, path));
  }
  ReadExtras(b, o, c);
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
  // Written only when it is not the default, so that every continuous set keeps its JSON (and
  // its GainSetHash); absent reads as continuous.
  if (c.realisation != Realisation::kContinuous) j["realisation"] = ToString(c.realisation);
  for (const Block& b : Blocks()) {
    if (!BlockInapplicability(b, c).empty()) continue;
    Json o = Json::object();
    WriteExtras(b.extra_before, c, o);
    for (const ParameterInfo* p : EntriesOf(b.name))
      if (AppliesTo(*p, c)) o[std::string(p->Key())] = p->Get(c);
    WriteExtras(b.extra_after, c, o);
    j[b.name] = std::move(o);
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
      Throw("controller \"" + Excerpt(name) +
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
          FromString<SurfaceKind>(GetString(*s, "structure.surface"), "structure.surface");
    if (auto s = it->find("reaching_law"); s != it->end())
      c.reaching.kind = FromString<ReachingKind>(GetString(*s, "structure.reaching_law"),
                                                 "structure.reaching_law");
    if (auto s = it->find("model"); s != it->end())
      c.model = FromString<ModelKind>(GetString(*s, "structure.model"), "structure.model");
    if (auto s = it->find("observer"); s != it->end())
      c.use_observer = GetBool(*s, "structure.observer");
  }
  if (auto it = j.find("reference_filter"); it != j.end())
    c.reference_filter = ReferenceFilterFromString(GetString(*it, "reference_filter"));
  if (auto it = j.find("realisation"); it != j.end())
    c.realisation = RealisationFromString(GetString(*it, "realisation"));

  // 3. Blocks, each only where the structure uses it.
  for (const Block& b : Blocks())
    if (auto it = j.find(b.name); it != j.end()) ReadBlock(b, *it, c);

  // 4. Domain constraints (the parameter table, docs/spec.md section 13).
  std::string err;
  if (!c.IsValid(&err)) Throw(err);
  return c;
}

void ApplyGainSetOverride(Json& j, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string path = assignment.substr(0, eq);
  const ParameterInfo* p = eq == std::string::npos ? nullptr : FindParameter(path);
  if (p == nullptr || p->path != path) return ApplySetOverride(j, assignment);
  const std::string block(p->Block()), key(p->Key());
  const auto b = j.find(block);
  if (b != j.end() && b->is_object() && b->contains(key)) return ApplySetOverride(j, assignment);
  // The file leaves the value at the preset's, or its structure does not use it: say which.
  const ControllerConfig c = GainSetFromJson(j);
  if (const std::string why = WhyNotApplicable(*p, c); !why.empty())
    Throw("--set " + path + ": " + path + " does not apply " + why);
  Json trial = j;  // j stays unchanged on error
  trial[block][key] = p->Get(c);
  ApplySetOverride(trial, assignment);
  j = std::move(trial);
}

}  // namespace smctune
