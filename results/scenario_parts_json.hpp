#pragma once
// The "reference" and "units" objects of a scenario JSON (layout: results/json_io.hpp), read and
// written for ScenarioToJson, ScenarioFromJson and SignalUnitsOf (results/json_io.cpp).

#include <string>

#include "core/reference.hpp"
#include "core/units.hpp"
#include "results/json_detail.hpp"
#include "results/json_io.hpp"

namespace smctune::json_detail {

/// Reads "units" over u; x2's unit, when not given, follows a given x1 or t as x1/t. Throws
/// InputError naming scenario.units.KEY.
SignalUnits UnitsFromJson(const Json& j, SignalUnits u);
/// Every key of the units object.
Json UnitsToJson(const SignalUnits& u);
/// The reference object with the keys its kind uses (a table as points, never a file).
Json ReferenceToJson(const ReferenceSpec& r);
/// Reads a reference object; a relative reference.file resolves against dir. Throws InputError
/// naming scenario.reference.KEY.
ReferenceSpec ReferenceFromJson(const Json& j, const std::string& dir);

}  // namespace smctune::json_detail
