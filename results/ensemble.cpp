#include "results/ensemble.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

#include "core/math.hpp"
#include "results/run_io.hpp"

namespace smctune {
namespace {

[[noreturn]] void Throw(const std::string& message) { throw InputError(message); }

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Where(const std::string& path) { return "uncertain." + path; }

std::vector<std::string> SplitPath(const std::string& path) {
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

/// The JSON pointer of a dotted path ("x0.0" -> "/x0/0").
Json::json_pointer Pointer(const std::string& path) {
  std::string text;
  for (std::string part : SplitPath(path)) {
    std::string escaped;
    for (char ch : part) escaped += ch == '~' ? "~0" : ch == '/' ? "~1" : std::string(1, ch);
    text += "/" + escaped;
  }
  return Json::json_pointer(text);
}

/// Checks that path names a leaf of base; the message lists the keys where the walk stopped.
void RequireLeaf(const Json& base, const std::string& path) {
  const Json* cur = &base;
  std::string walked;
  for (const std::string& part : SplitPath(path)) {
    const std::string where = walked.empty() ? "the base scenario" : walked;
    const Json* next = nullptr;
    if (cur->is_object()) {
      if (auto it = cur->find(part); it != cur->end()) next = &*it;
    } else if (cur->is_array()) {
      const bool digits = !part.empty() && part.size() < 10 &&
                          std::all_of(part.begin(), part.end(),
                                      [](unsigned char c) { return std::isdigit(c) != 0; });
      if (digits && std::stoul(part) < cur->size()) next = &(*cur)[std::stoul(part)];
    }
    if (!next) {
      std::string have;
      if (cur->is_object())
        for (const auto& item : cur->items()) have += (have.empty() ? "" : ", ") + item.key();
      else if (cur->is_array())
        have = "indices 0.." + std::to_string(cur->size() - 1);
      else
        have = std::string("nothing: it is a ") + cur->type_name();
      Throw(Where(path) + ": the base scenario has no field " + path + " (" + where +
            " has: " + have + ")");
    }
    cur = next;
    walked = walked.empty() ? part : walked + "." + part;
  }
  if (cur->is_object() || cur->is_array())
    Throw(Where(path) + ": " + path + " is an " + cur->type_name() +
          " in the base scenario; name one of its fields");
}

double Number(const Json& spec, const std::string& key, const std::string& where) {
  const auto it = spec.find(key);
  if (it == spec.end()) Throw(where + "." + key + " is missing");
  if (!it->is_number()) Throw(where + "." + key + " must be a number, got " + it->type_name());
  const double v = it->get<double>();
  if (!std::isfinite(v)) Throw(where + "." + key + " = " + FormatValue(v) + " must be finite");
  return v;
}

std::int64_t Integer(const Json& spec, const std::string& key, const std::string& where) {
  const double v = Number(spec, key, where);
  if (v != std::floor(v) || std::abs(v) > 9007199254740992.0)
    Throw(where + "." + key + " = " + FormatValue(v) + " must be an integer");
  return static_cast<std::int64_t>(v);
}

void CheckKeys(const Json& spec, const std::string& where, const std::vector<std::string>& known) {
  for (const auto& item : spec.items())
    if (std::find(known.begin(), known.end(), item.key()) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      Throw(where + "." + item.key() + " is not a key of " + spec["dist"].get<std::string>() +
            " (valid: " + list + ")");
    }
}

void CheckOrder(double low, double high, const std::string& where, bool strict) {
  if (strict ? !(low < high) : !(low <= high))
    Throw(where + ".low = " + FormatValue(low) + " and high = " + FormatValue(high) +
          " violate low " + (strict ? "<" : "<=") + " high");
}

Distribution ParseDistribution(const Json& spec, const std::string& where) {
  if (!spec.is_object()) Throw(where + " must be an object, got " + spec.type_name());
  const auto dist = spec.find("dist");
  if (dist == spec.end() || !dist->is_string())
    Throw(where + ".dist must be one of: " + EnumNameList<DistKind>());
  Distribution d;
  d.kind = FromString<DistKind>(dist->get<std::string>(), where + ".dist");
  if (d.kind == DistKind::kUniform || d.kind == DistKind::kLogUniform) {
    CheckKeys(spec, where, {"dist", "low", "high"});
    d.low = Number(spec, "low", where);
    d.high = Number(spec, "high", where);
    if (d.kind == DistKind::kLogUniform && !(d.low > 0.0))
      Throw(where + ".low = " + FormatValue(d.low) + " violates low > 0 (loguniform)");
    CheckOrder(d.low, d.high, where, false);
  } else if (d.kind == DistKind::kNormal) {
    CheckKeys(spec, where, {"dist", "mean", "sd", "low", "high"});
    d.mean = Number(spec, "mean", where);
    d.sd = Number(spec, "sd", where);
    if (!(d.sd > 0.0)) Throw(where + ".sd = " + FormatValue(d.sd) + " violates sd > 0");
    d.low = spec.contains("low") ? Number(spec, "low", where) : -kInf;
    d.high = spec.contains("high") ? Number(spec, "high", where) : kInf;
    CheckOrder(d.low, d.high, where, true);
    const double a = (d.low - d.mean) / d.sd, b = (d.high - d.mean) / d.sd;
    const double mass = a >= -b ? StandardNormalCdf(-a) - StandardNormalCdf(-b)
                                : StandardNormalCdf(b) - StandardNormalCdf(a);
    if (!(mass > 0.0))
      Throw(where + ": [low, high] = [" + FormatValue(d.low) + ", " + FormatValue(d.high) +
            "] has no probability under the normal (mean " + FormatValue(d.mean) + ", sd " +
            FormatValue(d.sd) + ")");
  } else if (d.kind == DistKind::kInteger) {
    CheckKeys(spec, where, {"dist", "low", "high"});
    d.ilow = Integer(spec, "low", where);
    d.ihigh = Integer(spec, "high", where);
    d.low = static_cast<double>(d.ilow);
    d.high = static_cast<double>(d.ihigh);
    CheckOrder(d.low, d.high, where, false);
  } else if (d.kind == DistKind::kChoice) {
    CheckKeys(spec, where, {"dist", "values"});
    const auto v = spec.find("values");
    if (v == spec.end() || !v->is_array() || v->empty())
      Throw(where + ".values must be a non-empty array");
    d.values.assign(v->begin(), v->end());
  } else {
    CheckKeys(spec, where, {"dist"});
  }
  return d;
}

/// The values the read-time domain check tries, each with a word for the message.
std::vector<std::pair<Json, std::string>> ProbeValues(const Distribution& d) {
  switch (d.kind) {
    case DistKind::kUniform:
    case DistKind::kLogUniform:
      return {
          {Json(d.low), "low"}, {Json(0.5 * (d.low + d.high)), "midpoint"}, {Json(d.high), "high"}};
    case DistKind::kNormal: {
      const double lo = std::isfinite(d.low) ? d.low : d.mean - 40.0 * d.sd;
      const double hi = std::isfinite(d.high) ? d.high : d.mean + 40.0 * d.sd;
      return {{Json(lo), std::isfinite(d.low) ? "low" : "mean - 40 sd (unclipped normal)"},
              {Json(std::clamp(d.mean, lo, hi)), "mean"},
              {Json(hi), std::isfinite(d.high) ? "high" : "mean + 40 sd (unclipped normal)"}};
    }
    case DistKind::kInteger:
      return {{Json(d.ilow), "low"},
              {Json(d.ilow + (d.ihigh - d.ilow) / 2), "midpoint"},
              {Json(d.ihigh), "high"}};
    case DistKind::kChoice: {
      std::vector<std::pair<Json, std::string>> out;
      for (std::size_t i = 0; i < d.values.size(); ++i)
        out.push_back({d.values[i], "values[" + std::to_string(i) + "]"});
      return out;
    }
    case DistKind::kSeed:
      return {{Json(std::uint64_t{0}), "0"},
              {Json(std::numeric_limits<std::uint64_t>::max()), "2^64 - 1"}};
  }
  return {};
}

std::string Show(const Json& v) {
  return v.is_number_float() ? FormatValue(v.get<double>()) : v.dump();
}

}  // namespace

Ensemble EnsembleFromJson(const Json& j, const std::string& dir) {
  if (!j.is_object()) Throw(std::string("ensemble must be a JSON object, got ") + j.type_name());
  for (const auto& item : j.items())
    if (item.key() != "base" && item.key() != "uncertain" && item.key() != "seed")
      Throw(item.key() + " is not a known key of an ensemble (valid: base, uncertain, seed)");
  Ensemble e;
  const auto base = j.find("base");
  if (base == j.end()) Throw("base is missing (a scenario name, file or object)");
  Scenario sc;
  if (base->is_string()) {
    const std::string name = base->get<std::string>();
    const auto& builtins = BuiltinScenarioNames();
    const bool builtin = std::find(builtins.begin(), builtins.end(), name) != builtins.end();
    sc = LoadScenario(builtin ? name : ResolveAgainst(dir, name));
  } else if (base->is_object()) {
    try {
      sc = ScenarioFromJson(*base, dir);
    } catch (const InputError& err) {
      Throw(std::string("base: ") + err.what());
    }
  } else {
    Throw(std::string("base must be a scenario name, file or object, got ") + base->type_name());
  }
  e.base_name = sc.name;
  e.base = ScenarioToJson(sc);
  if (auto s = j.find("seed"); s != j.end()) {
    if (s->is_number_unsigned() || (s->is_number_integer() && s->get<std::int64_t>() >= 0))
      e.seed = s->get<std::uint64_t>();
    else
      Throw("seed must be a non-negative 64-bit integer, got " + s->dump());
  }
  const auto unc = j.find("uncertain");
  if (unc == j.end() || !unc->is_object() || unc->empty())
    Throw("uncertain must be a non-empty object {path: distribution}");

  bool plant = false;
  for (const auto& item : unc->items())
    plant =
        plant || item.key().rfind("plant.", 0) == 0 || item.key().rfind("design_model.", 0) == 0;
  if (plant && !e.base.contains("design_model")) e.base["design_model"] = e.base["plant"];

  for (const auto& item : unc->items()) {
    UncertainParameter p;
    p.path = item.key();
    p.stream = PathStream(p.path);
    RequireLeaf(e.base, p.path);
    p.dist = ParseDistribution(item.value(), Where(p.path));
    const Json::json_pointer ptr = Pointer(p.path);
    if (p.dist.kind == DistKind::kSeed && !e.base[ptr].is_number_unsigned())
      Throw(Where(p.path) + ": seed draws a 64-bit unsigned integer; " + p.path + " = " +
            Show(e.base[ptr]) + " in the base scenario is not one");
    for (const auto& [value, what] : ProbeValues(p.dist)) {
      Json probe = e.base;
      probe[ptr] = value;
      try {
        (void)ScenarioFromJson(probe);
      } catch (const InputError& err) {
        Throw(Where(p.path) + ": " + ToString(p.dist.kind) + " at its " + what + " (" +
              Show(value) + ") leaves the scenario's domain: " + err.what());
      }
    }
    e.parameters.push_back(std::move(p));
  }
  return e;
}

Ensemble LoadEnsembleFile(const std::string& path) {
  const Json j = ReadJsonFile(path);
  try {
    return EnsembleFromJson(j, std::filesystem::path(path).parent_path().string());
  } catch (const InputError& err) {
    Throw(path + ": " + err.what());
  }
}

EnsembleSample DrawSample(const Ensemble& e, std::uint64_t index) {
  EnsembleSample s;
  s.index = index;
  s.drawn = Json::object();
  Json j = e.base;
  j["name"] = e.base_name + "#" + std::to_string(index);
  for (const UncertainParameter& p : e.parameters) {
    Json v = DrawValue(p.dist, EnsembleWord(e.seed, index, p.stream));
    j[Pointer(p.path)] = v;
    s.drawn[p.path] = std::move(v);
  }
  try {
    s.scenario = ScenarioFromJson(j);
  } catch (const InputError& err) {
    Throw("ensemble sample " + std::to_string(index) + " (drawn " + s.drawn.dump() +
          "): " + err.what());
  }
  return s;
}

Json SampleToJson(const EnsembleSample& s) {
  Json j;
  j["index"] = s.index;
  j["scenario"] = ScenarioToJson(s.scenario);
  j["drawn"] = s.drawn;
  return j;
}

}  // namespace smctune
