// The "reference" and "units" objects of a scenario (layout: results/json_io.hpp).
#include "results/scenario_parts_json.hpp"

#include <array>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/math.hpp"
#include "results/csv.hpp"

namespace smctune::json_detail {
namespace {

const std::vector<std::string> kUnitsKeys = {"x1", "x2", "u", "t", "x1_name", "x2_name", "u_name"};

/// The fields of SignalUnits by key of the "units" object.
template <class U>  // SignalUnits or const SignalUnits
auto* UnitField(U& u, const std::string& key) {
  if (key == "x1") return &u.x1_unit;
  if (key == "x2") return &u.x2_unit;
  if (key == "u") return &u.u_unit;
  if (key == "t") return &u.t_unit;
  if (key == "x1_name") return &u.x1_name;
  if (key == "x2_name") return &u.x2_name;
  if (key == "u_name") return &u.u_name;
  return static_cast<decltype(&u.x1_unit)>(nullptr);
}

// ---- reference ---------------------------------------------------------------------------

/// Reads a CSV of rows "t,x" (a first row that is not two numbers is a header).
std::vector<std::array<double, 2>> ReadReferenceTable(const std::string& path,
                                                      const std::string& field) {
  std::string text;
  try {
    text = ReadInputFile(path);
  } catch (const InputError& e) {
    Throw(field + ": " + e.what());
  }
  CsvReader csv(std::move(text), path);
  std::vector<std::array<double, 2>> points;
  std::vector<std::string> row;
  const auto number = [](const std::string& f, double* v) {
    char* end = nullptr;
    *v = std::strtod(f.c_str(), &end);
    while (end && (*end == ' ' || *end == '\t')) ++end;
    return !f.empty() && end && *end == '\0';
  };
  bool first = true;
  while (csv.Next(&row)) {
    double t = 0.0, x = 0.0;
    const bool ok = row.size() == 2 && number(row[0], &t) && number(row[1], &x);
    if (!ok && first) {  // a header
      first = false;
      continue;
    }
    first = false;
    if (!ok)
      Throw(path + " line " + std::to_string(csv.line()) +
            ": a row of a reference table is two numbers \"t,x\"");
    if (points.size() >= kMaxTablePoints)
      Throw(path + ": more than " + std::to_string(kMaxTablePoints) + " rows");
    points.push_back({t, x});
  }
  if (points.empty()) Throw(path + ": the reference table has no rows");
  return points;
}

}  // namespace

/// Reads "units" over base; x2's unit, when not given, follows a given x1 or t as x1/t.
SignalUnits UnitsFromJson(const Json& j, SignalUnits u) {
  const std::string path = "scenario.units";
  RequireObject(j, path);
  CheckKnownKeys(j, path, kUnitsKeys);
  for (const std::string& key : kUnitsKeys) {
    auto it = j.find(key);
    if (it == j.end()) continue;
    const std::string v = GetString(*it, path + "." + key);
    if (v.size() > kMaxUnitText)
      Throw(path + "." + key + " is " + std::to_string(v.size()) + " bytes long, at most " +
            std::to_string(kMaxUnitText));
    for (unsigned char c : v)
      if (c < 0x20 || c == 0x7f)
        Throw(path + "." + key + " holds a control character (byte " + std::to_string(c) + ")");
    if ((key == "x1_name" || key == "x2_name" || key == "u_name") && v.empty())
      Throw(path + "." + key + " is empty (a signal needs a name)");
    *UnitField(u, key) = v;
  }
  if (!j.contains("x2") && (j.contains("x1") || j.contains("t")))
    u.x2_unit = u.x1_unit.empty() ? std::string() : u.x1_unit + "/" + u.t_unit;
  return u;
}

Json UnitsToJson(const SignalUnits& u) {
  Json j = Json::object();
  for (const std::string& key : kUnitsKeys) j[key] = *UnitField(u, key);
  return j;
}

Json ReferenceToJson(const ReferenceSpec& r) {
  Json j = {{"type", ToString(r.kind)}};
  for (const ReferenceKey& k : kReferenceKeys) {
    if (!ReferenceKeyApplies(k.key, r.kind) || k.key == "file") continue;
    const std::string key(k.key);
    if (key == "value") j[key] = r.value;
    if (key == "time") j[key] = r.time;
    if (key == "size") j[key] = r.size;
    if (key == "slope") j[key] = r.slope;
    if (key == "sines") {
      j[key] = Json::array();
      for (const SineTerm& t : r.sines)
        j[key].push_back(
            {{"amplitude", t.amplitude}, {"frequency", t.frequency}, {"phase", t.phase}});
    }
    if (key == "points") {
      j[key] = Json::array();
      for (const auto& p : r.points) j[key].push_back(Json::array({p[0], p[1]}));
    }
    if (key == "expression") j[key] = r.expression;
    if (key == "dot" && !r.dot.empty()) j[key] = r.dot;
    if (key == "ddot" && !r.ddot.empty()) j[key] = r.ddot;
  }
  return j;
}

ReferenceSpec ReferenceFromJson(const Json& j, const std::string& dir) {
  const std::string path = "scenario.reference";
  RequireObject(j, path);
  std::vector<std::string> known = {"type"};
  for (const ReferenceKey& k : kReferenceKeys) known.emplace_back(k.key);
  CheckKnownKeys(j, path, known);
  ReferenceSpec r;
  if (auto t = j.find("type"); t != j.end()) {
    const std::string type = GetString(*t, path + ".type");
    try {
      r.kind = ReferenceKindFromString(type);
    } catch (const InputError& e) {
      Throw("scenario." + std::string(e.what()));  // "scenario.reference.type = ... is not ..."
    }
  }
  for (const ReferenceKey& k : kReferenceKeys)
    if (j.contains(k.key) && !ReferenceKeyApplies(k.key, r.kind))
      Throw(path + "." + std::string(k.key) + " does not apply to reference type " +
            ToString(r.kind));
  const auto need = [&](const char* key) {
    if (!j.contains(key))
      Throw(path + "." + key + " is missing (a " + ToString(r.kind) + " reference needs it)");
  };
  ReadNumber(j, path, "value", r.value);
  ReadNumber(j, path, "time", r.time);
  if (r.kind == ReferenceKind::kStep) need("size");
  ReadNumber(j, path, "size", r.size);
  if (r.kind == ReferenceKind::kRamp) need("slope");
  ReadNumber(j, path, "slope", r.slope);
  if (r.kind == ReferenceKind::kSine) need("sines");
  if (auto it = j.find("sines"); it != j.end()) {
    if (!it->is_array()) Throw(path + ".sines must be an array, got " + it->type_name());
    if (it->size() > kMaxSineTerms)
      Throw(path + ".sines has " + std::to_string(it->size()) + " terms, more than " +
            std::to_string(kMaxSineTerms));
    for (std::size_t i = 0; i < it->size(); ++i) {
      const std::string at = Index(path + ".sines", i);
      const Json& term = (*it)[i];
      RequireObject(term, at);
      CheckKnownKeys(term, at, {"amplitude", "frequency", "phase"});
      SineTerm st;
      if (!term.contains("amplitude")) Throw(at + ".amplitude is missing");
      if (!term.contains("frequency")) Throw(at + ".frequency is missing (Hz)");
      ReadNumber(term, at, "amplitude", st.amplitude);
      ReadNumber(term, at, "frequency", st.frequency);
      ReadNumber(term, at, "phase", st.phase);
      r.sines.push_back(st);
    }
  }
  if (r.kind == ReferenceKind::kTable) {
    if (j.contains("points") == j.contains("file"))
      Throw(path + ": a table reference takes points or file, exactly one of them");
    if (auto it = j.find("points"); it != j.end()) {
      if (!it->is_array()) Throw(path + ".points must be an array, got " + it->type_name());
      if (it->size() > kMaxTablePoints)
        Throw(path + ".points has " + std::to_string(it->size()) + " points, more than " +
              std::to_string(kMaxTablePoints));
      for (std::size_t i = 0; i < it->size(); ++i)
        r.points.push_back(GetPair((*it)[i], Index(path + ".points", i)));
    } else {
      const std::string file = GetString(j["file"], path + ".file");
      r.points = ReadReferenceTable(ResolveAgainst(dir, file), path + ".file");
    }
  }
  if (r.kind == ReferenceKind::kExpression) {
    need("expression");
    const auto text = [&](const char* key) {
      auto it = j.find(key);
      return it == j.end() ? std::string() : GetString(*it, path + "." + key);
    };
    r.SetExpression(text("expression"), text("dot"), text("ddot"), path);
  }
  std::string err;
  if (!r.IsValid(&err)) Throw("scenario." + err);
  return r;
}

}  // namespace smctune::json_detail
