#pragma once
// Plants defined by expressions (scenario JSON "type": "expression"), for the class of
// plant.hpp:
//
//   x1' = x2
//   x2' = f(x) + b(x) u + d(t, x)
//
// f and b are muParser expressions over x1 (rad, or the plant's position unit), x2 (its rate), the
// time t (s; a time-varying plant) and named parameters, e.g. the paper's pendulum (docs/spec.md,
// section "Plant and disturbance"):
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
// Evaluation: each expression is compiled once, at construction, by muParser (which checks it
// and folds its constants), and muParser's optimised bytecode is translated token for token into
// a postfix program (core/law_expression.hpp) that the plant evaluates itself: the same
// operations with the same roundings as muParser's interpreter (tested bit for bit against it),
// and the one source of the plant's f and b for the scalar simulator and every lane kernel. The
// program is immutable, so a plant is const and Eval is safe to call concurrently without locks
// or per-thread copies.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/law_expression.hpp"
#include "core/plant.hpp"

namespace smctune {

struct ExpressionPlantSpec {
  /// Named constants, in file order; names are identifiers, distinct, not x1, x2 or t.
  std::vector<std::pair<std::string, double>> parameters;
  std::string f;      ///< drift expression (required)
  std::string b;      ///< input-gain expression (required)
  std::string valid;  ///< validity region; empty: valid everywhere

  /// Checks the parameters (identifier names, distinct, finite) and that f, b and valid are
  /// given (f, b) and compile; messages name "<path>.f", "<path>.parameters.M", with muParser's
  /// position and token for a parse error and the name of an unknown variable.
  bool IsValid(std::string* error, const std::string& path = "plant") const;
};

/// One compiled expression (or several, run one after the other: f then b): the instructions,
/// one constant per slot, the stack depth the program needs and its results.
struct ExpressionProgram {
  std::vector<law::ExprInstr> code;
  std::vector<double> consts;
  int depth = 0;                        ///< stack entries needed
  int outputs = 0;                      ///< results left at stack[0, outputs)
  bool sincos_var[2] = {false, false};  ///< reads sin/cos of x1 (x2): kSinVar, kCosVar
  bool reads_t = false;                 ///< reads the time t
  bool reads_state = false;             ///< reads x1 or x2
  /// The same instructions (the constants may differ): lanes may run both in one group.
  bool SameShape(const ExpressionProgram& o) const;
  /// Runs the program at (x1, x2, t); out receives its `outputs` results.
  void Run(double x1, double x2, double t, double* out) const;
};

class ExpressionPlant final : public Plant {
 public:
  /// Compiles the spec; throws InputError naming fields under path.
  explicit ExpressionPlant(ExpressionPlantSpec spec, const std::string& path = "plant");
  PlantTerms Eval(double x1, double x2, double t) const override;
  bool IsInValidRegion(double x1, double x2, double t) const override;
  bool ReadsTime() const override { return terms_.reads_t || valid_.reads_t; }
  std::string ValidRegionText() const override { return spec_.valid; }
  std::string type() const override { return "expression"; }
  const ExpressionPlantSpec& spec() const { return spec_; }
  /// f then b (two results).
  const ExpressionProgram& terms_program() const { return terms_; }
  /// The valid expression (empty code: valid everywhere).
  const ExpressionProgram& valid_program() const { return valid_; }

 private:
  ExpressionPlantSpec spec_;
  ExpressionProgram terms_, valid_;
};

/// The compiled plant of spec, shared: plants are immutable, so equal specs (same texts, names
/// and parameter bits) share one object from a small process-wide cache. Throws as the
/// constructor does.
std::shared_ptr<const ExpressionPlant> SharedExpressionPlant(const ExpressionPlantSpec& spec,
                                                             const std::string& path = "plant");

}  // namespace smctune
