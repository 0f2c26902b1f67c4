// Compiling an expression plant's f, b and valid (core/plant_expression.hpp): muParser checks
// and folds the text, and its bytecode is translated token for token into the postfix program
// of core/law_expression.hpp. Built with -ffp-contract=off, as plant_expression.cpp: muParser's
// constant folding here and the program's evaluation there must round alike.
#include "core/expression_compile.hpp"

#include <muParser.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/excerpt.hpp"
#include "core/math.hpp"

namespace smctune {

using expression_detail::kQuotedExpressionBytes;

namespace {

// muParser's MathImpl<double> definitions (muParserTemplateMagic.h), each one an out-of-line
// function called by the scalar program and lane by lane by the kernels.
double MuTan(double v) { return std::tan(v); }
double MuASin(double v) { return std::asin(v); }
double MuACos(double v) { return std::acos(v); }
double MuATan(double v) { return std::atan(v); }
double MuSinh(double v) { return std::sinh(v); }
double MuCosh(double v) { return std::cosh(v); }
double MuTanh(double v) { return std::tanh(v); }
double MuASinh(double v) { return std::log(v + std::sqrt(v * v + 1)); }
double MuACosh(double v) { return std::log(v + std::sqrt(v * v - 1)); }
double MuATanh(double v) { return 0.5 * std::log((1 + v) / (1 - v)); }
double MuLog2(double v) { return std::log(v) / std::log(2.0); }
double MuLog10(double v) { return std::log10(v); }
double MuLog(double v) { return std::log(v); }
double MuExp(double v) { return std::exp(v); }
double MuSqrt(double v) { return std::sqrt(v); }
double MuPow(double a, double b) { return std::pow(a, b); }
double MuATan2(double a, double b) { return std::atan2(a, b); }
}  // namespace

namespace law {
const ExprFn1 kExprFn1[kNumExprFn1] = {MuTan,  MuASin,  MuACos,  MuATan,  MuSinh,
                                       MuCosh, MuTanh,  MuASinh, MuACosh, MuATanh,
                                       MuLog2, MuLog10, MuLog,   MuExp,   MuSqrt};
const ExprFn2 kExprFn2[kNumExprFn2] = {MuPow, MuATan2};
}  // namespace law

namespace {

using law::ExprInstr;
using law::ExprOp;

// The functions the compiling parser is given, under muParser's names, so that every function
// token of its bytecode is one of these pointers. Their values are never used for evaluation
// except by muParser's constant folding at compile time (sin(1), 2^3, ...), which must give the
// program's values: hence the same definitions as the program's.
double MuSin(double v) {
  double s, c;
  law::SinCosSmall(v, &s, &c);
  return s;
}
double MuCos(double v) {
  double s, c;
  law::SinCosSmall(v, &s, &c);
  return c;
}
double MuAbs(double v) { return (v >= 0) ? v : -v; }
double MuSign(double v) { return (v < 0) ? -1.0 : (v > 0) ? 1.0 : 0.0; }
double MuRint(double v) { return std::floor(v + 0.5); }
double MuNeg(double v) { return -v; }
double MuSum(const double* a, int n) {
  double r = 0;
  for (int i = 0; i < n; ++i) r += a[i];
  return r;
}
double MuAvg(const double* a, int n) { return MuSum(a, n) / static_cast<double>(n); }
double MuMin(const double* a, int n) {
  double r = a[0];
  for (int i = 0; i < n; ++i) r = std::min(r, a[i]);
  return r;
}
double MuMax(const double* a, int n) {
  double r = a[0];
  for (int i = 0; i < n; ++i) r = std::max(r, a[i]);
  return r;
}

struct Fn1Name {
  const char* name;
  int fn;  // index into law::kExprFn1
};
constexpr Fn1Name kFn1Names[] = {{"tan", 0},   {"asin", 1},  {"acos", 2},  {"atan", 3},
                                 {"sinh", 4},  {"cosh", 5},  {"tanh", 6},  {"asinh", 7},
                                 {"acosh", 8}, {"atanh", 9}, {"log2", 10}, {"log10", 11},
                                 {"log", 12},  {"ln", 12},   {"exp", 13},  {"sqrt", 14}};

using Raw = mu::erased_fun_type;
template <class F>
Raw RawOf(F f) {
  return reinterpret_cast<Raw>(f);
}

void DefineFunctions(mu::Parser& p) {
  p.DefineFun("sin", &MuSin);
  p.DefineFun("cos", &MuCos);
  for (const Fn1Name& f : kFn1Names) p.DefineFun(f.name, law::kExprFn1[f.fn]);
  p.DefineFun("atan2", law::kExprFn2[1]);
  p.DefineFun("abs", &MuAbs);
  p.DefineFun("sign", &MuSign);
  p.DefineFun("rint", &MuRint);
  p.DefineFun("sum", &MuSum);
  p.DefineFun("avg", &MuAvg);
  p.DefineFun("min", &MuMin);
  p.DefineFun("max", &MuMax);
  p.DefineInfixOprt("-", &MuNeg);  // muParser's unary minus, under a pointer we know
}

// muParser's binary operators and their instructions (two values in, one out).
struct BinaryOpName {
  mu::ECmdCode cmd;
  ExprOp op;
};
constexpr BinaryOpName kBinaryOps[] = {
    {mu::cmLE, ExprOp::kLe},   {mu::cmGE, ExprOp::kGe},    {mu::cmNEQ, ExprOp::kNe},
    {mu::cmEQ, ExprOp::kEq},   {mu::cmLT, ExprOp::kLt},    {mu::cmGT, ExprOp::kGt},
    {mu::cmADD, ExprOp::kAdd}, {mu::cmSUB, ExprOp::kSub},  {mu::cmMUL, ExprOp::kMul},
    {mu::cmDIV, ExprOp::kDiv}, {mu::cmLAND, ExprOp::kAnd}, {mu::cmLOR, ExprOp::kOr},
};

// The instruction of a binary operator token, or nullptr for any other token.
const ExprOp* BinaryOp(mu::ECmdCode cmd) {
  for (const BinaryOpName& b : kBinaryOps)
    if (b.cmd == cmd) return &b.op;
  return nullptr;
}

// muParser's bytecode (ParserByteCode, evaluated by ParserBase::ParseCmdCodeBulk) as a program.
class Translator {
 public:
  Translator(const mu::SToken* tok, const double* x1, const double* x2, const double* t,
             const std::string& field, const std::string& text)
      : tok_(tok), x1_(x1), x2_(x2), t_(t), field_(field), text_(text) {}

