#include "core/reference.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/excerpt.hpp"
#include "core/expression_compile.hpp"
#include "core/math.hpp"
#include "core/plant_expression.hpp"

namespace smctune {

namespace {
constexpr double kPi = std::numbers::pi;

// Ramp of eq. 58 with direction dir = +1 or -1 and constant c: dir*(0.5 t - sin(2 pi t)/(4 pi)) +
// c.
RefSample Ramp(double t, double dir, double c) {
  const double w = 2.0 * kPi * t;
  return {dir * (0.5 * t - std::sin(w) / (4.0 * kPi)) + c, dir * 0.5 * (1.0 - std::cos(w)),
          dir * kPi * std::sin(w)};
}

RefSample PaperEq58(double t) {
  if (t < 0.0 || t >= 8.0) return {};
  if (t < 1.0) return Ramp(t, +1.0, 0.0);
  if (t < 2.0) return {0.5, 0.0, 0.0};
  if (t < 3.0) return Ramp(t, -1.0, 1.5);
  if (t < 4.0) return {};
  if (t < 5.0) return Ramp(t, -1.0, 2.0);
  if (t < 6.0) return {-0.5, 0.0, 0.0};
  if (t < 7.0) return Ramp(t, +1.0, -3.5);
  return {};
}

RefSample Table(const std::vector<std::array<double, 2>>& p, double t) {
  if (t <= p.front()[0]) return {p.front()[1], 0.0, 0.0};
  if (t >= p.back()[0]) return {p.back()[1], 0.0, 0.0};
  // The segment [t_j, t_j+1) that holds t: the first point with t_j+1 > t.
  const auto hi = std::upper_bound(
      p.begin(), p.end(), t, [](double v, const std::array<double, 2>& q) { return v < q[0]; });
  const auto& b = *hi;
  const auto& a = *(hi - 1);
  const double slope = (b[1] - a[1]) / (b[0] - a[0]);
  return {a[1] + slope * (t - a[0]), slope, 0.0};
}
}  // namespace

bool ReferenceKeyApplies(std::string_view key, ReferenceKind kind) {
  for (const ReferenceKey& k : kReferenceKeys)
    if (k.key == key) return (k.kinds & KindBit(kind)) != 0;
  return false;
}

void ReferenceSpec::SetExpression(std::string x, std::string x_dot, std::string x_ddot,
                                  const std::string& path) {
  auto p = std::make_shared<ExpressionProgram>();
  const ExpressionPlantSpec no_parameters;
  for (const auto& [key, text] : {std::pair<const char*, const std::string*>{"expression", &x},
                                  {"dot", &x_dot},
                                  {"ddot", &x_ddot}}) {
    if (text->empty()) {
      if (p->outputs == 0) throw InputError(path + ".expression is empty");
      continue;
    }
    expression_detail::Compile(no_parameters, path, key, *text, p.get());
    if (p->reads_state)
      throw InputError(path + "." + key + " = \"" +
                       Excerpt(*text, expression_detail::kQuotedExpressionBytes) +
                       "\" reads the state: a reference is a function of t alone");
  }
  kind = ReferenceKind::kExpression;
  expression = std::move(x);
  dot = std::move(x_dot);
  ddot = std::move(x_ddot);
  compiled.program = std::move(p);
}

namespace {

// A kExpression reference: its program's results at t, the missing derivatives by central
// differences.
RefSample EvalExpression(const ReferenceSpec& r, double t) {
  const ExpressionProgram& p = *r.compiled.program;
  double out[3] = {0.0, 0.0, 0.0};
  p.Run(0.0, 0.0, t, out);
  RefSample s{out[0], 0.0, 0.0};
  int next = 1;
  constexpr double h = kReferenceDiffStep;
  double before[3] = {0.0, 0.0, 0.0}, after[3] = {0.0, 0.0, 0.0};
  if (r.dot.empty() || r.ddot.empty()) {
    p.Run(0.0, 0.0, t - h, before);
    p.Run(0.0, 0.0, t + h, after);
  }
  s.r_dot = r.dot.empty() ? (after[0] - before[0]) / (2.0 * h) : out[next++];
  s.r_ddot = r.ddot.empty() ? (after[0] - 2.0 * s.r + before[0]) / (h * h) : out[next];
  return s;
}

}  // namespace

RefSample ReferenceSpec::Eval(double t) const {
  switch (kind) {
    case ReferenceKind::kConstant:
      return {value, 0.0, 0.0};
    case ReferenceKind::kPaperEq58:
      return PaperEq58(t);
    case ReferenceKind::kStep:
      return {t < time ? value : value + size, 0.0, 0.0};
    case ReferenceKind::kRamp:
      return t < time ? RefSample{value, 0.0, 0.0}
                      : RefSample{value + slope * (t - time), slope, 0.0};
    case ReferenceKind::kSine: {
      RefSample out{value, 0.0, 0.0};
      for (const SineTerm& s : sines) {
        const double w = 2.0 * kPi * s.frequency;
        const double sn = std::sin(w * t + s.phase), cs = std::cos(w * t + s.phase);
        out.r += s.amplitude * sn;
        out.r_dot += s.amplitude * w * cs;
        out.r_ddot -= s.amplitude * w * w * sn;
      }
      return out;
    }
    case ReferenceKind::kTable:
      return Table(points, t);
    case ReferenceKind::kExpression:
      return EvalExpression(*this, t);
  }
  return {};  // unreachable: the switch names every kind
}

bool ReferenceSpec::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& msg) {
    if (error) *error = msg;
    return false;
  };
  if (!CheckFinite(error, "reference.value", value) ||
      !CheckNonNegative(error, "reference.time", time) ||
      !CheckFinite(error, "reference.size", size) || !CheckFinite(error, "reference.slope", slope))
    return false;
  if (kind == ReferenceKind::kSine) {
    if (sines.empty()) return fail("reference.sines is empty: a sine reference needs one term");
    if (sines.size() > kMaxSineTerms)
      return fail("reference.sines has " + std::to_string(sines.size()) + " terms, more than " +
                  std::to_string(kMaxSineTerms));
  }
  for (std::size_t i = 0; i < sines.size(); ++i) {
    const std::string at = "reference.sines[" + std::to_string(i) + "]";
    if (!CheckFinite(error, at + ".amplitude", sines[i].amplitude) ||
        !CheckPositive(error, at + ".frequency", sines[i].frequency) ||
        !CheckFinite(error, at + ".phase", sines[i].phase))
      return false;
  }
  if (kind == ReferenceKind::kTable) {
    if (points.empty()) return fail("reference.points is empty: a table reference needs a point");
    if (points.size() > kMaxTablePoints)
      return fail("reference.points has " + std::to_string(points.size()) + " points, more than " +
                  std::to_string(kMaxTablePoints));
  }
  if (kind == ReferenceKind::kExpression && (expression.empty() || !compiled.program))
    return fail("reference.expression: an expression reference is made by SetExpression");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string at = "reference.points[" + std::to_string(i) + "]";
    if (!CheckFinite(error, at + "[0]", points[i][0]) ||
        !CheckFinite(error, at + "[1]", points[i][1]))
      return false;
    if (i > 0 && !(points[i][0] > points[i - 1][0]))
      return Fail(error, at + "[0]", points[i][0],
                  "strictly increasing time (the point before is at t = " +
                      FormatValue(points[i - 1][0]) + ")");
  }
  return true;
}

double NoiseSource::Next() {
  return 2.0 * UnitFraction(SplitMixFinalise(state_ += kSplitMixGamma)) - 1.0;
}

}  // namespace smctune
