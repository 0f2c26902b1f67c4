#pragma once
// Sliding surfaces on the tracking errors e1 = x1 - x_d (rad), e2 = x2 - x_d' (rad/s)
// (docs/spec.md section 3, paper eqs. 2 and 51). Differentiating s along a trajectory gives, for
// both surfaces, s' = G(e) (e2' + N(e)) with G = ds/de2 >= 0:
//
//   NTSM:   s = e1 + (1/beta) sig^{q/p}(e2)
//           G = (q/p)/beta |e2|^{q/p-1}
//           N = beta (p/q) sig^{2-q/p}(e2)
//
//   NFTSM:  s = e1 + alpha1 sig^gamma(e1) + alpha2 sig^{q/p}(e2)
//           G = alpha2 (q/p) |e2|^{q/p-1}
//           N = (1/alpha2) (p/q) sig^{2-q/p}(e2) (1 + alpha1 gamma |e1|^{gamma-1})
//
// G multiplies everything the controller injects (and drives the RBF adaptive laws); N is the
// term the equivalent control cancels (control law, docs/spec.md section 5). With 1 < q/p < 2
// every exponent is positive, so neither surface is singular at e2 = 0.

#include <string>

#include "core/enum_names.hpp"

namespace smctune {

enum class SurfaceKind { kNtsm, kNftsm };
inline constexpr EnumName<SurfaceKind> kSurfaceKindNames[] = {{SurfaceKind::kNtsm, "ntsm"},
                                                              {SurfaceKind::kNftsm, "nftsm"}};
constexpr EnumTable<SurfaceKind> EnumNames(SurfaceKind) { return kSurfaceKindNames; }

struct SurfaceParams {
  SurfaceKind kind = SurfaceKind::kNftsm;
  double alpha1 = 0.1;            ///< NFTSM, > 0 (Table 2)
  double alpha2 = 0.02;           ///< NFTSM, > 0 (Table 2)
  double gamma = 27.0 / 19.0;     ///< NFTSM, gamma > q/p (Table 2)
  double q_over_p = 21.0 / 19.0;  ///< both, 1 < q/p < 2 (Table 2)
  double beta = 10.0;             ///< NTSM, > 0 (Table 2)

  /// Checks the structural constraints of docs/spec.md section 13 for the fields this kind uses.
  bool IsValid(std::string* error) const;
};

/// s, G = ds/de2 and N at one error pair.
struct SurfaceEval {
  double s = 0.0;
  double g = 0.0;  ///< ds/de2 >= 0
  double n = 0.0;  ///< cancellation term of the equivalent control
};

/// s and G at (e1, e2); N too when with_n (the control law needs it, the adaptive laws do not).
SurfaceEval EvalSurface(const SurfaceParams& p, double e1, double e2, bool with_n);

}  // namespace smctune
