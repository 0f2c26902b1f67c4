#pragma once
// An expression plant's f, b and valid region as a straight-line postfix program
// (core/plant_expression.hpp), evaluated by one template on the value type V: `double` for the
// scalar simulator (ExpressionPlant::Eval) and a lane vector in every lane kernel
// (core/batch_kernel_impl.hpp), with the value vocabulary of core/law_math.hpp. So a lane
// computes exactly what the scalar plant does, by construction.
//
// The program is muParser's own optimised bytecode of the expression, translated token for
// token (core/plant_expression.cpp): the same constants folded by muParser, its rewrites
// (x * a + b for var * const, x*x for x^2, ...) evaluated with its formulas, its functions with
// its definitions (abs as v >= 0 ? v : -v, rint as floor(v + 0.5), min and max as std::min and
// std::max, ...), sin and cos with the built-in pendulum's kernels (law::SinCosSmall). "c ? a : b"
// becomes both branches and a select (the selected branch's value is the one muParser
// computes). Arithmetic, comparisons, the selects and sin/cos are computed on the whole vector;
// the other functions of libm (tan, exp, log, sqrt, pow, ...) are called lane by lane through
// the same function pointers the scalar program calls (kExprFn1, kExprFn2, defined in
// core/plant_expression.cpp), so every lane calls exactly the scalar run's function.
//
// The kernel TUs see this file: it holds plain data and templates only (see
// core/batch_kernel.hpp on why nothing here may be an inline function on plain types that a
// kernel TU instantiates).

#include <cstdint>

#include "core/law_math.hpp"