  void Run(ExpressionProgram* out) {
    out_ = out;
    depth_ = out->outputs;  // the results of the programs before this one stay on the stack
    int end = 0;
    while (tok_[end].Cmd != mu::cmEND) ++end;
    const int before = depth_;
    Range(0, end);
    if (depth_ != before + 1) Fail("leaves " + std::to_string(depth_ - before) + " values");
    ++out_->outputs;
  }

 private:
  [[noreturn]] void Fail(const std::string& why) const {
    throw InputError(field_ + " = \"" + Excerpt(text_, kQuotedExpressionBytes) +
                     "\" cannot be evaluated: " + why);
  }
  std::uint32_t Const(double v) {
    out_->consts.push_back(v);
    return static_cast<std::uint32_t>(out_->consts.size() - 1);
  }
  std::uint8_t Var(const double* ptr) {
    if (ptr == x1_ || ptr == x2_) {
      out_->reads_state = true;
      return ptr == x1_ ? 0 : 1;
    }
    if (ptr == t_) {
      out_->reads_t = true;
      return 2;
    }
    Fail("a variable other than x1, x2, t");
  }
  void Emit(ExprInstr in, int pops, int pushes) {
    depth_ -= pops;
    if (depth_ < 0) Fail("stack underflow");
    depth_ += pushes;
    out_->depth = std::max(out_->depth, depth_);
    out_->code.push_back(in);
  }
  void Emit(ExprOp op, int pops, int pushes) { Emit(ExprInstr{op}, pops, pushes); }
  void Fun1(const mu::SToken& t) {
    const Raw f = t.Fun.cb._pRawFun;
    if (f == RawOf(&MuSin) || f == RawOf(&MuCos)) {
      const bool sin = f == RawOf(&MuSin);
      // sin(x1): from the caller's sin/cos of the state
      if (!out_->code.empty() && out_->code.back().op == ExprOp::kVar &&
          out_->code.back().var < 2) {
        ExprInstr& last = out_->code.back();
        last.op = sin ? ExprOp::kSinVar : ExprOp::kCosVar;
        out_->sincos_var[last.var] = true;
        return;
      }
      return Emit(sin ? ExprOp::kSin : ExprOp::kCos, 1, 1);
    }
    if (f == RawOf(&MuAbs)) return Emit(ExprOp::kAbs, 1, 1);
    if (f == RawOf(&MuSign)) return Emit(ExprOp::kSign, 1, 1);
    if (f == RawOf(&MuRint)) return Emit(ExprOp::kRint, 1, 1);
    if (f == RawOf(&MuNeg)) return Emit(ExprOp::kNeg, 1, 1);
    for (int k = 0; k < law::kNumExprFn1; ++k)
      if (f == RawOf(law::kExprFn1[k])) {
        ExprInstr in{ExprOp::kCall1};
        in.fn = static_cast<std::uint8_t>(k);
        return Emit(in, 1, 1);
      }
    Fail("an unknown function");
  }
  void Fun(const mu::SToken& t) {
    if (t.Fun.cb._pUserData != nullptr) Fail("a function with user data");
    const int argc = t.Fun.argc;
    if (argc == 1) return Fun1(t);
    if (argc == 2 && t.Fun.cb._pRawFun == RawOf(law::kExprFn2[1])) {
      ExprInstr in{ExprOp::kCall2};
      in.fn = 1;
      return Emit(in, 2, 1);
    }
    if (argc < 0) {
      const Raw f = t.Fun.cb._pRawFun;
      ExprInstr in{f == RawOf(&MuSum)   ? ExprOp::kSum
                   : f == RawOf(&MuAvg) ? ExprOp::kAvg
                   : f == RawOf(&MuMin) ? ExprOp::kMin
                   : f == RawOf(&MuMax) ? ExprOp::kMax
                                        : ExprOp::kConst};
      if (in.op == ExprOp::kConst) Fail("an unknown function of several arguments");
      in.argc = static_cast<std::uint16_t>(-argc);
      return Emit(in, -argc, 1);
    }
    Fail("a function of " + std::to_string(argc) + " arguments");
  }
  // The "c ? a : b" whose cmIF is token i of a range ending at end (cmIF a cmELSE b cmENDIF,
  // after c): a, b and a select. Returns the index of its cmENDIF.
  int IfElse(int i, int end) {
    const mu::SToken& t = tok_[i];
    const int at_else = i + t.Oprt.offset;
    if (at_else <= i || at_else >= end || tok_[at_else].Cmd != mu::cmELSE)
      Fail("an if without its else");
    const int at_endif = at_else + tok_[at_else].Oprt.offset;
    if (at_endif <= at_else || at_endif >= end || tok_[at_endif].Cmd != mu::cmENDIF)
      Fail("an else without its endif");
    const int cond = depth_;
    Range(i + 1, at_else);
    if (depth_ != cond + 1) Fail("a branch that is not one value");
    Range(at_else + 1, at_endif);
    if (depth_ != cond + 2) Fail("a branch that is not one value");
    Emit(ExprOp::kSelect, 3, 1);
    return at_endif;
  }
  // Tokens [begin, end): straight-line code; "c ? a : b" (cmIF a cmELSE b cmENDIF after c)
  // becomes a, b and a select.
  void Range(int begin, int end) {
    for (int i = begin; i < end; ++i) {
      const mu::SToken& t = tok_[i];
      if (const ExprOp* op = BinaryOp(t.Cmd)) {
        Emit(*op, 2, 1);
        continue;
      }
      ExprInstr in;
      switch (t.Cmd) {
        case mu::cmVAL:
          in.op = ExprOp::kConst;
          in.a = Const(t.Val.data2);
          Emit(in, 0, 1);
          break;
        case mu::cmVAR:
        case mu::cmVARPOW2:
        case mu::cmVARPOW3:
        case mu::cmVARPOW4:
          in.op = t.Cmd == mu::cmVAR       ? ExprOp::kVar
                  : t.Cmd == mu::cmVARPOW2 ? ExprOp::kVarPow2
                  : t.Cmd == mu::cmVARPOW3 ? ExprOp::kVarPow3
                                           : ExprOp::kVarPow4;
          in.var = Var(t.Val.ptr);
          Emit(in, 0, 1);
          break;
        case mu::cmVARMUL:
          in.op = ExprOp::kVarMul;
          in.var = Var(t.Val.ptr);
          in.a = Const(t.Val.data);
          in.b = Const(t.Val.data2);
          Emit(in, 0, 1);
          break;
        case mu::cmPOW: {
          in.op = ExprOp::kCall2;
          in.fn = 0;
          Emit(in, 2, 1);
          break;
        }
        case mu::cmFUNC:
          Fun(t);
          break;
        case mu::cmIF:
          i = IfElse(i, end);
          break;
        case mu::cmASSIGN:
          Fail("it assigns to a variable (\"=\"); a plant expression only computes a value");
        default:
          Fail("muParser token " + std::to_string(static_cast<int>(t.Cmd)) +
               " has no instruction (string and bulk functions are not supported)");
      }
    }
  }

