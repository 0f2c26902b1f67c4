#include "core/controller.hpp"

#include <algorithm>
#include <cctype>

#include "core/math.hpp"
#include "core/parameters.hpp"

namespace smctune {

bool ControllerConfig::IsValid(std::string* error) const {
  // Every scalar rule lives in the parameter table; the RBF node arrays are not scalars.
  if (model == ModelKind::kRbf && !rbf.NodesAreValid(error)) return false;
  return ValidateParameters(*this, error);
}

ControlOutput ControlLaw(const ControllerConfig& c, const ControlInputs& in) {
  const SurfaceEval se = EvalSurface(c.surface, in.e1, in.e2, /*with_n=*/true);
  double bracket = in.f_hat + se.n + ReachingTerm(c.reaching, se.s) - in.xd_ddot;
  if (c.use_observer) bracket += c.k * in.d_hat;
  return {-bracket / in.b_hat, se.s, se.g};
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
  static const std::vector<PaperController> all = {
      PaperController::kNtsm, PaperController::kNftsm, PaperController::kSpnftsm,
      PaperController::kRbfspnftsm, PaperController::kRbfdospnftsm};
  return all;
}

std::string ToString(PaperController c) {
  switch (c) {
    case PaperController::kNtsm:
      return "NTSM";
    case PaperController::kNftsm:
      return "NFTSM";
    case PaperController::kSpnftsm:
      return "SPNFTSM";
    case PaperController::kRbfspnftsm:
      return "RBFSPNFTSM";
    case PaperController::kRbfdospnftsm:
      return "RBFDOSPNFTSM";
  }
  return "?";
}

PaperController PaperControllerFromString(const std::string& name) {
  std::string up = name;
  std::transform(up.begin(), up.end(), up.begin(),
                 [](unsigned char ch) { return std::toupper(ch); });
  for (PaperController c : AllPaperControllers())
    if (ToString(c) == up) return c;
  throw InputError("controller \"" + name +
                   "\" is not one of: NTSM, NFTSM, SPNFTSM, RBFSPNFTSM, RBFDOSPNFTSM");
}

std::string ToString(ModelKind m) { return m == ModelKind::kExact ? "exact" : "rbf"; }

std::string ToString(ReferenceFilter f) {
  switch (f) {
    case ReferenceFilter::kNone:
      return "none";
    case ReferenceFilter::kFd:
      return "fd";
    case ReferenceFilter::kAtd:
      return "atd";
  }
  return "?";
}

ReferenceFilter ReferenceFilterFromString(const std::string& s) {
  if (s == "none") return ReferenceFilter::kNone;
  if (s == "fd") return ReferenceFilter::kFd;
  if (s == "atd") return ReferenceFilter::kAtd;
  throw InputError("reference_filter = \"" + s + "\" is not one of: none, fd, atd");
}

}  // namespace smctune