namespace smctune::law {

enum class ExprOp : std::uint8_t {
  kConst,    ///< push c[a]
  kVar,      ///< push x[var]
  kVarMul,   ///< push x[var] * c[a] + c[b] (muParser's cmVARMUL)
  kVarPow2,  ///< push x*x, x = x[var]
  kVarPow3,  ///< x*x*x
  kVarPow4,  ///< x*x*x*x
  kAdd,
  kSub,
  kMul,
  kDiv,
  kLt,  ///< comparisons and && ||: 1 or 0
  kGt,
  kLe,
  kGe,
  kEq,
  kNe,
  kAnd,
  kOr,
  kNeg,
  kSinVar,  ///< sin x[var], from the caller's sin/cos of the state (computed once)
  kCosVar,
  kSin,
  kCos,
  kAbs,
  kSign,
  kRint,
  kCall1,  ///< kExprFn1[fn](top), lane by lane
  kCall2,  ///< kExprFn2[fn](a, b), lane by lane
  kSum,    ///< argc values
  kAvg,
  kMin,
  kMax,
  kSelect,  ///< cond, a, b -> cond != 0 ? a : b
};

struct ExprInstr {
  ExprOp op = ExprOp::kConst;
  std::uint8_t var = 0;        ///< 0: x1, 1: x2, 2: t
  std::uint8_t fn = 0;         ///< kCall1, kCall2: index into kExprFn1 / kExprFn2
  std::uint16_t argc = 0;      ///< kSum, kAvg, kMin, kMax
  std::uint32_t a = 0, b = 0;  ///< constant slots
};

using ExprFn1 = double (*)(double);
using ExprFn2 = double (*)(double, double);
/// muParser's one-argument functions besides sin, cos, abs, sign and rint (its MathImpl
/// definitions): tan asin acos atan sinh cosh tanh asinh acosh atanh log2 log10 log exp sqrt.
inline constexpr int kNumExprFn1 = 15;
extern const ExprFn1 kExprFn1[kNumExprFn1];
/// pow (the ^ operator), atan2.
inline constexpr int kNumExprFn2 = 2;
extern const ExprFn2 kExprFn2[kNumExprFn2];

namespace {
// The lane-by-lane calls for double (internal linkage, as law_math.hpp's vocabulary).
[[maybe_unused]] inline double CallEach(ExprFn1 f, double x) { return f(x); }
[[maybe_unused]] inline double CallEach(ExprFn2 f, double x, double y) { return f(x, y); }
}  // namespace

/// Runs code[0, n) with the constants c (one V per slot), the variables x[3] (x1, x2, t) and
/// sin/cos of the state (sc[0], cc[0] of x1, sc[1], cc[1] of x2; only read where the program has
/// kSinVar/kCosVar of that variable; sin t is a kSin) on the caller's stack (at least the program's
/// depth); the program's results are left at stack[0, outputs).
// Longer than 80 lines: one switch over the opcodes, kept whole so the loop is one inlined body.
template <class V>
SMCTUNE_LAW_INLINE void RunExpression(const ExprInstr* code, int n, const V* c, const V* x,
                                      const V* sc, const V* cc, V* stack) {
  int top = -1;  // index of the top of the stack
  const V one(1.0), zero(0.0);
  for (int i = 0; i < n; ++i) {
    const ExprInstr& in = code[i];
    switch (in.op) {
      case ExprOp::kConst:
        stack[++top] = c[in.a];
        break;
      case ExprOp::kVar:
        stack[++top] = x[in.var];
        break;
      case ExprOp::kVarMul:
        stack[++top] = x[in.var] * c[in.a] + c[in.b];
        break;
      case ExprOp::kVarPow2: {
        const V v = x[in.var];
        stack[++top] = v * v;
        break;
      }
      case ExprOp::kVarPow3: {
        const V v = x[in.var];
        stack[++top] = v * v * v;
        break;
      }
      case ExprOp::kVarPow4: {
        const V v = x[in.var];
        stack[++top] = v * v * v * v;
        break;
      }
      case ExprOp::kAdd:
        --top;
        stack[top] = stack[top] + stack[top + 1];
        break;
      case ExprOp::kSub:
        --top;
        stack[top] = stack[top] - stack[top + 1];
        break;
      case ExprOp::kMul:
        --top;
        stack[top] = stack[top] * stack[top + 1];
        break;
      case ExprOp::kDiv:
        --top;
        stack[top] = stack[top] / stack[top + 1];
        break;
      case ExprOp::kLt:
        --top;
        stack[top] = Select(stack[top] < stack[top + 1], one, zero);
        break;
      case ExprOp::kGt:
        --top;
        stack[top] = Select(stack[top] > stack[top + 1], one, zero);
        break;
      case ExprOp::kLe:
        --top;
        stack[top] = Select(stack[top] <= stack[top + 1], one, zero);
        break;
      case ExprOp::kGe:
        --top;
        stack[top] = Select(stack[top] >= stack[top + 1], one, zero);
        break;
      case ExprOp::kEq:
        --top;
        stack[top] = Select(stack[top] == stack[top + 1], one, zero);
        break;
      case ExprOp::kNe:
        --top;
        stack[top] = Select(stack[top] != stack[top + 1], one, zero);
        break;
      case ExprOp::kAnd:  // C++'s double -> bool: non-zero (NaN included) is true
        --top;
        stack[top] = Select(stack[top] != 0.0 && stack[top + 1] != 0.0, one, zero);
        break;
      case ExprOp::kOr:
        --top;
        stack[top] = Select(stack[top] != 0.0 || stack[top + 1] != 0.0, one, zero);
        break;
      case ExprOp::kNeg:
        stack[top] = -stack[top];
        break;
      case ExprOp::kSinVar:
        stack[++top] = sc[in.var];
        break;
      case ExprOp::kCosVar:
        stack[++top] = cc[in.var];
        break;
      case ExprOp::kSin:
      case ExprOp::kCos: {
        V s, co;
        SinCosSmall(stack[top], &s, &co);
        stack[top] = in.op == ExprOp::kSin ? s : co;
        break;
      }
      case ExprOp::kAbs: {  // muParser: (v >= 0) ? v : -v
        const V v = stack[top];
        stack[top] = Select(v >= 0.0, v, -v);
        break;
      }
      case ExprOp::kSign: {  // (v < 0) ? -1 : (v > 0) ? 1 : 0
        const V v = stack[top];
        stack[top] = Select(v < 0.0, V(-1.0), Select(v > 0.0, one, zero));
        break;
      }
      case ExprOp::kRint:  // floor(v + 0.5)
        stack[top] = Floor(stack[top] + 0.5);
        break;
      case ExprOp::kCall1:
        stack[top] = CallEach(kExprFn1[in.fn], stack[top]);
        break;
      case ExprOp::kCall2:
        --top;
        stack[top] = CallEach(kExprFn2[in.fn], stack[top], stack[top + 1]);
        break;
      case ExprOp::kSum:
      case ExprOp::kAvg: {  // fRes = 0; fRes += a[i]; avg: fRes / argc
        const int k = in.argc;
        top -= k - 1;
        V r = zero;
        for (int j = 0; j < k; ++j) r = r + stack[top + j];
        stack[top] = in.op == ExprOp::kAvg ? r / static_cast<double>(k) : r;
        break;
      }
      case ExprOp::kMin:
      case ExprOp::kMax: {  // fRes = a[0]; fRes = std::min(fRes, a[i]) for every i
        const int k = in.argc;
        top -= k - 1;
        V r = stack[top];
        for (int j = 0; j < k; ++j) {
          const V a = stack[top + j];
          r = in.op == ExprOp::kMin ? Select(a < r, a, r) : Select(r < a, a, r);
        }
        stack[top] = r;
        break;
      }
      case ExprOp::kSelect:
        top -= 2;
        stack[top] = Select(stack[top] != 0.0, stack[top + 1], stack[top + 2]);
        break;
    }
  }
}

}  // namespace smctune::law
