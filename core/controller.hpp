#pragma once
// A sliding-mode controller as a combination of parts (docs/spec.md section 5):
//
//   surface (NTSM | NFTSM) x reaching law (exponential | second power)
//     x model estimate (exact f, b | RBF f_hat, b_hat) x disturbance compensation (none | observer)
//     + reference filter (none | fd | atd)
//
//   u = -b_hat^{-1} [ f_hat + k d_hat + N(e) + R(s) - x_d'' ]
//
// with N from the surface (surface.hpp), R from the reaching law (reaching_law.hpp), and the
// k d_hat term present only with the observer. The five paper controllers are presets of these
// choices (PaperPreset), never separate code paths.
//
// Reference filters (how the controller obtains x_d, x_d', x_d'' from the sampled reference v_k):
//   kNone: v_k with the clean reference's analytic derivatives (an oracle baseline);
//   kFd:   backward finite differences of the samples: x_d' = (v_k - v_{k-1})/Ts,
//          x_d'' = (v_k - 2 v_{k-1} + v_{k-2})/Ts^2 (zero until enough samples exist) - the paper's
//          case without a filter;
//   kAtd:  the augmented tracking differentiator's outputs (differentiator.hpp).

#include <string>
#include <vector>

#include "core/differentiator.hpp"
#include "core/enum_names.hpp"
#include "core/observer.hpp"
#include "core/rbf.hpp"
#include "core/reaching_law.hpp"
#include "core/surface.hpp"

namespace smctune {

enum class ModelKind { kExact, kRbf };
inline constexpr EnumName<ModelKind> kModelKindNames[] = {{ModelKind::kExact, "exact"},
                                                          {ModelKind::kRbf, "rbf"}};
constexpr EnumTable<ModelKind> EnumNames(ModelKind) { return kModelKindNames; }

enum class ReferenceFilter { kNone, kFd, kAtd };
inline constexpr EnumName<ReferenceFilter> kReferenceFilterNames[] = {
    {ReferenceFilter::kNone, "none"}, {ReferenceFilter::kFd, "fd"}, {ReferenceFilter::kAtd, "atd"}};
constexpr EnumTable<ReferenceFilter> EnumNames(ReferenceFilter) { return kReferenceFilterNames; }

/// How the controller's internal states (RBF weights, observer, differentiator) advance between
/// control instants (core/discrete_realisation.hpp, docs/export.md): kContinuous integrates them
/// with the plant, seeing the state at every integrator stage; kDiscrete advances them from the
/// sampled data only, by one explicit RK4 step of Ts per period (what `smctune export` writes).
enum class Realisation { kContinuous, kDiscrete };
inline constexpr EnumName<Realisation> kRealisationNames[] = {
    {Realisation::kContinuous, "continuous"}, {Realisation::kDiscrete, "discrete"}};
constexpr EnumTable<Realisation> EnumNames(Realisation) { return kRealisationNames; }

struct ControllerConfig {
  std::string name = "custom";  ///< preset name, or "custom"
  SurfaceParams surface;
  ReachingLawParams reaching;
  ModelKind model = ModelKind::kExact;
  RbfParams rbf;  ///< used when model == kRbf
  bool use_observer = false;
  ObserverParams observer;  ///< used when use_observer
  double k = 0.291;         ///< feed-forward gain on d_hat, > 0 (Table 2; observer only)
  ReferenceFilter reference_filter = ReferenceFilter::kFd;
  DifferentiatorParams differentiator;                 ///< used when reference_filter == kAtd
  Realisation realisation = Realisation::kContinuous;  ///< JSON "realisation"

  /// Structural constraints (docs/spec.md section 13) of every part in use. Names the field on
  /// failure.
  bool IsValid(std::string* error) const;
};

/// Inputs of the control law at one control instant.
struct ControlInputs {
  double e1 = 0.0, e2 = 0.0;  ///< tracking errors, rad and rad/s
  double xd_ddot = 0.0;       ///< rad/s^2
  double f_hat = 0.0, b_hat = 1.0, d_hat = 0.0;
};

struct ControlOutput {
  double u = 0.0;
  double s = 0.0;
  double g = 0.0;  ///< ds/de2 at the instant (drives the adaptive laws)
};

/// The control law above. b_hat must be nonzero (the simulator floors it).
ControlOutput ControlLaw(const ControllerConfig& c, const ControlInputs& in);

enum class PaperController { kNtsm, kNftsm, kSpnftsm, kRbfspnftsm, kRbfdospnftsm };
inline constexpr EnumName<PaperController> kPaperControllerNames[] = {
    {PaperController::kNtsm, "NTSM"},
    {PaperController::kNftsm, "NFTSM"},
    {PaperController::kSpnftsm, "SPNFTSM"},
    {PaperController::kRbfspnftsm, "RBFSPNFTSM"},
    {PaperController::kRbfdospnftsm, "RBFDOSPNFTSM"}};
constexpr EnumTable<PaperController> EnumNames(PaperController) { return kPaperControllerNames; }

/// The paper's Table 2 gains with the unstated settings of docs/spec.md section 15.
ControllerConfig PaperPreset(PaperController which);
/// Case-insensitive lookup of a paper controller's name (the field is "controller"); throws
/// InputError listing the valid names otherwise.
inline PaperController PaperControllerFromString(const std::string& name) {
  return FromString<PaperController>(name, "controller", /*ignore_case=*/true);
}
/// The five paper controllers in Table 3 order (the order of kPaperControllerNames).
const std::vector<PaperController>& AllPaperControllers();

/// FromString for the field realisation.
inline Realisation RealisationFromString(const std::string& s) {
  return FromString<Realisation>(s, "realisation");
}

/// FromString for the field reference_filter (results/json_io.cpp calls it by this name).
inline ReferenceFilter ReferenceFilterFromString(const std::string& s) {
  return FromString<ReferenceFilter>(s, "reference_filter");
}

}  // namespace smctune
