// The lane kernel's vector types (included by core/batch_kernel_math.hpp once per kernel TU, with
// SMCTUNE_LANE_NS, SMCTUNE_LANE_ARCH and SMCTUNE_LANE_REGS defined; no include guard):
//
//   B  kW doubles, one per lane;  M  kW lane masks;  I  kW 64-bit integers (exp's 2^n);
//   vx::  the functions of them the kernel uses (select, abs, copysign, isfinite, isnan, any,
//         all, min, max, floor, log, Bits/FromBits).
//
// SMCTUNE_LANE_REGS 1: one xsimd register (kW = its width), vx:: is xsimd's functions.
// SMCTUNE_LANE_REGS 2: two registers side by side (kW = twice the width), every operation applied
// to each half. Why: the closed loop is one long dependency chain per instant (log -> exp ->
// division -> ... -> u, then four RK4 stages), so one register's lanes wait on latency; two
// independent halves fill those waits (a chain of log, exp and division ran 1.8x faster with two
// AVX-512 registers in flight than with one, measured). The values are the same: each half
// computes exactly what one register would.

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
I Bits(const B& x) { return xsimd::bitwise_cast<I>(x); }
B FromBits(const I& x) { return xsimd::bitwise_cast<B>(x); }
}  // namespace vx

#elif SMCTUNE_LANE_REGS == 2

constexpr int kW = 2 * kRegW;

struct M {
  RegM lo, hi;
  M() = default;
  explicit M(bool v) : lo(v), hi(v) {}
  M(const RegM& l, const RegM& h) : lo(l), hi(h) {}
};
SMCTUNE_LANE_INLINE M operator||(const M& x, const M& y) { return {x.lo || y.lo, x.hi || y.hi}; }
SMCTUNE_LANE_INLINE M operator!(const M& x) { return {!x.lo, !x.hi}; }

struct B {
  RegD lo, hi;
  B() = default;
  B(double v) : lo(v), hi(v) {}  // NOLINT: implicit, as xsimd's batch from a scalar
  B(const RegD& l, const RegD& h) : lo(l), hi(h) {}
  SMCTUNE_LANE_INLINE B& operator+=(const B& o) {
    lo += o.lo;
    hi += o.hi;
    return *this;
  }
  SMCTUNE_LANE_INLINE B& operator-=(const B& o) {
    lo -= o.lo;
    hi -= o.hi;
    return *this;
  }
  SMCTUNE_LANE_INLINE B& operator*=(const B& o) {
    lo *= o.lo;
    hi *= o.hi;
    return *this;
  }
};
#define SMCTUNE_LANE_PAIR_OP(R, op) \
  SMCTUNE_LANE_INLINE R operator op(const B& x, const B& y) { return {x.lo op y.lo, x.hi op y.hi}; }
SMCTUNE_LANE_PAIR_OP(B, +)
SMCTUNE_LANE_PAIR_OP(B, -)
SMCTUNE_LANE_PAIR_OP(B, *)
SMCTUNE_LANE_PAIR_OP(B, /)
SMCTUNE_LANE_PAIR_OP(M, <)
SMCTUNE_LANE_PAIR_OP(M, <=)
SMCTUNE_LANE_PAIR_OP(M, >)
SMCTUNE_LANE_PAIR_OP(M, >=)
SMCTUNE_LANE_PAIR_OP(M, ==)
SMCTUNE_LANE_PAIR_OP(M, !=)
#undef SMCTUNE_LANE_PAIR_OP
SMCTUNE_LANE_INLINE B operator-(const B& x) { return {-x.lo, -x.hi}; }

struct I {
  RegI lo, hi;
  I() = default;
  I(std::int64_t v) : lo(v), hi(v) {}  // NOLINT: implicit, as xsimd's batch from a scalar
  I(const RegI& l, const RegI& h) : lo(l), hi(h) {}
};
SMCTUNE_LANE_INLINE I operator+(const I& x, const I& y) { return {x.lo + y.lo, x.hi + y.hi}; }
SMCTUNE_LANE_INLINE I operator-(const I& x, const I& y) { return {x.lo - y.lo, x.hi - y.hi}; }
SMCTUNE_LANE_INLINE I operator<<(const I& x, int n) { return {x.lo << n, x.hi << n}; }

SMCTUNE_LANE_INLINE B LoadB(const double* p) {
  return {RegD::load_unaligned(p), RegD::load_unaligned(p + kRegW)};
}
SMCTUNE_LANE_INLINE void StoreB(const B& b, double* p) {
  b.lo.store_unaligned(p);
  b.hi.store_unaligned(p + kRegW);
}
namespace vx {
#define SMCTUNE_LANE_PAIR_FN(f) \
  SMCTUNE_LANE_INLINE B f(const B& x) { return {xsimd::f(x.lo), xsimd::f(x.hi)}; }
SMCTUNE_LANE_PAIR_FN(abs)
SMCTUNE_LANE_PAIR_FN(floor)
SMCTUNE_LANE_PAIR_FN(log)
#undef SMCTUNE_LANE_PAIR_FN
SMCTUNE_LANE_INLINE B copysign(const B& x, const B& y) {
  return {xsimd::copysign(x.lo, y.lo), xsimd::copysign(x.hi, y.hi)};
}
SMCTUNE_LANE_INLINE B min(const B& x, const B& y) {
  return {xsimd::min(x.lo, y.lo), xsimd::min(x.hi, y.hi)};
}
SMCTUNE_LANE_INLINE B max(const B& x, const B& y) {
  return {xsimd::max(x.lo, y.lo), xsimd::max(x.hi, y.hi)};
}
SMCTUNE_LANE_INLINE B select(const M& m, const B& x, const B& y) {
  return {xsimd::select(m.lo, x.lo, y.lo), xsimd::select(m.hi, x.hi, y.hi)};
}
SMCTUNE_LANE_INLINE M isfinite(const B& x) {
  return {xsimd::isfinite(x.lo), xsimd::isfinite(x.hi)};
}
SMCTUNE_LANE_INLINE M isnan(const B& x) { return {xsimd::isnan(x.lo), xsimd::isnan(x.hi)}; }
SMCTUNE_LANE_INLINE bool any(const M& m) { return xsimd::any(m.lo) || xsimd::any(m.hi); }
SMCTUNE_LANE_INLINE bool all(const M& m) { return xsimd::all(m.lo) && xsimd::all(m.hi); }
SMCTUNE_LANE_INLINE I Bits(const B& x) {
  return {xsimd::bitwise_cast<RegI>(x.lo), xsimd::bitwise_cast<RegI>(x.hi)};
}
SMCTUNE_LANE_INLINE B FromBits(const I& x) {
  return {xsimd::bitwise_cast<RegD>(x.lo), xsimd::bitwise_cast<RegD>(x.hi)};
}
}  // namespace vx

#else
#error "SMCTUNE_LANE_REGS must be 1 or 2"
#endif

}  // namespace
}  // namespace smctune::lanes::SMCTUNE_LANE_NS
