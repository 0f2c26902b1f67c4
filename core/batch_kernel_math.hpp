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

#include "core/batch_kernel_vec.hpp"

namespace smctune::lanes::SMCTUNE_LANE_NS {
namespace {

static_assert(kW <= kMaxLanes);

B Load(const double* p) { return LoadB(p); }
void Store(const B& b, double* p) { StoreB(b, p); }
void StoreMask(const M& m, bool* out) {
  alignas(64) double tmp[kW];
  Store(vx::select(m, B(1.0), B(0.0)), tmp);
  for (int i = 0; i < kW; ++i) out[i] = tmp[i] != 0.0;
}
M LoadMask(const bool* in) {
  alignas(64) double tmp[kW];
  for (int i = 0; i < kW; ++i) tmp[i] = in[i] ? 1.0 : 0.0;
  return Load(tmp) != B(0.0);
}

// exp without division or int conversion (xsimd's exp has a division, and without AVX-512DQ it
// converts to 64-bit integers lane by lane): exp(x) = 2^n exp(r), n = round(x / ln 2) by the
// 1.5 * 2^52 shift, r = x - n ln 2 in two parts (|r| <= ln 2 / 2), exp(r) by a degree-11
// polynomial (Chebyshev fit on [-ln 2 / 2, ln 2 / 2] made with mpmath; 1.6e-17 relative with its
// coefficients rounded to double, where the Taylor polynomial needs degree 13) by Estrin's
// scheme. 2^n: AVX-512's vscalefpd; elsewhere one factor while every lane has |x| <= 708 (n
// within the normal exponents) and two factors otherwise; so overflow gives +inf and subnormal
// results round once (to +0 below about -745.8). Measured against glibc over [-745, 709.7] in
// tests/test_core_batch_simulator.cpp: within 2 ulp (the test allows 3). NaN gives NaN.
SMCTUNE_LANE_INLINE B ExpPoly(const B& x) {
  constexpr double kLog2e = 1.4426950408889634, kShift = 0x1.8p52;
  constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
  // Fused multiply-adds where the ISA has them (AVX-512; AVX2 is built without FMA): this exp is
  // LaneMath::kSimd's alone, which need not round as the scalar simulator does. n ln2Hi is
  // exact (kLn2Hi has 32 significant bits), so the first step of r is the same either way.
  using vx::fma;
  const B xc = vx::min(vx::max(x, B(-746.0)), B(710.0));
  const B n = fma(xc, B(kLog2e), B(kShift)) - kShift;
  const B r = fma(n, B(-kLn2Lo), fma(n, B(-kLn2Hi), xc));
  // Estrin's scheme (depth 4 instead of Horner's 11: the chain's latency bounded the kernel).
  constexpr double c[12] = {1.0,
                            1.0,
                            0.5000000000000019,
                            0.1666666666666668,
                            0.04166666666648795,
                            0.008333333333319589,
                            0.0013888888952352863,
                            0.00019841269890076403,
                            2.4801485441561313e-05,
                            2.755724088722987e-06,
                            2.763265472252779e-07,
                            2.5110049204818658e-08};
  const B r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const B q0 = fma(B(c[1]), r, B(c[0])), q1 = fma(B(c[3]), r, B(c[2])),
          q2 = fma(B(c[5]), r, B(c[4])), q3 = fma(B(c[7]), r, B(c[6])),
          q4 = fma(B(c[9]), r, B(c[8])), q5 = fma(B(c[11]), r, B(c[10]));
  const B s0 = fma(q1, r2, q0), s1 = fma(q3, r2, q2), s2 = fma(q5, r2, q4);
  const B p = fma(s2, r8, fma(s1, r4, s0));
#if defined(__AVX512F__)
  // vscalefpd: p 2^n in one rounding, +inf on overflow, subnormal or +0 on underflow.
  return vx::select(vx::isnan(x), x, vx::Scalef(p, n));
#else
  const I shift_bits = vx::Bits(B(kShift));
  const auto pow2 = [&](const B& e) {
    const I bits = (vx::Bits(e + kShift) - shift_bits + I(1023)) << 52;
    return vx::FromBits(bits);
  };
  B out;
  if (vx::any(vx::abs(xc) > 708.0)) {
    const B h = (n * 0.5 + kShift) - kShift;  // n = h + (n - h), both in [-538, 512]
    out = p * pow2(h) * pow2(n - h);
  } else {
    out = p * pow2(n);
  }
  return vx::select(vx::isnan(x), x, out);
#endif
}

// exp and log: per-lane libm calls (bit-identical to the scalar simulator) or vectorised.
struct Math {
  bool libm;
  B Exp(const B& x) const {
    if (!libm) return ExpPoly(x);
    alignas(64) double a[kW];
    Store(x, a);
    for (int i = 0; i < kW; ++i) a[i] = std::exp(a[i]);
    return Load(a);
  }
  // sin, cos of any argument (the disturbance's omega t_k): libm per lane, or SinCosReduced.
  void SinCosAny(const B& x, B* s, B* c) const;
  B Log(const B& x) const {
    if (!libm) return vx::log(x);
    alignas(64) double a[kW];
    Store(x, a);
    for (int i = 0; i < kW; ++i) a[i] = std::log(a[i]);
    return Load(a);
  }
  // FastTanh (core/math.hpp): the Taylor series below 0.02, one exp above.
  // When every lane takes the same side only that side is computed (the same values).
  B Tanh(const B& x) const {
    const B a = vx::abs(x);
    const M small = a < 0.02;
    const B x2 = x * x;
    const B series = x * (1.0 - x2 * (1.0 / 3.0 - x2 * (2.0 / 15.0 - x2 * (17.0 / 315.0))));
    if (vx::all(small)) return series;
    const B big = vx::copysign(1.0 - 2.0 / (Exp(2.0 * a) + 1.0), x);
    return vx::select(small, series, big);
  }
};

B Sgn(const B& v) { return vx::select(v > 0.0, B(1.0), vx::select(v < 0.0, B(-1.0), B(0.0))); }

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
  const B a = vx::abs(x);
  const B zero(0.0);
  const B s_small = KernelSin(x, zero, false), c_small = KernelCos(x, zero);
  const M tiny = a < 0x1p-26, small = a <= kPio4;
  if (vx::all(small)) {  // the usual case: skip the reduced branch
    *s = vx::select(tiny, x, s_small);
    *c = vx::select(tiny, B(1.0), c_small);
    return;
  }
  const B hi = kPio2Hi - a;
  const B r = hi + kPio2Lo;
  const B y = (hi - r) + kPio2Lo;
  const B s_mid = vx::copysign(KernelCos(r, y), x), c_mid = KernelSin(r, y, true);
  *s = vx::select(tiny, x, vx::select(small, s_small, s_mid));
  *c = vx::select(tiny, B(1.0), vx::select(small, c_small, c_mid));
  const M big = !(a < kPio2Hi);
  if (vx::any(big)) {
    alignas(64) double xs[kW], ss[kW], cs[kW];
    bool bg[kW];
    Store(x, xs);
    Store(*s, ss);
    Store(*c, cs);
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
  const B q = n - 4.0 * vx::floor(n * 0.25);  // 0, 1, 2, 3
  const M q1 = q == 1.0, q2 = q == 2.0, q3 = q == 3.0;
  *s = vx::select(q1, cy, vx::select(q2, -sy, vx::select(q3, -cy, sy)));
  *c = vx::select(q1, -sy, vx::select(q2, -cy, vx::select(q3, sy, cy)));
  const M far = !(vx::abs(x) < 0x1p19 * 3.14159265358979311600e+00);
  if (vx::any(far)) {
    alignas(64) double xs[kW], ss[kW], cs[kW];
    bool fr[kW];
    Store(x, xs);
    Store(*s, ss);
    Store(*c, cs);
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
  Store(x, a);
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
