// muParser expression text to C99 (results/c_expression.hpp): a recursive-descent parser of
// muParser's precedences that writes the C form as it goes.
#include "results/c_expression.hpp"

#include <cctype>
#include <cstdlib>
#include <numbers>

#include "core/math.hpp"

namespace smctune {
namespace {

class Translator {
 public:
  Translator(const std::string& text, const CExpressionNames& names, const std::string& field)
      : s_(text), n_(names), field_(field) {}

  CExpression Run() {
    CExpression out;
    out.text = Ternary();
    Skip();
    if (i_ < s_.size()) Fail("unexpected \"" + s_.substr(i_, 1) + "\"");
    out.helpers = std::move(helpers_);
    out.parameters = std::move(used_);
    return out;
  }

 private:
  [[noreturn]] void Fail(const std::string& why) const {
    throw InputError(field_ + " = \"" + s_ + "\" cannot be exported to C: " + why +
                     " at position " + std::to_string(i_));
  }
  void Skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool Eat(const std::string& tok) {
    Skip();
    if (s_.compare(i_, tok.size(), tok) != 0) return false;
    i_ += tok.size();
    return true;
  }
  // A single-character operator that is not the start of a two-character one (< but not <=).
  bool EatAlone(char c, const std::string& not_followed_by) {
    Skip();
    if (i_ >= s_.size() || s_[i_] != c) return false;
    if (i_ + 1 < s_.size() && not_followed_by.find(s_[i_ + 1]) != std::string::npos) return false;
    ++i_;
    return true;
  }
  std::string Real(const std::string& int_expr) const {
    return "((" + RealType() + ")(" + int_expr + "))";
  }
  std::string RealType() const { return n_.math_suffix == "f" ? "float" : "double"; }
  std::string Math(const std::string& f) const { return f + n_.math_suffix; }

