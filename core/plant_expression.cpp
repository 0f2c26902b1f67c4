#include "core/plant_expression.hpp"

#include <muParser.h>

#include <array>
#include <atomic>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>

#include "core/math.hpp"

namespace smctune {

namespace {
// sin and cos for expressions: the built-in pendulum's kernels (core/math.hpp, < 1 ulp), with
// the last argument's pair memoised per thread, since a plant's f and b typically call sin(x1)
// and cos(x1) several times at one state (the pendulum: five calls, one kernel evaluation).
struct SinCosMemo {
  double x = std::numeric_limits<double>::quiet_NaN(), s = 0.0, c = 1.0;
};
thread_local SinCosMemo t_sincos;
inline const SinCosMemo& SinCosOf(double x) {
  SinCosMemo& m = t_sincos;
  if (x != m.x) {  // bitwise-equal doubles give equal results; NaN never matches
    law::SinCosSmall(x, &m.s, &m.c);
    m.x = x;
  }
  return m;
}
double Sin(double x) { return SinCosOf(x).s; }
double Cos(double x) { return SinCosOf(x).c; }

bool IsIdentifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char ch : s)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_')) return false;
  return true;
}
/// True for the names muParser predefines (functions such as sin, constants _pi, _e).
bool IsBuiltInName(const std::string& name) {
  static const mu::Parser defaults;
  return defaults.GetFunDef().count(name) > 0 || defaults.GetConst().count(name) > 0;
}
}  // namespace

namespace detail {

/// One thread's compiled copy of a plant: muParser parsers bound to its own x1, x2.
class ExpressionEvaluator {
 public:
  /// Compiles every expression; throws InputError naming "<path>.<field>".
  ExpressionEvaluator(const ExpressionPlantSpec& spec, const std::string& path) : path_(path) {
    for (const auto& [name, value] : spec.parameters) names_ += ", " + name;
    mu::Parser f, b, valid;  // each alone first, so that an error names its field
    Compile(f, spec, "f", spec.f);
    Compile(b, spec, "b", spec.b);
    has_valid_ = !spec.valid.empty();
    if (has_valid_) Compile(valid, spec, "valid", spec.valid);
    // Then all as one comma-separated expression, evaluated in one call per state. The valid
    // region is cheap next to f and b, and the simulator checks it at the step's end state,
    // which is the next control instant's state: computing f, b and valid together there
    // makes the control law's Eval (and RK4's first stage) a hit of the last-state memo.
    std::string all = "(" + spec.f + "),(" + spec.b + ")";
    if (has_valid_) all += ",(" + spec.valid + ")";
    Compile(all_, spec, "f", all, has_valid_ ? 3 : 2);
  }
  ExpressionEvaluator(const ExpressionEvaluator&) = delete;  // parsers point at x1_, x2_
  ExpressionEvaluator& operator=(const ExpressionEvaluator&) = delete;

  PlantTerms Eval(double x1, double x2) {
    At(x1, x2);
    return {last_[0], last_[1]};
  }
  /// Inside the valid region: its expression is non-zero and not NaN.
  bool Valid(double x1, double x2) {
    if (!has_valid_) return true;
    At(x1, x2);
    return last_[2] != 0.0 && !std::isnan(last_[2]);
  }

 private:
  // Evaluates at x unless x is (bitwise) the last state evaluated: the simulator evaluates the
  // sampled state twice (control law, then RK4's first stage). -0 and +0 count as different.
  void At(double x1, double x2) {
    const std::uint64_t b1 = std::bit_cast<std::uint64_t>(x1),
                        b2 = std::bit_cast<std::uint64_t>(x2);
    if (have_last_ && b1 == last_x1_ && b2 == last_x2_) return;
    x1_ = x1;
    x2_ = x2;
    int n = 0;
    const double* v = all_.Eval(n);
    for (int i = 0; i < n; ++i) last_[i] = v[i];
    last_x1_ = b1;
    last_x2_ = b2;
    have_last_ = true;
  }

