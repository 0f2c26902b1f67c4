// Lane-wise helpers of the lane kernel (core/batch_kernel_impl.hpp, which includes this file once
// per instruction set with SMCTUNE_LANE_NS and SMCTUNE_LANE_ARCH defined; no include guard):
// loads and stores, and the pendulum's parameters. The math and the laws are core/law_math.hpp's
// and core/law_parts.hpp's.

#include <xsimd/xsimd.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "core/batch_kernel.hpp"
#include "core/law_parts.hpp"

#include "core/batch_kernel_vec.hpp"

namespace smctune::lanes::SMCTUNE_LANE_NS {
namespace {

static_assert(kW <= kMaxLanes);

B Load(const double* p) { return LoadB(p); }
void Store(const B& b, double* p) { StoreB(b, p); }

// The built-in pendulum's parameters per lane (law::PendulumTerms).
struct Pendulum {
  B g, mp, l, inv_m;
  void Eval(const B& x2, const B& s, const B& c, B* f, B* b) const {
    law::PendulumTerms(g, mp, l, inv_m, x2, s, c, f, b);
  }
};

}  // namespace
}  // namespace smctune::lanes::SMCTUNE_LANE_NS
