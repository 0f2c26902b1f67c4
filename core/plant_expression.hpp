#pragma once
// Plants defined by expressions (scenario JSON "type": "expression"), for the class of
// plant.hpp:
//
//   x1' = x2
//   x2' = f(x) + b(x) u + d(t, x)
//
// f and b are muParser expressions over x1 (rad, or the plant's position unit), x2 (its rate) and
// named parameters, e.g. the paper's pendulum (docs/spec.md, section "Plant and disturbance"):
//
//   parameters {mc: 1, mp: 0.1, l: 0.5, g: 9.8}
//   f = (g*sin(x1) - mp*l*x2^2*cos(x1)*sin(x1)/(mc+mp)) / (l*(4/3 - mp*cos(x1)^2/(mc+mp)))
//   b = (cos(x1)/(mc+mp)) / (l*(4/3 - mp*cos(x1)^2/(mc+mp)))
//
// The optional `valid` expression is the region where the model holds (non-zero and not NaN:
// inside); outside it the simulator stops with Outcome::kLeftValidRegion. Empty: everywhere.
// muParser offers + - * / ^, sin cos tan asin acos atan sinh cosh tanh exp ln log10 sqrt abs
// sign rint, min max sum avg, comparison and logical operators (< <= == != && ||), "c ? a : b"
// and the constants _pi, _e. Parameters are compiled in as constants (muParser folds constant
// sub-expressions such as mc+mp once); a different parameter value is a different plant.
//
// Thread safety: a plant is const and shared by parallel runs, but a muParser Parser is not
// safe to Eval concurrently (it evaluates on an internal mutable stack). Each thread therefore
// compiles its own evaluator for a plant on first use and keeps it in a small thread_local
// cache (4 entries, keyed by a process-unique plant id, least recently built evicted), so Eval
// takes no lock: the hot path is one id comparison and the muParser bytecode evaluation. Plant
// ids are never reused, so a destroyed plant's cached evaluator is never picked up by another
// plant; it is freed on eviction or thread exit. A run alternating between two plants (the true
// plant and a design model) keeps both cached.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/plant.hpp"

namespace smctune {

struct ExpressionPlantSpec {
  /// Named constants, in file order; names are identifiers, distinct, not x1 or x2.
  std::vector<std::pair<std::string, double>> parameters;
  std::string f;      ///< drift expression (required)
  std::string b;      ///< input-gain expression (required)
  std::string valid;  ///< validity region; empty: valid everywhere

  /// Checks the parameters (identifier names, distinct, finite) and that f, b and valid are
  /// given (f, b) and compile; messages name "<path>.f", "<path>.parameters.M", with muParser's
  /// position and token for a parse error and the name of an unknown variable.
  bool IsValid(std::string* error, const std::string& path = "plant") const;
};

namespace detail {
class ExpressionEvaluator;
}

class ExpressionPlant final : public Plant {
 public:
  /// Compiles the spec; throws InputError naming fields under path.
  explicit ExpressionPlant(ExpressionPlantSpec spec, const std::string& path = "plant");
  PlantTerms Eval(double x1, double x2) const override;
  bool IsInValidRegion(double x1, double x2) const override;
  std::string ValidRegionText() const override { return spec_.valid; }
  std::string type() const override { return "expression"; }
  const ExpressionPlantSpec& spec() const { return spec_; }

 private:
  detail::ExpressionEvaluator& Local() const;  // this thread's evaluator (see header comment)
  ExpressionPlantSpec spec_;
  std::uint64_t id_;
};

}  // namespace smctune
