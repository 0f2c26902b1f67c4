// Lane-wise math of the lane kernel (core/batch_kernel_impl.hpp, which includes this file once
// per instruction set with SMCTUNE_LANE_NS and SMCTUNE_LANE_ARCH defined; no include guard):
// loads and masks, exp (libm per lane or ExpPoly), FastTanh, Sgn, SinCosSmall and a full-range
// sin/cos, the pendulum's f and b. Each mirrors the scalar function named at it, operation for
// operation.

#include <xsimd/xsimd.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "core/batch_kernel.hpp"

namespace smctune::lanes::SMCTUNE_LANE_NS {
namespace {

using B = xsimd::batch<double, SMCTUNE_LANE_ARCH>;
using M = xsimd::batch_bool<double, SMCTUNE_LANE_ARCH>;
constexpr int kW = static_cast<int>(B::size);
static_assert(kW <= kMaxLanes);

B Load(const double* p) { return B::load_unaligned(p); }
void Store(const B& b, double* p) { b.store_unaligned(p); }
void StoreMask(const M& m, bool* out) {
  alignas(64) double tmp[kW];
  xsimd::select(m, B(1.0), B(0.0)).store_unaligned(tmp);
  for (int i = 0; i < kW; ++i) out[i] = tmp[i] != 0.0;
}
M LoadMask(const bool* in) {
  alignas(64) double tmp[kW];
  for (int i = 0; i < kW; ++i) tmp[i] = in[i] ? 1.0 : 0.0;
  return B::load_unaligned(tmp) != B(0.0);
}

// exp without division or int conversion (xsimd's exp has a division, and without AVX-512DQ it
// converts to 64-bit integers lane by lane): exp(x) = 2^n exp(r), n = round(x / ln 2) by the
// 1.5 * 2^52 shift, r = x - n ln 2 in two parts (|r| <= ln 2 / 2), exp(r) by its Taylor
// polynomial to degree 13 (truncation below 4e-18 relative) by Estrin's scheme, 2^n in two factors
// so that subnormal results round once. Measured against glibc over [-745, 709.7] in
// tests/test_core_batch_simulator.cpp: within 2 ulp (the test allows 3). Overflow gives +inf,
// underflow +0, NaN NaN.
[[gnu::always_inline]] inline B ExpPoly(const B& x) {
  using I = xsimd::batch<std::int64_t, SMCTUNE_LANE_ARCH>;
  constexpr double kLog2e = 1.4426950408889634, kShift = 0x1.8p52;
  constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
  const B xc = xsimd::min(xsimd::max(x, B(-746.0)), B(710.0));
  const B n = (xc * kLog2e + kShift) - kShift;
  const B r = (xc - n * kLn2Hi) - n * kLn2Lo;
  // Estrin's scheme (depth 4 instead of Horner's 13: the chain's latency bounded the kernel).
  constexpr double c[14] = {1.0,
                            1.0,
                            0.5,
                            1.0 / 6.0,
                            1.0 / 24.0,
                            1.0 / 120.0,
                            1.0 / 720.0,
                            1.0 / 5040.0,
                            1.0 / 40320.0,
                            1.0 / 362880.0,
                            1.0 / 3628800.0,
                            1.0 / 39916800.0,
                            1.0 / 479001600.0,
                            1.0 / 6227020800.0};
  const B r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const B q0 = c[0] + c[1] * r, q1 = c[2] + c[3] * r, q2 = c[4] + c[5] * r, q3 = c[6] + c[7] * r,
          q4 = c[8] + c[9] * r, q5 = c[10] + c[11] * r, q6 = c[12] + c[13] * r;
  const B s0 = q0 + q1 * r2, s1 = q2 + q3 * r2, s2 = q4 + q5 * r2;
  const B t0 = s0 + s1 * r4, t1 = s2 + q6 * r4;
  const B p = t0 + t1 * r8;
  const B h = (n * 0.5 + kShift) - kShift;  // n = h + (n - h), both in [-538, 512]
  const I shift_bits = xsimd::bitwise_cast<I>(B(kShift));
  const auto pow2 = [&](const B& e) {
    const I bits = (xsimd::bitwise_cast<I>(e + kShift) - shift_bits + I(1023)) << 52;
    return xsimd::bitwise_cast<B>(bits);
  };
  const B out = p * pow2(h) * pow2(n - h);
  const B inf(std::numeric_limits<double>::infinity());
  return xsimd::select(
      xsimd::isnan(x), x,
      xsimd::select(x > 709.782712893384, inf, xsimd::select(x < -745.2, B(0.0), out)));
}

// exp and log: per-lane libm calls (bit-identical to the scalar simulator) or vectorised.
struct Math {
  bool libm;
  B Exp(const B& x) const {
    if (!libm) return ExpPoly(x);
    alignas(64) double a[kW];
    x.store_unaligned(a);
    for (int i = 0; i < kW; ++i) a[i] = std::exp(a[i]);
    return Load(a);
  }
  // sin, cos of any argument (the disturbance's omega t_k): libm per lane, or SinCosReduced.
  void SinCosAny(const B& x, B* s, B* c) const;
  B Log(const B& x) const {
    if (!libm) return xsimd::log(x);
    alignas(64) double a[kW];
    x.store_unaligned(a);
    for (int i = 0; i < kW; ++i) a[i] = std::log(a[i]);
    return Load(a);
  }
  // FastTanh (core/math.hpp): the Taylor series below 0.02, one exp above.
  // When every lane takes the same side only that side is computed (the same values).
  B Tanh(const B& x) const {
    const B a = xsimd::abs(x);
    const M small = a < 0.02;
    const B x2 = x * x;
    const B series = x * (1.0 - x2 * (1.0 / 3.0 - x2 * (2.0 / 15.0 - x2 * (17.0 / 315.0))));
    if (xsimd::all(small)) return series;
    const B big = xsimd::copysign(1.0 - 2.0 / (Exp(2.0 * a) + 1.0), x);
    return xsimd::select(small, series, big);
  }
};

B Sgn(const B& v) {
  return xsimd::select(v > 0.0, B(1.0), xsimd::select(v < 0.0, B(-1.0), B(0.0)));
}

// SinCosSmall (core/math.hpp), lane-wise: fdlibm kernels, reduction through pi/2 - |x|,
// libm for |x| >= pi/2.
B KernelSin(const B& x, const B& y, bool tail) {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const B z = x * x, w = z * z;
  const B r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
  const B v = z * x;
  if (!tail) return x + v * (S1 + z * r);
  return x - ((z * (0.5 * y - v * r) - y) - v * S1);
}
B KernelCos(const B& x, const B& y) {
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const B z = x * x, w = z * z;
  const B r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
  const B hz = 0.5 * z;
  const B ww = 1.0 - hz;
  return ww + (((1.0 - ww) - hz) + (z * r - x * y));
}
void SinCos(const B& x, B* s, B* c) {
  constexpr double kPio4 = 7.85398163397448278999e-01;
  constexpr double kPio2Hi = 1.57079632679489655800e+00;
  constexpr double kPio2Lo = 6.12323399573676603587e-17;
  const B a = xsimd::abs(x);
  const B zero(0.0);
  const B s_small = KernelSin(x, zero, false), c_small = KernelCos(x, zero);
  const M tiny = a < 0x1p-26, small = a <= kPio4;
  if (xsimd::all(small)) {  // the usual case: skip the reduced branch
    *s = xsimd::select(tiny, x, s_small);
    *c = xsimd::select(tiny, B(1.0), c_small);
    return;
  }
  const B hi = kPio2Hi - a;
  const B r = hi + kPio2Lo;
  const B y = (hi - r) + kPio2Lo;
  const B s_mid = xsimd::copysign(KernelCos(r, y), x), c_mid = KernelSin(r, y, true);
  *s = xsimd::select(tiny, x, xsimd::select(small, s_small, s_mid));
  *c = xsimd::select(tiny, B(1.0), xsimd::select(small, c_small, c_mid));
  const M big = !(a < kPio2Hi);
  if (xsimd::any(big)) {
    alignas(64) double xs[kW], ss[kW], cs[kW];
    bool bg[kW];
    x.store_unaligned(xs);
    s->store_unaligned(ss);
    c->store_unaligned(cs);
    StoreMask(big, bg);
    for (int i = 0; i < kW; ++i)
      if (bg[i]) {
        ss[i] = std::sin(xs[i]);
        cs[i] = std::cos(xs[i]);
      }
    *s = Load(ss);
    *c = Load(cs);
  }
}

// sin and cos of any x for LaneMath::kSimd, without xsimd's sincos (its large-argument path is a
// non-template inline function: the linker would keep one ISA's copy for all kernels). Cody-Waite
// reduction by pi/2 in three parts (fdlibm's pio2_1, pio2_2, pio2_2t; n pio2_k exact for
// |n| < 2^20), the fdlibm kernels on the remainder, the quadrant from n mod 4; lanes with
// |x| >= 2^19 pi or not finite take libm.
void SinCosReduced(const B& x, B* s, B* c) {
  constexpr double kInvPio2 = 6.36619772367581382433e-01, kShift = 0x1.8p52;
  constexpr double kPio2_1 = 1.57079632673412561417e+00, kPio2_2 = 6.07710050630396597660e-11,
                   kPio2_2t = 2.02226624879595063154e-21;
  const B n = (x * kInvPio2 + kShift) - kShift;
  const B y = ((x - n * kPio2_1) - n * kPio2_2) - n * kPio2_2t;
  const B zero(0.0);
  const B sy = KernelSin(y, zero, false), cy = KernelCos(y, zero);
  const B q = n - 4.0 * xsimd::floor(n * 0.25);  // 0, 1, 2, 3
  const M q1 = q == 1.0, q2 = q == 2.0, q3 = q == 3.0;
  *s = xsimd::select(q1, cy, xsimd::select(q2, -sy, xsimd::select(q3, -cy, sy)));
  *c = xsimd::select(q1, -sy, xsimd::select(q2, -cy, xsimd::select(q3, sy, cy)));
  const M far = !(xsimd::abs(x) < 0x1p19 * 3.14159265358979311600e+00);
  if (xsimd::any(far)) {
    alignas(64) double xs[kW], ss[kW], cs[kW];
    bool fr[kW];
    x.store_unaligned(xs);
    s->store_unaligned(ss);
    c->store_unaligned(cs);
    StoreMask(far, fr);
    for (int i = 0; i < kW; ++i)
      if (fr[i]) {
        ss[i] = std::sin(xs[i]);
        cs[i] = std::cos(xs[i]);
      }
    *s = Load(ss);
    *c = Load(cs);
  }
}

void Math::SinCosAny(const B& x, B* s, B* c) const {
  if (!libm) return SinCosReduced(x, s, c);
  alignas(64) double a[kW], sa[kW], ca[kW];
  x.store_unaligned(a);
  for (int i = 0; i < kW; ++i) {
    sa[i] = std::sin(a[i]);
    ca[i] = std::cos(a[i]);
  }
  *s = Load(sa);
  *c = Load(ca);
}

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