  void Compile(mu::Parser& p, const ExpressionPlantSpec& spec, const char* key,
               const std::string& text, int results = 1) {
    p.DefineVar("x1", &x1_);
    p.DefineVar("x2", &x2_);
    p.DefineFun("sin", &Sin);  // the built-in pendulum's kernels (core/math.hpp), < 1 ulp
    p.DefineFun("cos", &Cos);
    for (const auto& [name, value] : spec.parameters) {
      try {
        p.DefineConst(name, value);
      } catch (const mu::ParserError& e) {
        throw InputError(path_ + ".parameters." + name + " cannot be defined: " + e.GetMsg());
      }
    }
    const std::string field = path_ + "." + key;
    try {
      p.SetExpr(text);
      x1_ = 0.0;
      x2_ = 0.0;
      p.Eval();  // muParser parses lazily: the first Eval reports what SetExpr did not
      if (p.GetNumResults() != results)
        throw InputError(field + " = \"" + text + "\" must be one expression, got " +
                         std::to_string(p.GetNumResults()) + " separated by commas");
    } catch (const mu::ParserError& e) {
      std::string msg = field + " = \"" + text + "\" does not parse: ";
      if (e.GetCode() == mu::ecUNASSIGNABLE_TOKEN && IsIdentifier(e.GetToken()))
        msg += "unknown variable \"" + e.GetToken() + "\" at position " +
               std::to_string(e.GetPos()) + " (known: x1, x2" + names_ + ")";
      else
        msg += e.GetMsg() + " (position " + std::to_string(e.GetPos()) + ", token \"" +
               e.GetToken() + "\")";
      throw InputError(msg);
    }
  }

  double x1_ = 0.0, x2_ = 0.0;
  std::uint64_t last_x1_ = 0, last_x2_ = 0;  // bits of the last state evaluated
  bool have_last_ = false;
  std::array<double, 3> last_ = {0.0, 0.0, 1.0};  // f, b, valid there
  std::string path_;                              // for messages
  std::string names_;                             // ", M, l, ..." for messages
  mu::Parser all_;                                // "(f),(b)[,(valid)]"
  bool has_valid_ = false;
};

}  // namespace detail

namespace {

std::atomic<std::uint64_t> g_next_plant_id{1};

// The per-thread evaluator cache (see the header): a handful of entries, filled round-robin.
struct CacheEntry {
  std::uint64_t id = 0;
  std::unique_ptr<detail::ExpressionEvaluator> evaluator;
};
struct EvaluatorCache {
  std::array<CacheEntry, 4> entries;
  std::size_t next = 0;
};
thread_local EvaluatorCache t_cache;

}  // namespace

bool ExpressionPlantSpec::IsValid(std::string* error, const std::string& path) const {
  auto fail = [&](const std::string& msg) {
    if (error) *error = msg;
    return false;
  };
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const auto& [name, value] = parameters[i];
    const std::string field = path + ".parameters." + name;
    if (!IsIdentifier(name))
      return fail(path + ".parameters: name \"" + name +
                  "\" is not an identifier (letters, digits, _; not starting with a digit)");
    if (name == "x1" || name == "x2")
      return fail(field + ": x1 and x2 are the state, not parameters");
    if (IsBuiltInName(name))
      return fail(field + ": \"" + name +
                  "\" is a built-in function or constant of the expressions");
    for (std::size_t k = 0; k < i; ++k)
      if (parameters[k].first == name) return fail(field + " is given twice");
    if (!CheckFinite(error, field, value)) return false;
  }
  if (f.empty()) return fail(path + ".f is required for a plant of type expression");
  if (b.empty()) return fail(path + ".b is required for a plant of type expression");
  try {
    detail::ExpressionEvaluator compiled(*this, path);
  } catch (const InputError& e) {
    return fail(e.what());
  }
  return true;
}

ExpressionPlant::ExpressionPlant(ExpressionPlantSpec spec, const std::string& path)
    : spec_(std::move(spec)), id_(g_next_plant_id.fetch_add(1, std::memory_order_relaxed)) {
  std::string err;
  if (!spec_.IsValid(&err, path)) throw InputError(err);
}

detail::ExpressionEvaluator& ExpressionPlant::Local() const {
  EvaluatorCache& c = t_cache;
  for (CacheEntry& e : c.entries)
    if (e.id == id_) return *e.evaluator;
  // First use on this thread: compile (the spec was checked at construction, so this succeeds).
  CacheEntry& slot = c.entries[c.next];
  c.next = (c.next + 1) % c.entries.size();
  slot.evaluator = std::make_unique<detail::ExpressionEvaluator>(spec_, "plant");
  slot.id = id_;
  return *slot.evaluator;
}

PlantTerms ExpressionPlant::Eval(double x1, double x2) const { return Local().Eval(x1, x2); }

bool ExpressionPlant::IsInValidRegion(double x1, double x2) const { return Local().Valid(x1, x2); }

}  // namespace smctune
