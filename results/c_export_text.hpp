#pragma once
// Internal to the C export (results/c_export*.cpp): the fixed pieces of the generated C text.
// "@R" in a piece is the real type, "@f" the <math.h> suffix ("" or "f"), "@P" the prefix.

#include <string>

namespace smctune::c_export {

struct Dialect {
  bool is_float = false;
  std::string real = "double";
  std::string suffix;  ///< "" or "f"
  std::string prefix;
};

std::string Subst(std::string text, const Dialect& d);
/// The pragmas that keep a compiler from fusing a * b + c into one rounding.
std::string NoContraction();
std::string SignHelper();
std::string MinMaxHelper(bool max);
// The math (c_export_math.cpp): core/law_math.hpp's kernels in double, <math.h>'s in float.
/// smc_to_bits, smc_from_bits (double only: "" for float); smc_exp and smc_log call them.
std::string BitsHelper(const Dialect& d);
std::string ExpHelper(const Dialect& d);   ///< smc_exp (and its smc_pow2, smc_exp_reduced)
std::string LogHelper(const Dialect& d);   ///< smc_log
std::string TanhHelper(const Dialect& d);  ///< smc_tanh (calls smc_exp)
/// smc_sincos, and smc_sin, smc_cos where asked (float: only those, through sinf, cosf).
std::string SinCosHelper(const Dialect& d, bool sin, bool cos);
std::string SurfaceFunction(bool ntsm);
std::string ReachingFunction(bool exponential);
/// replay.c; with_derivatives: the reference filter `none` (NAME_step_ref with x_d', x_d'').
std::string ReplayProgram(bool with_derivatives);
/// DIR/README.md of an export.
std::string Readme(const std::string& controller, bool with_derivatives, bool u_limit,
                   bool rate_limit, long delay, const std::string& tuned_on,
                   const std::string& gains, const std::string& scenario);

}  // namespace smctune::c_export
