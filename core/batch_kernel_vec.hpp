// The lane kernel's vector types (included by core/batch_kernel_impl.hpp once per kernel TU, with
// SMCTUNE_LANE_NS, SMCTUNE_LANE_ARCH and SMCTUNE_LANE_REGS defined; no include guard):
//
//   B  kW doubles, one per lane;  M  kW lane masks;  W  kW 64-bit unsigned integers (IEEE bits)
//
// and the value vocabulary of the control law (core/law_math.hpp: Select, Any, All, Abs,
// CopySign, Min, Max, Floor, IsFinite, IsNan, Bits, FromBits, LibmSinCos), found by
// argument-dependent lookup: the types live in this kernel's anonymous namespace, so every
// instantiation of the law on them has internal linkage and no kernel shares code with another
// or with the baseline build.
//
// SMCTUNE_LANE_REGS registers per value (1 to 4 compile; the build uses 1 and 2), every
// operation applied to each register: with 2, the closed loop's long dependency chain per
// instant (log -> exp -> division -> ... -> u, then four RK4 stages) runs as two independent
// halves that fill each other's latency. Each register computes exactly what one alone would.

#include <xsimd/xsimd.hpp>

#include <cmath>
#include <cstdint>

// Always inlined: GCC left some small kernel functions as calls otherwise, which cost more than
// the operations.
#define SMCTUNE_LANE_INLINE [[gnu::always_inline]] inline

#ifndef SMCTUNE_LANE_REGS
#define SMCTUNE_LANE_REGS 1
#endif
#if SMCTUNE_LANE_REGS < 1 || SMCTUNE_LANE_REGS > 4
#error "SMCTUNE_LANE_REGS must be 1 to 4"
#endif

