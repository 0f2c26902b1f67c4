// Lane-wise helpers of the lane kernel (core/batch_kernel_impl.hpp, which includes this file once
// per instruction set with SMCTUNE_LANE_NS and SMCTUNE_LANE_ARCH defined; no include guard):
// loads and stores, and the pendulum's parameters. The math and the laws are core/law_math.hpp's
// and core/law_parts.hpp's.

#include <xsimd/xsimd.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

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

// The lane-by-lane calls of an expression program (law::RunExpression): each lane calls the
// scalar program's function.
SMCTUNE_LANE_INLINE B CallEach(law::ExprFn1 f, const B& x) {
  alignas(64) double v[kW];
  Store(x, v);
  for (int i = 0; i < kW; ++i) v[i] = f(v[i]);
  return Load(v);
}
SMCTUNE_LANE_INLINE B CallEach(law::ExprFn2 f, const B& x, const B& y) {
  alignas(64) double a[kW], b[kW];
  Store(x, a);
  Store(y, b);
  for (int i = 0; i < kW; ++i) a[i] = f(a[i], b[i]);
  return Load(a);
}

// An expression program per lane (law::RunExpression): the instructions shared, the constants per
// lane.
struct ExprLaw {
  const law::ExprInstr* code = nullptr;  // null: no program
  int size = 0;
  bool sincos_x2 = false;
  std::vector<B> consts;

  ExprLaw() = default;
  explicit ExprLaw(const ExprSetup& e) : code(e.code), size(e.size), sincos_x2(e.sincos_x2) {
    for (int j = 0; j < (code ? e.slots : 0); ++j) consts.push_back(Load(e.consts + j * kMaxLanes));
  }
  /// Runs the program at (x1, x2, t), given sin and cos of x1; its results are left at
  /// stack[0, outputs) (stack: the program's depth).
  SMCTUNE_LANE_INLINE void Run(const B& x1, const B& x2, const B& t, const B& s, const B& c,
                               B* stack) const {
    const B x[3] = {x1, x2, t};
    B sc[2] = {s, B(0.0)}, cc[2] = {c, B(1.0)};
    if (sincos_x2) law::SinCosSmall(x2, &sc[1], &cc[1]);
    law::RunExpression(code, size, consts.data(), x, sc, cc, stack);
  }
};

// A plant's f and b per lane: the built-in pendulum or an expression program.
struct PlantLaw {
  Pendulum pendulum;
  ExprLaw expr;

  PlantLaw() = default;
  PlantLaw(const Pendulum& p, const ExprSetup& e) : pendulum(p), expr(e) {}
  /// f, b at (x1, x2) and time t, given sin and cos of x1; stack: the program's depth.
  SMCTUNE_LANE_INLINE void Eval(const B& x1, const B& x2, const B& t, const B& s, const B& c,
                                B* stack, B* f, B* b) const {
    if (!expr.code) return pendulum.Eval(x2, s, c, f, b);
    expr.Run(x1, x2, t, s, c, stack);
    *f = stack[0];
    *b = stack[1];
  }
};

}  // namespace
}  // namespace smctune::lanes::SMCTUNE_LANE_NS
