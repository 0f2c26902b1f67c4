#include "core/plant_expression.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

#include "core/expression_compile.hpp"
#include "core/math.hpp"

namespace smctune {

using expression_detail::Compile;
using expression_detail::IsBuiltInName;
using expression_detail::IsIdentifier;

namespace {

// The shared-plant cache (SharedExpressionPlant): a handful of recent specs by their text and
// parameter bits.
std::string CacheKey(const ExpressionPlantSpec& s) {
  std::string k = s.f + '\n' + s.b + '\n' + s.valid + '\n';
  for (const auto& [name, value] : s.parameters) {
    k += name + '=' + std::to_string(std::bit_cast<std::uint64_t>(value)) + ';';
  }
  return k;
}

}  // namespace

bool ExpressionProgram::SameShape(const ExpressionProgram& o) const {
  if (code.size() != o.code.size() || consts.size() != o.consts.size()) return false;
  for (std::size_t i = 0; i < code.size(); ++i) {
    const law::ExprInstr &a = code[i], &b = o.code[i];
    if (a.op != b.op || a.var != b.var || a.fn != b.fn || a.argc != b.argc || a.a != b.a ||
        a.b != b.b)
      return false;
  }
  return true;
}

void ExpressionProgram::Run(double x1, double x2, double t, double* out) const {
  const double x[3] = {x1, x2, t};
  double sc[2] = {0.0, 0.0}, cc[2] = {1.0, 1.0};
  for (int v = 0; v < 2; ++v)
    if (sincos_var[v]) law::SinCosSmall(x[v], &sc[v], &cc[v]);
  constexpr int kSmall = 32;
  double small[kSmall];
  std::vector<double> big;
  double* stack = small;
  if (depth > kSmall) {
    big.resize(static_cast<std::size_t>(depth));
    stack = big.data();
  }
  law::RunExpression(code.data(), static_cast<int>(code.size()), consts.data(), x, sc, cc, stack);
  for (int i = 0; i < outputs; ++i) out[i] = stack[i];
}

namespace {

// The checks of IsValid before compiling: parameter names and values, f and b given.
bool CheckFields(const ExpressionPlantSpec& s, std::string* error, const std::string& path) {
  auto fail = [&](const std::string& msg) {
    if (error) *error = msg;
    return false;
  };
  std::unordered_set<std::string_view> seen;  // linear in the number of parameters
  seen.reserve(s.parameters.size());
  for (std::size_t i = 0; i < s.parameters.size(); ++i) {
    const auto& [name, value] = s.parameters[i];
    const std::string field = path + ".parameters." + name;
    if (!IsIdentifier(name))
      return fail(path + ".parameters: name \"" + name +
                  "\" is not an identifier (letters, digits, _; not starting with a digit)");
    if (name == "x1" || name == "x2" || name == "t")
      return fail(field + ": x1, x2 and t are the state and the time, not parameters");
    if (IsBuiltInName(name))
      return fail(field + ": \"" + name +
                  "\" is a built-in function or constant of the expressions");
    if (!seen.insert(name).second) return fail(field + " is given twice");
    if (!CheckFinite(error, field, value)) return false;
  }
  if (s.f.empty()) return fail(path + ".f is required for a plant of type expression");
  if (s.b.empty()) return fail(path + ".b is required for a plant of type expression");
  return true;
}

// f then b into terms, valid (if given) into valid; throws InputError naming the field.
void CompileAll(const ExpressionPlantSpec& s, const std::string& path, ExpressionProgram* terms,
                ExpressionProgram* valid) {
  Compile(s, path, "f", s.f, terms);
  Compile(s, path, "b", s.b, terms);
  if (!s.valid.empty()) Compile(s, path, "valid", s.valid, valid);
}

}  // namespace

bool ExpressionPlantSpec::IsValid(std::string* error, const std::string& path) const {
  if (!CheckFields(*this, error, path)) return false;
  try {
    ExpressionProgram terms, valid;
    CompileAll(*this, path, &terms, &valid);
  } catch (const InputError& e) {
    if (error) *error = e.what();
    return false;
  }
  return true;
}

ExpressionPlant::ExpressionPlant(ExpressionPlantSpec spec, const std::string& path)
    : spec_(std::move(spec)) {
  std::string err;
  if (!CheckFields(spec_, &err, path)) throw InputError(err);
  CompileAll(spec_, path, &terms_, &valid_);
}

PlantTerms ExpressionPlant::Eval(double x1, double x2, double t) const {
  double fb[2];
  terms_.Run(x1, x2, t, fb);
  return {fb[0], fb[1]};
}

// Inside the valid region: its expression is non-zero and not NaN.
bool ExpressionPlant::IsInValidRegion(double x1, double x2, double t) const {
  if (valid_.code.empty()) return true;
  double v;
  valid_.Run(x1, x2, t, &v);
  return v != 0.0 && !std::isnan(v);
}

std::shared_ptr<const ExpressionPlant> SharedExpressionPlant(const ExpressionPlantSpec& spec,
                                                             const std::string& path) {
  static std::mutex mu;
  static std::vector<std::pair<std::string, std::shared_ptr<const ExpressionPlant>>> cache;
  static std::size_t next = 0;
  constexpr std::size_t kEntries = 64;
  const std::string key = CacheKey(spec);
  {
    const std::lock_guard<std::mutex> lock(mu);
    for (const auto& [k, plant] : cache)
      if (k == key) return plant;
  }
  auto plant = std::make_shared<const ExpressionPlant>(spec, path);  // may throw: not cached
  const std::lock_guard<std::mutex> lock(mu);
  if (cache.size() < kEntries) {
    cache.emplace_back(key, plant);
  } else {
    cache[next] = {key, plant};
    next = (next + 1) % kEntries;
  }
  return plant;
}

}  // namespace smctune