namespace smctune::lanes::SMCTUNE_LANE_NS {
namespace {

using RegD = xsimd::batch<double, SMCTUNE_LANE_ARCH>;
using RegM = xsimd::batch_bool<double, SMCTUNE_LANE_ARCH>;
using RegW = xsimd::batch<std::uint64_t, SMCTUNE_LANE_ARCH>;
constexpr int kRegW = static_cast<int>(RegD::size);
constexpr int kRegs = SMCTUNE_LANE_REGS;
constexpr int kW = kRegs * kRegW;

// Every operation applies the register operation to each part (the loops are unrolled).
#define SMCTUNE_LANE_EACH(out, expr)   \
  for (int i_ = 0; i_ < kRegs; ++i_) { \
    out.r[i_] = expr;                  \
  }

struct M {
  RegM r[kRegs];
  M() = default;
  explicit M(bool v) { SMCTUNE_LANE_EACH((*this), RegM(v)); }
};
SMCTUNE_LANE_INLINE M operator||(const M& x, const M& y) {
  M o;
  SMCTUNE_LANE_EACH(o, x.r[i_] || y.r[i_])
  return o;
}
SMCTUNE_LANE_INLINE M operator&&(const M& x, const M& y) {
  M o;
  SMCTUNE_LANE_EACH(o, x.r[i_] && y.r[i_])
  return o;
}
SMCTUNE_LANE_INLINE M operator!(const M& x) {
  M o;
  SMCTUNE_LANE_EACH(o, !x.r[i_])
  return o;
}

struct B {
  RegD r[kRegs];
  B() = default;
  B(double v) { SMCTUNE_LANE_EACH((*this), RegD(v)); }  // NOLINT: implicit, as xsimd's batch
  SMCTUNE_LANE_INLINE B& operator+=(const B& o) {
    SMCTUNE_LANE_EACH((*this), r[i_] + o.r[i_]);
    return *this;
  }
};
#define SMCTUNE_LANE_OP(R, op)                                \
  SMCTUNE_LANE_INLINE R operator op(const B& x, const B& y) { \
    R o;                                                      \
    SMCTUNE_LANE_EACH(o, x.r[i_] op y.r[i_])                  \
    return o;                                                 \
  }
SMCTUNE_LANE_OP(B, +)
SMCTUNE_LANE_OP(B, -)
SMCTUNE_LANE_OP(B, *)
SMCTUNE_LANE_OP(B, /)
SMCTUNE_LANE_OP(M, <)
SMCTUNE_LANE_OP(M, <=)
SMCTUNE_LANE_OP(M, >)
SMCTUNE_LANE_OP(M, >=)
SMCTUNE_LANE_OP(M, ==)
SMCTUNE_LANE_OP(M, !=)
#undef SMCTUNE_LANE_OP
// The sign bit flipped, as the scalar -x: xsimd's AVX-512 negation is 0 - x, which gives +0
// for +0 where the scalar code gives -0.
SMCTUNE_LANE_INLINE B operator-(const B& x) {
  B o;
  SMCTUNE_LANE_EACH(o, x.r[i_] ^ RegD(-0.0))
  return o;
}

struct W {
  RegW r[kRegs];
  W() = default;
  W(std::uint64_t v) { SMCTUNE_LANE_EACH((*this), RegW(v)); }  // NOLINT: implicit, as xsimd's
};
#define SMCTUNE_LANE_WOP(op)                                  \
  SMCTUNE_LANE_INLINE W operator op(const W& x, const W& y) { \
    W o;                                                      \
    SMCTUNE_LANE_EACH(o, x.r[i_] op y.r[i_])                  \
    return o;                                                 \
  }
SMCTUNE_LANE_WOP(+)
SMCTUNE_LANE_WOP(-)
SMCTUNE_LANE_WOP(&)
SMCTUNE_LANE_WOP(|)
#undef SMCTUNE_LANE_WOP
SMCTUNE_LANE_INLINE W operator<<(const W& x, int n) {
  W o;
  SMCTUNE_LANE_EACH(o, x.r[i_] << n)
  return o;
}
SMCTUNE_LANE_INLINE W operator>>(const W& x, int n) {  // logical: the lanes are unsigned
  W o;
  SMCTUNE_LANE_EACH(o, x.r[i_] >> n)
  return o;
}

SMCTUNE_LANE_INLINE B LoadB(const double* p) {
  B o;
  SMCTUNE_LANE_EACH(o, RegD::load_unaligned(p + i_ * kRegW))
  return o;
}
SMCTUNE_LANE_INLINE void StoreB(const B& b, double* p) {
  for (int i = 0; i < kRegs; ++i) b.r[i].store_unaligned(p + i * kRegW);
}

// The law's vocabulary (core/law_math.hpp).
#define SMCTUNE_LANE_FN(R, name, f)         \
  SMCTUNE_LANE_INLINE R name(const B& x) {  \
    R o;                                    \
    SMCTUNE_LANE_EACH(o, xsimd::f(x.r[i_])) \
    return o;                               \
  }
SMCTUNE_LANE_FN(B, Abs, abs)
SMCTUNE_LANE_FN(B, Floor, floor)
SMCTUNE_LANE_FN(M, IsFinite, isfinite)
SMCTUNE_LANE_FN(M, IsNan, isnan)
#undef SMCTUNE_LANE_FN
#define SMCTUNE_LANE_FN2(name, f)                      \
  SMCTUNE_LANE_INLINE B name(const B& x, const B& y) { \
    B o;                                               \
    SMCTUNE_LANE_EACH(o, xsimd::f(x.r[i_], y.r[i_]))   \
    return o;                                          \
  }
SMCTUNE_LANE_FN2(CopySign, copysign)
SMCTUNE_LANE_FN2(Min, min)
SMCTUNE_LANE_FN2(Max, max)
#undef SMCTUNE_LANE_FN2
SMCTUNE_LANE_INLINE B Select(const M& m, const B& x, const B& y) {
  B o;
  SMCTUNE_LANE_EACH(o, xsimd::select(m.r[i_], x.r[i_], y.r[i_]))
  return o;
}
SMCTUNE_LANE_INLINE bool Any(const M& m) {
  bool a = false;
  for (int i = 0; i < kRegs; ++i) a = a || xsimd::any(m.r[i]);
  return a;
}
SMCTUNE_LANE_INLINE bool All(const M& m) {
  bool a = true;
  for (int i = 0; i < kRegs; ++i) a = a && xsimd::all(m.r[i]);
  return a;
}
SMCTUNE_LANE_INLINE W Bits(const B& x) {
  W o;
  SMCTUNE_LANE_EACH(o, xsimd::bitwise_cast<RegW>(x.r[i_]))
  return o;
}
SMCTUNE_LANE_INLINE B FromBits(const W& x) {
  B o;
  SMCTUNE_LANE_EACH(o, xsimd::bitwise_cast<RegD>(x.r[i_]))
  return o;
}
#undef SMCTUNE_LANE_EACH

void StoreMask(const M& m, bool* out) {
  alignas(64) double tmp[kW];
  StoreB(Select(m, B(1.0), B(0.0)), tmp);
  for (int i = 0; i < kW; ++i) out[i] = tmp[i] != 0.0;
}
M LoadMask(const bool* in) {
  alignas(64) double tmp[kW];
  for (int i = 0; i < kW; ++i) tmp[i] = in[i] ? 1.0 : 0.0;
  return LoadB(tmp) != B(0.0);
}

// Where m: s, c = std::sin(x), std::cos(x), lane by lane (libm: arguments the law's own
// reductions do not cover).
void LibmSinCos(const M& m, const B& x, B* s, B* c) {
  if (!Any(m)) return;
  alignas(64) double xs[kW], ss[kW], cs[kW];
  bool on[kW];
  StoreB(x, xs);
  StoreB(*s, ss);
  StoreB(*c, cs);
  StoreMask(m, on);
  for (int i = 0; i < kW; ++i)
    if (on[i]) {
      ss[i] = std::sin(xs[i]);
      cs[i] = std::cos(xs[i]);
    }
  *s = LoadB(ss);
  *c = LoadB(cs);
}

}  // namespace
}  // namespace smctune::lanes::SMCTUNE_LANE_NS
