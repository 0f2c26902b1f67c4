#pragma once
// The one math library of the control law: exp, log, tanh, sin/cos, written once as templates on
// the value type V and instantiated for `double` (the scalar simulator, in namespace
// smctune::law) and for every lane kernel's vector type (core/batch_kernel_impl.hpp). Each lane
// of a vector computes exactly the operations the scalar instantiation does, so one run gives
// the same bits alone or in any lane of any kernel; no multiply-add is fused at any width (the
// TUs that instantiate this are compiled with -ffp-contract=off, and no fma is called).
//
// The value vocabulary a V must provide, found by unqualified lookup (for double: below, in an
// anonymous namespace so that no kernel TU can share a copy with the baseline build; for a lane
// vector: by argument-dependent lookup in the kernel's namespace):
//
//   V(double)                      broadcast;  + - * / and unary -; < <= > >= == != give a mask
//   Mask: && || !                  Any(m), All(m): some or every lane true
//   Select(m, a, b)                a where m, b elsewhere (for double a real branch's result)
//   Abs, CopySign, Min, Max, Floor, IsFinite, IsNan
//   Bits(v) -> W, FromBits(W) -> V the IEEE-754 bits as 64-bit unsigned lanes; W(uint64_t),
//                                  W & | + - and << >> (logical) by a constant
//   LibmSinCos(m, x, &s, &c)       where m: s, c = std::sin(x), std::cos(x) (out-of-range args)
//
// Branches of the scalar code are selects: both sides are computed where lanes need them (a
// vector may skip a side that no lane takes: the same values), a real branch for double.
//
// Accuracy against glibc is measured over each function's range in tests/test_core_law_math.cpp
// (every function within 2 ulp).

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

// Every function of the law is inlined where it is called: left as calls (GCC does so for some
// lane instantiations), they cost more than their operations.
#define SMCTUNE_LAW_INLINE [[gnu::always_inline]] inline

