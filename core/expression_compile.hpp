#pragma once
// Internal to core/plant_expression.cpp and core/expression_compile.cpp: compiling one
// expression of an expression plant into its postfix program, and the name rules of its
// parameters.

#include <cstddef>
#include <string>

#include "core/plant_expression.hpp"

namespace smctune::expression_detail {

/// The longest expression text an error message quotes (the position says where the error is).
inline constexpr std::size_t kQuotedExpressionBytes = 120;

/// Letters, digits and _, not starting with a digit.
bool IsIdentifier(const std::string& s);
/// True for the names muParser predefines (functions such as sin, constants _pi, _e).
bool IsBuiltInName(const std::string& name);
/// Compiles text (field key of the plant at path) with muParser and appends its program to out;
/// throws InputError naming "<path>.<key>" and quoting at most an excerpt of the text.
void Compile(const ExpressionPlantSpec& spec, const std::string& path, const char* key,
             const std::string& text, ExpressionProgram* out);

}  // namespace smctune::expression_detail
