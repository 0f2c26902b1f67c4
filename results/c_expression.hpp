#pragma once
// Translation of an expression plant's muParser text (core/plant_expression.hpp) to a C99
// expression, for `smctune export` (results/c_export.hpp).
//
// The grammar is muParser's as the expression plants use it, with its precedences (lowest
// first): c ? a : b; ||; &&; == != < <= > >=; + -; * / and the unary signs; ^ (right
// associative, so 2^3^2 = 512, and -x^2 = -(x^2)). The translation is fully parenthesised and
// maps
//
//   a ^ b            pow(a, b)
//   ln(x), log(x)    log(x)            (muParser's log is the natural logarithm)
//   abs(x)           fabs(x)
//   sign(x)          smc_sign(x)       (-1, 0, 1; a helper the generated file defines)
//   rint(x)          floor(x + 0.5)    (muParser's rint rounds halves up)
//   sin(x), cos(x)   smc_sin, smc_cos  (the simulator's kernels, core/math.hpp)
//   min, max, sum, avg of n arguments  left folds of smc_min2 / smc_max2, +, and the sum / n
//   comparisons, && and ||             1.0 or 0.0; c ? a : b tests c != 0
//   _pi, _e, numbers, parameters, x1, x2   literals and the names the caller gives
//
// Anything else (an unknown name, the assignment and comma operators outside an argument
// list, a string) is refused with an InputError naming the field.

#include <set>
#include <string>
#include <utility>
#include <vector>

namespace smctune {

struct CExpressionNames {
  /// C names of the parameters, by muParser name (e.g. "J" -> "plant_J").
  std::vector<std::pair<std::string, std::string>> parameters;
  std::string x1 = "x1", x2 = "x2";
  /// Formats a numeric literal in the target real type.
  std::string (*literal)(double) = nullptr;
  /// Suffix of <math.h> functions for the real type: "" (double) or "f" (float).
  std::string math_suffix;
};

struct CExpression {
  std::string text;
  std::set<std::string> helpers;     ///< smc_* helpers the text calls ("smc_sin", "smc_sign", ...)
  std::set<std::string> parameters;  ///< the muParser names of the parameters it reads
};

/// The C form of `expr`; throws InputError "<field> = \"expr\": <why>" if it cannot translate.
CExpression TranslateExpression(const std::string& expr, const CExpressionNames& names,
                                const std::string& field);

}  // namespace smctune