namespace smctune::law {

namespace {
// The vocabulary for double (internal linkage: see the top of this file).
[[maybe_unused]] inline double Select(bool m, double a, double b) { return m ? a : b; }
[[maybe_unused]] inline bool Any(bool m) { return m; }
[[maybe_unused]] inline bool All(bool m) { return m; }
[[maybe_unused]] inline double Abs(double x) { return std::fabs(x); }
[[maybe_unused]] inline double CopySign(double x, double s) { return std::copysign(x, s); }
[[maybe_unused]] inline double Min(double a, double b) { return a < b ? a : b; }
[[maybe_unused]] inline double Max(double a, double b) { return a > b ? a : b; }
[[maybe_unused]] inline double Floor(double x) { return std::floor(x); }
[[maybe_unused]] inline bool IsFinite(double x) { return std::isfinite(x); }
[[maybe_unused]] inline bool IsNan(double x) { return std::isnan(x); }
[[maybe_unused]] inline std::uint64_t Bits(double x) {
  std::uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  return u;
}
[[maybe_unused]] inline double FromBits(std::uint64_t u) {
  double x;
  std::memcpy(&x, &u, sizeof x);
  return x;
}
[[maybe_unused]] inline void LibmSinCos(bool m, double x, double* s, double* c) {
  if (!m) return;
  *s = std::sin(x);
  *c = std::cos(x);
}
}  // namespace

/// sgn(v) in {-1, 0, +1} (NaN gives 0).
template <class V>
SMCTUNE_LAW_INLINE V Sgn(const V& v) {
  return Select(v > 0.0, V(1.0), Select(v < 0.0, V(-1.0), V(0.0)));
}

namespace detail {
// 2^e for integral e in [-1022, 1023] given as a double, through the exponent bits.
template <class V>
SMCTUNE_LAW_INLINE V Pow2(const V& e) {
  using W = decltype(Bits(e));
  constexpr double kShift = 0x1.8p52;  // e + kShift holds e in its low mantissa bits
  return FromBits((Bits(e + kShift) - Bits(V(kShift)) + W(1023)) << 52);
}

// exp(r) for |r| <= ln 2 / 2: a degree-11 Chebyshev fit (made with mpmath; 1.6e-17 relative with
// its coefficients rounded to double), evaluated as 1 + (r + r^2 q(r)) so that the one rounding
// near 1 is the last operation; q by Estrin's scheme (depth 4, where Horner's is 9).
template <class V>
SMCTUNE_LAW_INLINE V ExpReduced(const V& r) {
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
  const V r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const V q0 = c[3] * r + c[2], q1 = c[5] * r + c[4], q2 = c[7] * r + c[6];
  const V q3 = c[9] * r + c[8], q4 = c[11] * r + c[10];
  const V q = (q4 * r8 + ((q3 * r2 + q2) * r4 + (q1 * r2 + q0)));
  return 1.0 + (r + r2 * q);
}

// n = round(x / ln 2) and r = x - n ln 2 in two parts (n ln2Hi is exact: 32 significant bits).
template <class V>
SMCTUNE_LAW_INLINE void ReduceLn2(const V& x, V* n, V* r) {
  constexpr double kLog2e = 1.4426950408889634, kShift = 0x1.8p52;
  constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
  *n = (x * kLog2e + kShift) - kShift;
  *r = (x - *n * kLn2Hi) - *n * kLn2Lo;
}

}  // namespace detail

/// e^x: 2^n exp(r) with the reduction above. 2^n is one factor while every lane has |x| <= 708
/// (n within the normal exponents) and two factors otherwise, so overflow gives +inf and a
/// subnormal result rounds once (to +0 below about -745.1). NaN gives NaN.
template <class V>
SMCTUNE_LAW_INLINE V Exp(const V& x) {
  const V xc = Min(Max(x, V(-746.0)), V(710.0));
  V n, r;
  detail::ReduceLn2(xc, &n, &r);
  const V p = detail::ExpReduced(r);
  V out;
  if (Any(Abs(xc) > 708.0)) {
    constexpr double kShift = 0x1.8p52;
    const V h = (n * 0.5 + kShift) - kShift;  // n = h + (n - h), both in [-538, 512]
    out = p * detail::Pow2(h) * detail::Pow2(n - h);
  } else {
    out = p * detail::Pow2(n);
  }
  return Select(IsNan(x), x, out);
}

/// log x (fdlibm's e_log.c, its tiny-|f| shortcut left out: the general formula is as accurate
/// there): x = 2^k (1 + f) with 1 + f in [sqrt(2)/2, sqrt(2)), s = f / (2 + f), log(1 + f) =
/// f - s (f - R(s^2)) or f - (f^2/2 - s (f^2/2 + R)), then + k ln 2 in two parts. Subnormal x
/// is scaled by 2^54 first. log 0 = -inf, log of a negative number or NaN is NaN, log inf = inf.
template <class V>
SMCTUNE_LAW_INLINE V Log(const V& x) {
  using W = decltype(Bits(x));
  constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
  constexpr double Lg1 = 6.666666666666735130e-01, Lg2 = 3.999999999940941908e-01,
                   Lg3 = 2.857142874366239149e-01, Lg4 = 2.222219843214978396e-01,
                   Lg5 = 1.818357216161805012e-01, Lg6 = 1.531383769920937332e-01,
                   Lg7 = 1.479819860511658591e-01;
  // fdlibm compares the top 20 fraction bits hx of the mantissa m0 in [1, 2); those tests are
  // comparisons of m0 with these (exact) thresholds.
  constexpr double kHalve = 1.0 + 0x6a09c * 0x1p-20;   // hx >= 0x6a09c: take m0 / 2, k + 1
  constexpr double kHfsqLo = 1.0 + 0x6147a * 0x1p-20;  // 0x6147a <= hx <= 0x6b851: the f^2/2 form
  constexpr double kHfsqHi = 1.0 + 0x6b852 * 0x1p-20;
  const auto sub = x < 0x1p-1022;
  const V xs = Select(sub, x * 0x1p54, x);
  const W b = Bits(xs);
  const V e = FromBits((b >> 52) | W(0x4330000000000000ULL)) - 0x1p52;  // biased exponent
  const V m0 = FromBits((b & W(0x000fffffffffffffULL)) | W(0x3ff0000000000000ULL));
  const auto halve = m0 >= kHalve;
  const V m = Select(halve, m0 * 0.5, m0);
  const V k = (e - Select(sub, V(1023.0 + 54.0), V(1023.0))) + Select(halve, V(1.0), V(0.0));
  const V f = m - 1.0;  // exact (Sterbenz)
  const V s = f / (2.0 + f);
  const V z = s * s, w = z * z;
  const V t1 = w * (Lg2 + w * (Lg4 + w * Lg6));
  const V t2 = z * (Lg1 + w * (Lg3 + w * (Lg5 + w * Lg7)));
  const V rr = t2 + t1;
  const auto hfsq_form = m0 >= kHfsqLo && m0 < kHfsqHi;
  const V hfsq = 0.5 * f * f;
  const V a = k * kLn2Hi - ((hfsq - (s * (hfsq + rr) + k * kLn2Lo)) - f);
  const V c = k * kLn2Hi - ((s * (f - rr) - k * kLn2Lo) - f);
  const V out = Select(hfsq_form, a, c);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const V special = Select(x == 0.0, V(-kInf),
                           Select(x == kInf, V(kInf), V(std::numeric_limits<double>::quiet_NaN())));
  return Select(x > 0.0 && x < kInf, out, special);
}

/// tanh x: |x| < 0.02: the Taylor series x - x^3/3 + 2x^5/15 - 17x^7/315 + 62x^9/2835
/// (truncation below 1e-19 relative); |x| < 0.55: x + x^3 P(x^2), P of degree 10 interpolating
/// (tanh x - x) / x^3 at Chebyshev nodes of x^2 in [0, 0.3025] (made with mpmath; 5.1e-18
/// relative with its coefficients rounded to double); above: sgn(x) (1 - 2 / (e^{2|x|} + 1)).
/// NaN gives NaN.
template <class V>
SMCTUNE_LAW_INLINE V Tanh(const V& x) {
  const V x2 = x * x;
  const V series =
      x * (1.0 - x2 * (1.0 / 3.0 - x2 * (2.0 / 15.0 - x2 * (17.0 / 315.0 - x2 * (62.0 / 2835.0)))));
  const V a = Abs(x);
  const auto tiny = a < 0.02;
  if (All(tiny)) return series;  // the observer's and differentiator's usual case
  constexpr double c[11] = {-0.3333333333333333,   0.13333333333332714,   -0.053968253967434016,
                            0.021869488493666944,  -0.008863234397814355, 0.003592110378689024,
                            -0.001455661830100716, 0.0005889360520074057, -0.0002346347410887237,
                            8.511313685577672e-05, -2.060276537636634e-05};
  V p(c[10]);
  for (int j = 9; j >= 0; --j) p = p * x2 + c[j];
  const V mid = x + x * (x2 * p);
  const auto small = a < 0.55;
  if (All(small)) return Select(tiny, series, mid);
  const V big = CopySign(1.0 - 2.0 / (Exp(2.0 * a) + 1.0), x);
  return Select(tiny, series, Select(small, mid, big));
}

namespace detail {
// fdlibm's __sin and __cos kernels on [-pi/4, pi/4] (error < 1 ulp); y is the tail of x.
template <class V>
SMCTUNE_LAW_INLINE V KernelSin(const V& x, const V& y, bool tail) {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const V z = x * x, w = z * z;
  const V r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
  const V v = z * x;
  if (!tail) return x + v * (S1 + z * r);
  return x - ((z * (0.5 * y - v * r) - y) - v * S1);
}
template <class V>
SMCTUNE_LAW_INLINE V KernelCos(const V& x, const V& y) {
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const V z = x * x, w = z * z;
  const V r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
  const V hz = 0.5 * z;
  const V ww = 1.0 - hz;
  return ww + (((1.0 - ww) - hz) + (z * r - x * y));
}
}  // namespace detail

/// sin x and cos x for pendulum angles: the fdlibm kernels for |x| <= pi/4, pi/2 - |x| with a
/// two-part pi/2 up to pi/2 (the subtraction is exact by Sterbenz's lemma), libm beyond (the
/// simulator stops at pi/2). Within 1 ulp of glibc.
template <class V>
SMCTUNE_LAW_INLINE void SinCosSmall(const V& x, V* s, V* c) {
  constexpr double kPio4 = 7.85398163397448278999e-01;
  constexpr double kPio2Hi = 1.57079632679489655800e+00;  // fl(pi/2)
  constexpr double kPio2Lo = 6.12323399573676603587e-17;  // pi/2 - kPio2Hi
  const V a = Abs(x);
  const V zero(0.0);
  const auto tiny = a < 0x1p-26;  // sin x = x, cos x = 1 to double precision (keeps -0)
  const auto small = a <= kPio4;
  if (All(small)) {
    *s = Select(tiny, x, detail::KernelSin(x, zero, false));
    *c = Select(tiny, V(1.0), detail::KernelCos(x, zero));
    return;
  }
  const V hi = kPio2Hi - a;
  const V r = hi + kPio2Lo;
  const V y = (hi - r) + kPio2Lo;
  const V s_mid = CopySign(detail::KernelCos(r, y), x), c_mid = detail::KernelSin(r, y, true);
  if (Any(small)) {
    *s = Select(tiny, x, Select(small, detail::KernelSin(x, zero, false), s_mid));
    *c = Select(tiny, V(1.0), Select(small, detail::KernelCos(x, zero), c_mid));
  } else {
    *s = s_mid;
    *c = c_mid;
  }
  LibmSinCos(!(a < kPio2Hi), x, s, c);
}

/// sin x and cos x of any x (the disturbance's omega t): Cody-Waite reduction by pi/2 in three
/// parts (fdlibm's pio2_1, pio2_2, pio2_2t; n pio2_k exact for |n| < 2^20), the kernels on the
/// remainder, the quadrant from n mod 4; |x| >= 2^19 pi or not finite: libm. Within 1 ulp of
/// glibc over |x| < 2^19 pi.
template <class V>
SMCTUNE_LAW_INLINE void SinCosAny(const V& x, V* s, V* c) {
  constexpr double kInvPio2 = 6.36619772367581382433e-01, kShift = 0x1.8p52;
  constexpr double kPio2_1 = 1.57079632673412561417e+00, kPio2_2 = 6.07710050630396597660e-11,
                   kPio2_2t = 2.02226624879595063154e-21;
  const V n = (x * kInvPio2 + kShift) - kShift;
  const V y = ((x - n * kPio2_1) - n * kPio2_2) - n * kPio2_2t;
  const V zero(0.0);
  const V sy = detail::KernelSin(y, zero, false), cy = detail::KernelCos(y, zero);
  const V q = n - 4.0 * Floor(n * 0.25);  // 0, 1, 2, 3
  const auto q1 = q == 1.0, q2 = q == 2.0, q3 = q == 3.0;
  *s = Select(q1, cy, Select(q2, -sy, Select(q3, -cy, sy)));
  *c = Select(q1, -sy, Select(q2, -cy, Select(q3, sy, cy)));
  LibmSinCos(!(Abs(x) < 0x1p19 * 3.14159265358979311600e+00), x, s, c);
}

}  // namespace smctune::law