  const mu::SToken* tok_;
  const double *x1_, *x2_, *t_;
  const std::string& field_;
  const std::string& text_;
  ExpressionProgram* out_ = nullptr;
  int depth_ = 0;
};

}  // namespace

namespace expression_detail {

bool IsIdentifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char ch : s)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_')) return false;
  return true;
}
bool IsBuiltInName(const std::string& name) {
  static const mu::Parser defaults;
  return defaults.GetFunDef().count(name) > 0 || defaults.GetConst().count(name) > 0;
}

void Compile(const ExpressionPlantSpec& spec, const std::string& path, const char* key,
             const std::string& text, ExpressionProgram* out) {
  double x1 = 0.0, x2 = 0.0, t = 0.0;
  mu::Parser p;
  p.DefineVar("x1", &x1);
  p.DefineVar("x2", &x2);
  p.DefineVar("t", &t);
  DefineFunctions(p);
  std::string names;
  for (const auto& [name, value] : spec.parameters) {
    names += ", " + name;
    try {
      p.DefineConst(name, value);
    } catch (const mu::ParserError& e) {
      throw InputError(path + ".parameters." + name + " cannot be defined: " + e.GetMsg());
    }
  }
  const std::string field = path + "." + key;
  try {
    p.SetExpr(text);
    p.Eval();  // muParser parses lazily: the first Eval reports what SetExpr did not
    if (p.GetNumResults() != 1)
      throw InputError(field + " = \"" + Excerpt(text, kQuotedExpressionBytes) +
                       "\" must be one expression, got " + std::to_string(p.GetNumResults()) +
                       " separated by commas");
  } catch (const mu::ParserError& e) {
    std::string msg =
        field + " = \"" + Excerpt(text, kQuotedExpressionBytes) + "\" does not parse: ";
    if (e.GetCode() == mu::ecUNASSIGNABLE_TOKEN && IsIdentifier(e.GetToken()))
      msg += "unknown variable \"" + Excerpt(e.GetToken()) + "\" at position " +
             std::to_string(e.GetPos()) + " (known: " + Excerpt("x1, x2, t" + names, 200) + ")";
    else
      msg += Excerpt(e.GetMsg(), 200) + " (position " + std::to_string(e.GetPos()) + ", token \"" +
             Excerpt(e.GetToken()) + "\")";
    throw InputError(msg);
  }
  Translator(p.GetByteCode().GetBase(), &x1, &x2, &t, field, text).Run(out);
}

}  // namespace expression_detail

}  // namespace smctune
