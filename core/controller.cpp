#include "core/controller.hpp"

#include "core/law_parts.hpp"
#include "core/math.hpp"
#include "core/parameter_table.hpp"

namespace smctune {

bool ControllerConfig::IsValid(std::string* error) const {
  // Every scalar rule lives in the parameter table; the RBF node arrays are not scalars.
  if (model == ModelKind::kRbf && !rbf.NodesAreValid(error)) return false;
  return ValidateParameters(*this, error);
}

ControlOutput ControlLaw(const ControllerConfig& c, const ControlInputs& in) {
  const GainArray g = GainsOf(c);
  const law::ControlOut<double> out =
      law::Control(law::StructureOf(c), g.data(),
                   law::ControlIn<double>{in.e1, in.e2, in.xd_ddot, in.f_hat, in.b_hat, in.d_hat});
  return {out.u, out.s, out.g};
}

law::Structure law::StructureOf(const ControllerConfig& c) {
  Structure s;
  s.surface = c.surface.kind;
  s.reaching = c.reaching.kind;
  s.model = c.model;
  s.observer = c.use_observer;
  s.observer_model = c.observer.model;
  s.filter = c.reference_filter;
  s.nodes = c.model == ModelKind::kRbf ? static_cast<int>(c.rbf.nodes()) : 0;
  return s;
}

ControllerConfig PaperPreset(PaperController which) {
  ControllerConfig c;
  c.name = ToString(which);
  c.surface = SurfaceParams{};  // NFTSM: alpha1 0.1, alpha2 0.02, gamma 27/19, q/p 21/19
  c.reaching = ReachingLawParams{};
  switch (which) {
    case PaperController::kNtsm:
      c.surface.kind = SurfaceKind::kNtsm;           // q/p 21/19, beta 10
      c.reaching.kind = ReachingKind::kExponential;  // w 1000, rho 1
      break;
    case PaperController::kNftsm:
      c.reaching.kind = ReachingKind::kExponential;
      break;
    case PaperController::kSpnftsm:
      break;  // k3 100, k4 1, c2 0.5, c3 1.5
    case PaperController::kRbfspnftsm:
      c.model = ModelKind::kRbf;
      break;
    case PaperController::kRbfdospnftsm:
      c.model = ModelKind::kRbf;
      c.use_observer = true;
      c.reaching.k4 = 0.1;  // Table 2
      c.k = 0.291;          // Table 2
      break;
  }
  return c;
}

const std::vector<PaperController>& AllPaperControllers() {
  static const std::vector<PaperController> all = [] {
    std::vector<PaperController> v;
    for (const auto& n : kPaperControllerNames) v.push_back(n.value);
    return v;
  }();
  return all;
}

}  // namespace smctune
