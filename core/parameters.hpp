#pragma once
// The parameter table of the gain set: one descriptor per scalar a gain-set JSON holds
// (gains.*, observer.*, rbf.* scalars, differentiator.*). Everything else derives from it:
// the parts' IsValid messages, the JSON reader and writer (results/gain_set_json.cpp), --set,
// the tuner's parameter space (--free, --bounds, default bounds) and docs/parameters.md
// (`smctune params --markdown`). Structure choices (surface kind, reaching law, model,
// observer on/off, reference filter, observer.model) and the RBF arrays (rbf.centres,
// rbf.widths) are not table entries.
//
// A rule has two parts:
//   domain       a one-field interval, e.g. 0 < c2 < 1, alpha1 > 0, r1 >= 0 (or only "finite");
//   greater_than the name of another entry this one must exceed (gamma > q_over_p). The tuner
//                searches such an entry as an offset delta = value - other with delta > 0, so
//                that no candidate breaks the rule; its tuning bounds are bounds on delta.
// Every rule is stated here once; messages read "<path> = <value> violates <rule>", the rule
// written with the entry's name ("gains.c2 = 1.2 violates 0 < c2 < 1").
//
// Adding a gain: add the field to its struct, add one row to the table (core/parameter_table.hpp),
// write its formula in the law (core/law_parts.hpp, reading it as g[GainIndex("name")]) and
// regenerate docs/parameters.md (`smctune params --markdown > docs/parameters.md`).

#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/controller.hpp"

namespace smctune {

/// Search scale of a tuned parameter: linear value = lo + u (hi - lo), log value = lo (hi/lo)^u.
enum class Scale { kLinear, kLog };
std::string ToString(Scale s);

/// The part of the controller a parameter belongs to (whose IsValid checks it).
enum class Part { kSurface, kReachingLaw, kController, kObserver, kRbf, kDifferentiator };

/// One-field domain lo (<|<=) v (<|<=) hi; infinite ends are open. Values must be finite and
/// not subnormal (0 < |v| < DBL_MIN: a gain whose reciprocal overflows).
struct Domain {
  double lo = -std::numeric_limits<double>::infinity();
  bool lo_closed = false;
  double hi = std::numeric_limits<double>::infinity();
  bool hi_closed = false;

  bool Contains(double v) const;
  /// "0 < c2 < 1", "alpha1 > 0", "r1 >= 0"; "" when the domain is the whole real line.
  std::string Rule(std::string_view name) const;
  static constexpr Domain Positive() { return {0.0, false}; }
  static constexpr Domain NonNegative() { return {0.0, true}; }
  static constexpr Domain Open(double lo, double hi) { return {lo, false, hi, false}; }
  static constexpr Domain Above(double lo) { return {lo, false}; }
  static constexpr Domain Real() { return {}; }
};

/// Which structures use a parameter; an unset field means "any".
struct UsedBy {
  std::optional<SurfaceKind> surface;
  std::optional<ReachingKind> reaching;
  std::optional<ModelKind> model;
  bool observer = false;  ///< true: only with the observer
  std::optional<ReferenceFilter> reference_filter;

  static constexpr UsedBy Any() { return {}; }
  static constexpr UsedBy Surface(SurfaceKind k) {
    UsedBy u;
    u.surface = k;
    return u;
  }
  static constexpr UsedBy Reaching(ReachingKind k) {
    UsedBy u;
    u.reaching = k;
    return u;
  }
  static constexpr UsedBy Observer() {
    UsedBy u;
    u.observer = true;
    return u;
  }
  static constexpr UsedBy Model(ModelKind m) {
    UsedBy u;
    u.model = m;
    return u;
  }
  static constexpr UsedBy Filter(ReferenceFilter f) {
    UsedBy u;
    u.reference_filter = f;
    return u;
  }
};

/// Default tuning bounds and scale (for an offset parameter: bounds on the offset).
struct TuningDefaults {
  double lo = 0.0;
  double hi = 1.0;
  Scale scale = Scale::kLinear;
  bool free_by_default = false;  ///< in the default --free set where it applies
};

/// Reads and writes one double inside a ControllerConfig. Built from one generic lambda
/// `[](auto& c) -> auto& { return c.surface.alpha1; }` that serves both constnesses.
struct Accessor {
  double& (*ref)(ControllerConfig&) = nullptr;
  const double& (*cref)(const ControllerConfig&) = nullptr;
  constexpr Accessor() = default;
  /// F: a stateless generic lambda `[](auto& c) -> auto& { return c.x; }` (default-constructible
  /// in C++20); instantiated here for both constnesses, which GCC and clang both accept.
  template <class F>
  constexpr Accessor(F)  // NOLINT: implicit by design (table rows)
      : ref([](ControllerConfig& c) -> double& { return F{}(c); }),
        cref([](const ControllerConfig& c) -> const double& { return F{}(c); }) {}
};

struct ParameterInfo {
  std::string_view name;     ///< parameter-space name (--free, --bounds): "k3", "observer.R", "r1"
  std::string_view path;     ///< JSON path: "gains.k3", "observer.R", "rbf.r1"
  std::string_view unit;     ///< SI-style unit text ("1" for dimensionless)
  std::string_view meaning;  ///< one line
  Part part = Part::kController;
  UsedBy used_by;
  Domain domain;
  std::string_view greater_than;  ///< "" or the name of an entry this one must exceed
  TuningDefaults tuning;
  Accessor field;

  double Get(const ControllerConfig& c) const { return field.cref(c); }
  void Set(ControllerConfig& c, double v) const { field.ref(c) = v; }
  std::string_view Block() const;  ///< "gains", "observer", "rbf", "differentiator"
  std::string_view Key() const;    ///< the JSON key inside the block: "k3", "R"
  /// The whole rule as text: domain and relation ("gamma > q_over_p"), "finite" if none.
  std::string RuleText() const;
};

/// The table, in JSON order (gains, observer, rbf, differentiator).
std::span<const ParameterInfo> GainParameters();
/// The entry with this name or JSON path ("k3" or "gains.k3"), nullptr if none.
const ParameterInfo* FindParameter(std::string_view name_or_path);
/// The entry with this name; aborts the program if there is none (table-internal references).
const ParameterInfo& ParameterNamed(std::string_view name);

/// Why p does not apply to c's structure ("to surface ntsm", "to reaching_law exponential",
/// "without the observer (structure.observer = false)", "to model exact",
/// "to reference_filter fd"), or "" when it applies.
std::string WhyNotApplicable(const ParameterInfo& p, const ControllerConfig& c);
bool AppliesTo(const ParameterInfo& p, const ControllerConfig& c);
/// "all", or e.g. "surface nftsm", "reaching_law second_power, observer", "model rbf".
std::string UsedByText(const UsedBy& u);

/// Checks one value against p's domain (finiteness and interval; not the relation).
bool CheckDomain(const ParameterInfo& p, double v, std::string* error);
/// Checks every entry that applies to c (filtered to one part if part is given): first every
/// domain, then every relation, so that a relation is only judged between valid values.
/// The message names the path, the value and the rule.
bool ValidateParameters(const ControllerConfig& c, std::string* error,
                        std::optional<Part> part = std::nullopt);

/// docs/parameters.md: one table row per entry, generated (tests compare the committed file).
std::string ParametersMarkdown();

}  // namespace smctune
