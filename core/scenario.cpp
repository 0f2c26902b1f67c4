#include "core/scenario.hpp"

#include <cmath>
#include <numbers>
#include <tuple>
#include <type_traits>

#include "core/math.hpp"

namespace smctune {

std::shared_ptr<const Plant> MakePlant(const PlantSpec& spec, const std::string& path) {
  return std::visit(
      [&](const auto& p) -> std::shared_ptr<const Plant> {
        using T = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<T, InvertedPendulum::Params>) {
          std::string err;
          if (!p.IsValid(&err, path)) throw InputError(err);
          return std::make_shared<InvertedPendulum>(p);
        } else {
          return SharedExpressionPlant(p, path);  // compiled once, immutable
        }
      },
      spec);
}

bool IsValid(const PlantSpec& spec, const std::string& path, std::string* error) {
  return std::visit([&](const auto& p) { return p.IsValid(error, path); }, spec);
}

std::string PlantTypeName(const PlantSpec& spec) {
  return std::visit(
      [](const auto& p) -> std::string {
        using T = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<T, InvertedPendulum::Params>)
          return "inverted_pendulum";
        else
          return "expression";
      },
      spec);
}

long Scenario::Steps() const { return std::lround(duration / sample_time); }

namespace {

// A plant spec against the initial state: the pendulum starts upright (only checked for the
// true plant); an expression plant compiles, has finite f and b at x0 and (true plant) starts
// inside its valid region.
bool CheckPlantAtX0(const PlantSpec& spec, const std::string& path, bool true_plant,
                    const std::array<double, 2>& x0, std::string* error) {
  if (const auto* p = std::get_if<InvertedPendulum::Params>(&spec)) {
    if (!p->IsValid(error, path)) return false;
    if (true_plant && !(std::abs(x0[0]) < std::numbers::pi / 2))
      return Fail(error, "scenario.x0[0]", x0[0], "|x0[0]| < pi/2 (the pendulum starts upright)");
    return true;
  }
  std::shared_ptr<const Plant> plant;
  try {
    plant = MakePlant(spec, path);  // compiles once (IsValid would compile a second time)
  } catch (const InputError& e) {
    if (error) *error = e.what();
    return false;
  }
  std::string x0_text = "[";  // appended, not "[" + ...: GCC 12 warns falsely (PR 105329)
  x0_text += FormatValue(x0[0]) + ", " + FormatValue(x0[1]) + "]";
  if (plant->ReadsTime()) x0_text += " and t = 0";
  const PlantTerms pt = plant->Eval(x0[0], x0[1], 0.0);
  const auto& e = std::get<ExpressionPlantSpec>(spec);
  for (const auto& [key, text, value] : {std::tuple{"f", e.f, pt.f}, std::tuple{"b", e.b, pt.b}})
    if (!std::isfinite(value)) {
      if (error)
        *error = path + "." + key + " = \"" + text + "\" evaluates to " + FormatValue(value) +
                 " at x0 = " + x0_text + " (must be finite)";
      return false;
    }
  // b = 0 at the start leaves u without effect: every control law divides by b, so the run
  // would only end non_finite. Refused here, with b's value.
  if (pt.b == 0.0) {
    if (error)
      *error = path + ".b = \"" + e.b + "\" evaluates to 0 at x0 = " + x0_text +
               ": the plant is uncontrollable there (b must be non-zero)";
    return false;
  }
  if (true_plant && !plant->IsInValidRegion(x0[0], x0[1], 0.0)) {
    if (error)
      *error = "scenario.x0 = " + x0_text + " is outside " + path + ".valid = \"" + e.valid + "\"";
    return false;
  }
  return true;
}

}  // namespace

bool Scenario::IsValid(std::string* error) const {
  if (!CheckFinite(error, "scenario.x0[0]", x0[0]) || !CheckFinite(error, "scenario.x0[1]", x0[1]))
    return false;
  if (!CheckPlantAtX0(plant, "scenario.plant", true, x0, error)) return false;
  if (design_model && !CheckPlantAtX0(*design_model, "scenario.design_model", false, x0, error))
    return false;
  if (!disturbance.IsValid(error) || !reference.IsValid(error)) return false;
  if (!CheckPositive(error, "scenario.duration", duration) ||
      !CheckPositive(error, "scenario.sample_time", sample_time) ||
      !CheckNonNegative(error, "scenario.noise.eta", noise_eta))
    return false;
  if (sample_time > duration)
    return Fail(error, "scenario.sample_time", sample_time,
                "sample_time <= duration (= " + FormatValue(duration) + ")");
  const double ratio = duration / sample_time;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio)
    return Fail(error, "scenario.duration", duration,
                "duration must be a whole number of sample periods (sample_time = " +
                    FormatValue(sample_time) + ")");
  if (!CheckNonNegative(error, "scenario.metrics.t0", metrics.t0) ||
      !CheckPositive(error, "scenario.metrics.arrival_band", metrics.arrival_band))
    return false;
  if (metrics.t0 >= duration)
    return Fail(error, "scenario.metrics.t0", metrics.t0,
                "t0 < duration (= " + FormatValue(duration) + ")");
  return actuator.IsValid(error) && sensor.IsValid(error);
}

std::shared_ptr<const Plant> Scenario::MakePlant() const { return smctune::MakePlant(plant); }

std::shared_ptr<const Plant> Scenario::MakeDesignPlant() const {
  return smctune::MakePlant(DesignModelSpec());
}

const std::vector<std::string>& BuiltinScenarioNames() {
  static const std::vector<std::string> names = {"paper-4.1", "paper-4.2"};
  return names;
}

Scenario BuiltinScenario(const std::string& name) {
  Scenario s;
  s.name = name;
  s.x0 = {std::numbers::pi / 60.0, 0.0};  // section 4.1
  s.duration = 8.0;
  s.sample_time = 1e-3;
  s.disturbance = Disturbance{};  // sin x1 + 5 sin(pi t), section 4.1
  if (name == "paper-4.1") {
    s.reference = ReferenceSpec{};  // the constant 0
    return s;
  }
  if (name == "paper-4.2") {
    s.reference = ReferenceSpec{};
    s.reference.kind = ReferenceKind::kPaperEq58;
    s.noise_eta = 1e-4;  // section 4.2
    s.noise_seed = 1;
    return s;
  }
  throw InputError("scenario \"" + name + "\" is not a built-in (paper-4.1, paper-4.2) or a file");
}

}  // namespace smctune