  std::string Ternary() {
    std::string c = Or();
    if (!Eat("?")) return c;
    std::string a = Ternary();
    if (!Eat(":")) Fail("expected \":\" of \"c ? a : b\"");
    std::string b = Ternary();
    return "((" + c + ") != 0 ? (" + a + ") : (" + b + "))";
  }
  std::string Or() {
    std::string a = And();
    while (Eat("||")) a = Real(a + " || " + And());
    return a;
  }
  std::string And() {
    std::string a = Compare();
    while (Eat("&&")) a = Real(a + " && " + Compare());
    return a;
  }
  std::string Compare() {
    std::string a = Add();
    for (;;) {
      const char* op = nullptr;
      for (const char* o : {"==", "!=", "<=", ">="})
        if (Eat(o)) {
          op = o;
          break;
        }
      if (!op && EatAlone('<', "=")) op = "<";
      if (!op && EatAlone('>', "=")) op = ">";
      if (!op) return a;
      std::string cmp = a;  // appended, not a + " " + ...: GCC 12 warns falsely (PR 105329)
      cmp.append(" ").append(op).append(" ").append(Add());
      a = Real(cmp);
    }
  }
  std::string Add() {
    std::string a = Mul();
    for (;;) {
      if (Eat("+"))
        a = "(" + a + " + " + Mul() + ")";
      else if (Eat("-"))
        a = "(" + a + " - " + Mul() + ")";
      else
        return a;
    }
  }
  std::string Mul() {
    std::string a = Unary();
    for (;;) {
      if (Eat("*"))
        a = "(" + a + " * " + Unary() + ")";
      else if (Eat("/"))
        a = "(" + a + " / " + Unary() + ")";
      else
        return a;
    }
  }
  std::string Unary() {
    if (Eat("-")) return "(-" + Unary() + ")";
    if (Eat("+")) return Unary();
    return Pow();
  }
  std::string Pow() {
    std::string a = Primary();
    if (!Eat("^")) return a;
    return Math("pow") + "(" + a + ", " + Unary() + ")";
  }
  std::string Primary() {
    Skip();
    if (i_ >= s_.size()) Fail("the expression ends early");
    const char c = s_[i_];
    if (Eat("(")) {
      std::string e = Ternary();
      if (!Eat(")")) Fail("expected \")\"");
      return "(" + e + ")";
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return Number();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') return Name();
    Fail("unexpected \"" + std::string(1, c) + "\"");
  }
  std::string Number() {
    const char* begin = s_.c_str() + i_;
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (end == begin) Fail("not a number");
    i_ += static_cast<std::size_t>(end - begin);
    return n_.literal(v);
  }
  std::string Name() {
    const std::size_t at = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_'))
      ++i_;
    const std::string id = s_.substr(at, i_ - at);
    Skip();
    if (i_ < s_.size() && s_[i_] == '(') return Call(id);
    if (id == "x1") return n_.x1;
    if (id == "x2") return n_.x2;
    if (id == "_pi") return n_.literal(std::numbers::pi);
    if (id == "_e") return n_.literal(std::numbers::e);
    for (const auto& [name, c_name] : n_.parameters)
      if (name == id) {
        used_.insert(id);
        return c_name;
      }
    i_ = at;
    Fail("unknown name \"" + id + "\"");
  }
  std::vector<std::string> Args() {
    std::vector<std::string> args;
    Eat("(");
    if (Eat(")")) return args;
    do args.push_back(Ternary());
    while (Eat(","));
    if (!Eat(")")) Fail("expected \")\" closing the arguments");
    return args;
  }
  std::string Call(const std::string& f) {
    const std::size_t at = i_;
    const std::vector<std::string> a = Args();
    auto arity = [&](std::size_t n) {
      if (a.size() != n) {
        i_ = at;
        Fail(f + " takes " + std::to_string(n) + " argument(s), got " + std::to_string(a.size()));
      }
    };
    static const char* kLibm[] = {"tan",   "asin",  "acos",  "atan", "sinh", "cosh",  "tanh",
                                  "asinh", "acosh", "atanh", "exp",  "log2", "log10", "sqrt"};
    for (const char* m : kLibm)
      if (f == m) {
        arity(1);
        return Math(f) + "(" + a[0] + ")";
      }
    if (f == "sin" || f == "cos") {
      arity(1);
      helpers_.insert("smc_" + f);
      return "smc_" + f + "(" + a[0] + ")";
    }
    if (f == "ln" || f == "log") return arity(1), Math("log") + "(" + a[0] + ")";
    if (f == "abs") return arity(1), Math("fabs") + "(" + a[0] + ")";
    if (f == "rint") return arity(1), Math("floor") + "(" + a[0] + " + " + n_.literal(0.5) + ")";
    if (f == "sign") {
      arity(1);
      helpers_.insert("smc_sign");
      return "smc_sign(" + a[0] + ")";
    }
    if (f == "atan2") return arity(2), Math("atan2") + "(" + a[0] + ", " + a[1] + ")";
    if (f == "min" || f == "max" || f == "sum" || f == "avg") {
      if (a.empty()) {
        i_ = at;
        Fail(f + " needs at least one argument");
      }
      std::string acc =
          f == "sum" || f == "avg" ? "(" + n_.literal(0.0) + " + " + a[0] + ")" : a[0];
      const std::string helper = f == "min" ? "smc_min2" : "smc_max2";
      for (std::size_t k = 1; k < a.size(); ++k)
        acc = f == "min" || f == "max" ? helper + "(" + acc + ", " + a[k] + ")"
                                       : "(" + acc + " + " + a[k] + ")";
      if (f == "min" || f == "max") helpers_.insert(helper);
      if (f == "avg") acc = "(" + acc + " / " + n_.literal(static_cast<double>(a.size())) + ")";
      return acc;
    }
    i_ = at - f.size();
    Fail("unknown function \"" + f + "\"");
  }

  const std::string& s_;
  const CExpressionNames& n_;
  const std::string& field_;
  std::size_t i_ = 0;
  std::set<std::string> helpers_, used_;
};

}  // namespace

CExpression TranslateExpression(const std::string& expr, const CExpressionNames& names,
                                const std::string& field) {
  return Translator(expr, names, field).Run();
}

}  // namespace smctune
