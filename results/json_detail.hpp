#pragma once
// Internal to results/: the typed JSON readers shared by the gain-set, scenario and file code.
// Every message names the field path ("gains.k3 must be a number, got string").

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/excerpt.hpp"
#include "core/math.hpp"
#include "results/json_io.hpp"

namespace smctune::json_detail {

[[noreturn]] inline void Throw(const std::string& message) { throw InputError(message); }

inline std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) {
    if (!out.empty()) out += ", ";
    out += s;
  }
  return out;
}

inline std::string Child(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

inline std::string Index(const std::string& parent, std::size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

inline std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return s;
}

inline bool Contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// ---- typed readers: every message names the field path --------------------------------------

inline void RequireObject(const Json& j, const std::string& path) {
  if (!j.is_object()) Throw(path + " must be an object, got " + j.type_name());
}

/// Rejects keys of obj that are not in known ("<path.key> is not a known key (valid: ...)").
inline void CheckKnownKeys(const Json& obj, const std::string& path,
                           const std::vector<std::string>& known) {
  for (const auto& item : obj.items())
    if (!Contains(known, item.key()))
      Throw(Excerpt(Child(path, item.key())) + " is not a known key (valid: " + Join(known) + ")");
}

inline double GetNumber(const Json& v, const std::string& path) {
  if (!v.is_number()) Throw(path + " must be a number, got " + v.type_name());
  const double d = v.get<double>();
  if (!std::isfinite(d)) Throw(path + " = " + FormatValue(d) + " must be finite");
  return d;
}

inline std::string GetString(const Json& v, const std::string& path) {
  if (!v.is_string()) Throw(path + " must be a string, got " + v.type_name());
  return v.get<std::string>();
}

/// Longest name (a scenario's, a label) in bytes: names are copied into every output.
inline constexpr std::size_t kMaxNameBytes = 256;

/// A string that names something: at most kMaxNameBytes.
inline std::string GetName(const Json& v, const std::string& path) {
  std::string s = GetString(v, path);
  if (s.size() > kMaxNameBytes)
    Throw(path + " is " + std::to_string(s.size()) + " bytes long, a name is at most " +
          std::to_string(kMaxNameBytes) + " (\"" + Excerpt(s) + "\")");
  return s;
}

inline bool GetBool(const Json& v, const std::string& path) {
  if (!v.is_boolean()) Throw(path + " must be a boolean, got " + v.type_name());
  return v.get<bool>();
}

/// Overwrites out with obj[key] if present.
inline void ReadNumber(const Json& obj, const std::string& path, const char* key, double& out) {
  if (auto it = obj.find(key); it != obj.end()) out = GetNumber(*it, Child(path, key));
}

inline std::vector<double> GetNumberArray(const Json& v, const std::string& path) {
  if (!v.is_array()) Throw(path + " must be an array of numbers, got " + v.type_name());
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out.push_back(GetNumber(v[i], Index(path, i)));
  return out;
}

inline std::array<double, 2> GetPair(const Json& v, const std::string& path) {
  if (!v.is_array() || v.size() != 2)
    Throw(path + " must be an array of 2 numbers, got " +
          (v.is_array() ? "an array of " + std::to_string(v.size()) : std::string(v.type_name())));
  return {GetNumber(v[0], Index(path, 0)), GetNumber(v[1], Index(path, 1))};
}

inline std::uint64_t GetUnsigned64(const Json& v, const std::string& path) {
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

}  // namespace smctune::json_detail
