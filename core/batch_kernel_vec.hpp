// The lane kernel's vector types (included by core/batch_kernel_math.hpp once per kernel TU, with
// SMCTUNE_LANE_NS, SMCTUNE_LANE_ARCH and SMCTUNE_LANE_REGS defined; no include guard):
//
//   B  kW doubles, one per lane;  M  kW lane masks;  I  kW 64-bit integers (exp's 2^n);
//   vx::  the functions of them the kernel uses (select, abs, copysign, isfinite, isnan, any,
//         all, min, max, floor, log, fma (fused on AVX-512), Bits/FromBits; Scalef, p 2^n
//         by AVX-512's vscalefpd, in the AVX-512 kernels).
//
// SMCTUNE_LANE_REGS 1: one xsimd register (kW = its width), vx:: is xsimd's functions.
// SMCTUNE_LANE_REGS 2 (up to 4 compile; 2 is what the build uses): that many registers side by
// side (kW = twice the width for 2), every operation applied to each register. Why: the closed loop
// is one long dependency chain per instant (log -> exp -> division -> ... -> u, then four RK4
// stages), so one register's lanes wait on latency; two independent halves fill those waits (a
// chain of log, exp and division ran 1.8x faster with two AVX-512 registers in flight than with
// one, measured). The values are the same: each half computes exactly what one register would.

#include <xsimd/xsimd.hpp>

#include <cstdint>

// Always inlined: GCC left some small kernel functions (operator!, Math::Exp) as calls, which
// cost more than the operations (measured in a profile of the two-register kernel).
#define SMCTUNE_LANE_INLINE [[gnu::always_inline]] inline

#ifndef SMCTUNE_LANE_REGS
#define SMCTUNE_LANE_REGS 1
#endif

