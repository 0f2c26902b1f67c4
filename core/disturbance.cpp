#include "core/disturbance.hpp"

#include <cmath>
#include <utility>

#include "core/expression_compile.hpp"
#include "core/math.hpp"
#include "core/plant_expression.hpp"

namespace smctune {

bool Disturbance::IsValid(std::string* error) const {
  if (!CheckFinite(error, "disturbance.state_gain", state_gain) ||
      !CheckFinite(error, "disturbance.amplitude", amplitude) ||
      !CheckFinite(error, "disturbance.omega", omega) ||
      !CheckFinite(error, "disturbance.offset", offset))
    return false;
  if (expression.empty() != !program) {
    if (error) *error = "disturbance.expression: set by SetExpression (the text and its program)";
    return false;
  }
  return true;
}

void Disturbance::SetExpression(std::string text, const std::string& path) {
  if (text.empty()) {
    expression.clear();
    program.reset();
    return;
  }
  auto p = std::make_shared<ExpressionProgram>();
  expression_detail::Compile(ExpressionPlantSpec{}, path, "expression", text, p.get());
  expression = std::move(text);
  program = std::move(p);
}

double Disturbance::ExpressionPart(double t, double x1, double x2) const {
  if (!program) return 0.0;
  double e;
  program->Run(x1, x2, t, &e);
  return e;
}

}  // namespace smctune
