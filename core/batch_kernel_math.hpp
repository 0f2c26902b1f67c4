// Lane-wise helpers of the lane kernel (core/batch_kernel_impl.hpp, which includes this file once
// per instruction set with SMCTUNE_LANE_NS and SMCTUNE_LANE_ARCH defined; no include guard):
// loads and stores, and the pendulum's f and b. The math is the law's (core/law_math.hpp).

#include <xsimd/xsimd.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "core/batch_kernel.hpp"
#include "core/law_math.hpp"

#include "core/batch_kernel_vec.hpp"

namespace smctune::lanes::SMCTUNE_LANE_NS {
namespace {

static_assert(kW <= kMaxLanes);

B Load(const double* p) { return LoadB(p); }
void Store(const B& b, double* p) { StoreB(b, p); }

// InvertedPendulum::EvalWithSin.
struct Pendulum {
  B g, mp, l, inv_m;
  void Eval(const B& x2, const B& s, const B& c, B* f, B* b) const {
    const B inv_den = 1.0 / (l * (4.0 / 3.0 - mp * c * c * inv_m));
    *f = (g * s - mp * l * x2 * x2 * c * s * inv_m) * inv_den;
    *b = c * inv_m * inv_den;
  }
};

}  // namespace
}  // namespace smctune::lanes::SMCTUNE_LANE_NS