namespace smctune::lanes::SMCTUNE_LANE_NS {
namespace {

using RegD = xsimd::batch<double, SMCTUNE_LANE_ARCH>;
using RegM = xsimd::batch_bool<double, SMCTUNE_LANE_ARCH>;
using RegI = xsimd::batch<std::int64_t, SMCTUNE_LANE_ARCH>;
constexpr int kRegW = static_cast<int>(RegD::size);

#if SMCTUNE_LANE_REGS == 1

using B = RegD;
using M = RegM;
using I = RegI;
constexpr int kW = kRegW;
B LoadB(const double* p) { return B::load_unaligned(p); }
void StoreB(const B& b, double* p) { b.store_unaligned(p); }
namespace vx {
using xsimd::abs, xsimd::all, xsimd::any, xsimd::copysign, xsimd::floor, xsimd::isfinite;
using xsimd::isnan, xsimd::log, xsimd::max, xsimd::min, xsimd::select;
#if defined(__AVX512F__)
// Fused: xsimd 8.1 has no AVX-512 fma (its generic one is x * y + z, two roundings with
// -ffp-contract=off).
B fma(const B& x, const B& y, const B& z) { return B(_mm512_fmadd_pd(x, y, z)); }
#else
using xsimd::fma;  // AVX2 is built without FMA, SSE2 has none: x * y + z
#endif
[[maybe_unused]] I Bits(const B& x) { return xsimd::bitwise_cast<I>(x); }
[[maybe_unused]] B FromBits(const I& x) { return xsimd::bitwise_cast<B>(x); }
#if defined(__AVX512F__)
B Scalef(const B& p, const B& n) { return B(_mm512_scalef_pd(p, n)); }
#endif
}  // namespace vx

#elif SMCTUNE_LANE_REGS >= 2 && SMCTUNE_LANE_REGS <= 4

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
SMCTUNE_LANE_INLINE B operator-(const B& x) {
  B o;
  SMCTUNE_LANE_EACH(o, -x.r[i_])
  return o;
}

struct I {
  RegI r[kRegs];
  I() = default;
  I(std::int64_t v) { SMCTUNE_LANE_EACH((*this), RegI(v)); }  // NOLINT: implicit, as xsimd's
};
SMCTUNE_LANE_INLINE I operator+(const I& x, const I& y) {
  I o;
  SMCTUNE_LANE_EACH(o, x.r[i_] + y.r[i_])
  return o;
}
SMCTUNE_LANE_INLINE I operator-(const I& x, const I& y) {
  I o;
  SMCTUNE_LANE_EACH(o, x.r[i_] - y.r[i_])
  return o;
}
SMCTUNE_LANE_INLINE I operator<<(const I& x, int n) {
  I o;
  SMCTUNE_LANE_EACH(o, x.r[i_] << n)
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
namespace vx {
#define SMCTUNE_LANE_FN(R, f)               \
  SMCTUNE_LANE_INLINE R f(const B& x) {     \
    R o;                                    \
    SMCTUNE_LANE_EACH(o, xsimd::f(x.r[i_])) \
    return o;                               \
  }
SMCTUNE_LANE_FN(B, abs)
SMCTUNE_LANE_FN(B, floor)
SMCTUNE_LANE_FN(B, log)
SMCTUNE_LANE_FN(M, isfinite)
SMCTUNE_LANE_FN(M, isnan)
#undef SMCTUNE_LANE_FN
#define SMCTUNE_LANE_FN2(f)                          \
  SMCTUNE_LANE_INLINE B f(const B& x, const B& y) {  \
    B o;                                             \
    SMCTUNE_LANE_EACH(o, xsimd::f(x.r[i_], y.r[i_])) \
    return o;                                        \
  }
SMCTUNE_LANE_FN2(copysign)
SMCTUNE_LANE_FN2(min)
SMCTUNE_LANE_FN2(max)
#undef SMCTUNE_LANE_FN2
SMCTUNE_LANE_INLINE B fma(const B& x, const B& y, const B& z) {
  B o;
#if defined(__AVX512F__)  // fused (xsimd 8.1 has no AVX-512 fma), as with one register
  SMCTUNE_LANE_EACH(o, RegD(_mm512_fmadd_pd(x.r[i_], y.r[i_], z.r[i_])))
#else
  SMCTUNE_LANE_EACH(o, xsimd::fma(x.r[i_], y.r[i_], z.r[i_]))
#endif
  return o;
}
SMCTUNE_LANE_INLINE B select(const M& m, const B& x, const B& y) {
  B o;
  SMCTUNE_LANE_EACH(o, xsimd::select(m.r[i_], x.r[i_], y.r[i_]))
  return o;
}
SMCTUNE_LANE_INLINE bool any(const M& m) {
  bool a = false;
  for (int i = 0; i < kRegs; ++i) a = a || xsimd::any(m.r[i]);
  return a;
}
SMCTUNE_LANE_INLINE bool all(const M& m) {
  bool a = true;
  for (int i = 0; i < kRegs; ++i) a = a && xsimd::all(m.r[i]);
  return a;
}
[[maybe_unused]] SMCTUNE_LANE_INLINE I Bits(const B& x) {
  I o;
  SMCTUNE_LANE_EACH(o, xsimd::bitwise_cast<RegI>(x.r[i_]))
  return o;
}
[[maybe_unused]] SMCTUNE_LANE_INLINE B FromBits(const I& x) {
  B o;
  SMCTUNE_LANE_EACH(o, xsimd::bitwise_cast<RegD>(x.r[i_]))
  return o;
}
#if defined(__AVX512F__)
SMCTUNE_LANE_INLINE B Scalef(const B& p, const B& n) {
  B o;
  SMCTUNE_LANE_EACH(o, RegD(_mm512_scalef_pd(p.r[i_], n.r[i_])))
  return o;
}
#endif
}  // namespace vx
#undef SMCTUNE_LANE_EACH

#else
#error "SMCTUNE_LANE_REGS must be 1 to 4"
#endif

}  // namespace
}  // namespace smctune::lanes::SMCTUNE_LANE_NS
