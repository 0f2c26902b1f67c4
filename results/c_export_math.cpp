// The exported controller's math (results/c_export_text.hpp): in double, C99 restatements of
// core/law_math.hpp's Exp, Log, Tanh and SinCosSmall, operation for operation and in the same
// order, so that the generated code computes the simulator's bits (the replay tests of
// tests/test_results_c_export.cpp and tests/export_test.sh fail when they drift apart). The
// law's selects are real branches here: for one value they choose the same result. In float
// the <math.h> float functions stand in.
#include "results/c_export_text.hpp"

namespace smctune::c_export {

std::string BitsHelper(const Dialect& d) {
  if (d.is_float) return "";
  // The law's Bits and FromBits (core/law_math.hpp). A union is C99's type pun; the typedef
  // fails to compile where double is not 64 bits wide.
  return R"(/* The IEEE-754 bits of a double (core/law_math.hpp Bits, FromBits). */
typedef char smc_double_is_64_bits[sizeof(double) == 8 && sizeof(unsigned long long) == 8 ? 1 : -1];
typedef union {
  double d;
  unsigned long long u;
} smc_bits;
static unsigned long long smc_to_bits(double x) {
  smc_bits b;
  b.d = x;
  return b.u;
}
static double smc_from_bits(unsigned long long u) {
  smc_bits b;
  b.u = u;
  return b.d;
}
)";
}

std::string ExpHelper(const Dialect& d) {
  if (d.is_float) return "static float smc_exp(float x) { return expf(x); }\n";
  return R"(/* 2^e for integral e in [-1022, 1023] through the exponent bits (core/law_math.hpp Pow2). */
static double smc_pow2(double e) {
  const double shift = 0x1.8p52;
  return smc_from_bits((smc_to_bits(e + shift) - smc_to_bits(shift) + 1023ULL) << 52);
}
/* exp(r) for |r| <= ln 2 / 2: the degree-11 Chebyshev fit summed as 1 + (r + r^2 q(r)), q by
 * Estrin's scheme (core/law_math.hpp ExpReduced). */
static double smc_exp_reduced(double r) {
  const double c2 = 0.5000000000000019, c3 = 0.1666666666666668, c4 = 0.04166666666648795,
               c5 = 0.008333333333319589, c6 = 0.0013888888952352863,
               c7 = 0.00019841269890076403, c8 = 2.4801485441561313e-05,
               c9 = 2.755724088722987e-06, c10 = 2.763265472252779e-07,
               c11 = 2.5110049204818658e-08;
  const double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const double q0 = c3 * r + c2, q1 = c5 * r + c4, q2 = c7 * r + c6;
  const double q3 = c9 * r + c8, q4 = c11 * r + c10;
  const double q = (q4 * r8 + ((q3 * r2 + q2) * r4 + (q1 * r2 + q0)));
  return 1.0 + (r + r2 * q);
}
/* e^x = 2^n exp(r), n = round(x / ln 2), r = x - n ln 2 in two parts; 2^n in two factors when
 * |x| > 708 (core/law_math.hpp Exp, ReduceLn2). */
static double smc_exp(double x) {
  const double log2e = 1.4426950408889634, shift = 0x1.8p52;
  const double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
  const double xl = x > -746.0 ? x : -746.0;
  const double xc = xl < 710.0 ? xl : 710.0;
  const double n = (xc * log2e + shift) - shift;
  const double r = (xc - n * ln2_hi) - n * ln2_lo;
  const double p = smc_exp_reduced(r);
  double out;
  if (fabs(xc) > 708.0) {
    const double h = (n * 0.5 + shift) - shift;
    out = p * smc_pow2(h) * smc_pow2(n - h);
  } else {
    out = p * smc_pow2(n);
  }
  return x != x ? x : out;
}
)";
}

std::string LogHelper(const Dialect& d) {
  if (d.is_float) return "static float smc_log(float x) { return logf(x); }\n";
  return R"(/* log x, fdlibm's e_log.c without its tiny-|f| shortcut: x = 2^k (1 + f), s = f / (2 + f),
 * the mantissa m0 in [1, 2) compared with fdlibm's thresholds (core/law_math.hpp Log). */
static double smc_log(double x) {
  const double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
  const double Lg1 = 6.666666666666735130e-01, Lg2 = 3.999999999940941908e-01,
               Lg3 = 2.857142874366239149e-01, Lg4 = 2.222219843214978396e-01,
               Lg5 = 1.818357216161805012e-01, Lg6 = 1.531383769920937332e-01,
               Lg7 = 1.479819860511658591e-01;
  int sub, halve;
  unsigned long long b;
  double xs, e, m0, m, k, f, s, z, w, t1, t2, rr, hfsq;
  if (!(x > 0.0 && x < INFINITY)) return x == 0.0 ? -INFINITY : (x == INFINITY ? INFINITY : NAN);
  sub = x < 0x1p-1022;
  xs = sub ? x * 0x1p54 : x;
  b = smc_to_bits(xs);
  e = smc_from_bits((b >> 52) | 0x4330000000000000ULL) - 0x1p52; /* biased exponent */
  m0 = smc_from_bits((b & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL);
  halve = m0 >= 0x1.6a09cp0; /* fdlibm's hx >= 0x6a09c */
  m = halve ? m0 * 0.5 : m0;
  k = (e - (sub ? 1023.0 + 54.0 : 1023.0)) + (halve ? 1.0 : 0.0);
  f = m - 1.0;
  s = f / (2.0 + f);
  z = s * s;
  w = z * z;
  t1 = w * (Lg2 + w * (Lg4 + w * Lg6));
  t2 = z * (Lg1 + w * (Lg3 + w * (Lg5 + w * Lg7)));
  rr = t2 + t1;
  if (m0 >= 0x1.6147ap0 && m0 < 0x1.6b852p0) { /* 0x6147a <= hx <= 0x6b851 */
    hfsq = 0.5 * f * f;
    return k * ln2_hi - ((hfsq - (s * (hfsq + rr) + k * ln2_lo)) - f);
  }
  return k * ln2_hi - ((s * (f - rr) - k * ln2_lo) - f);
}
)";
}

std::string TanhHelper(const Dialect& d) {
  if (d.is_float) return "static float smc_tanh(float x) { return tanhf(x); }\n";
  return R"(/* tanh x: the Taylor series below |x| = 0.02, x + x^3 P(x^2) with P of degree 10 below 0.55,
 * sgn(x) (1 - 2 / (e^{2|x|} + 1)) above (core/law_math.hpp Tanh). */
static const double smc_tanh_p[11] = {
    -0.3333333333333333,   0.13333333333332714,   -0.053968253967434016, 0.021869488493666944,
    -0.008863234397814355, 0.003592110378689024,  -0.001455661830100716, 0.0005889360520074057,
    -0.0002346347410887237, 8.511313685577672e-05, -2.060276537636634e-05};
static double smc_tanh(double x) {
  const double x2 = x * x;
  const double a = fabs(x);
  double p;
  int j;
  if (a < 0.02)
    return x * (1.0 - x2 * (1.0 / 3.0 -
                            x2 * (2.0 / 15.0 - x2 * (17.0 / 315.0 - x2 * (62.0 / 2835.0)))));
  if (a < 0.55) {
    p = smc_tanh_p[10];
    for (j = 9; j >= 0; --j) p = p * x2 + smc_tanh_p[j];
    return x + x * (x2 * p);
  }
  return copysign(1.0 - 2.0 / (smc_exp(2.0 * a) + 1.0), x);
}
)";
}

std::string SinCosHelper(const Dialect& d, bool sin, bool cos) {
  if (d.is_float) {
    std::string out;
    if (sin) out += "static float smc_sin(float x) { return sinf(x); }\n";
    if (cos) out += "static float smc_cos(float x) { return cosf(x); }\n";
    return out;
  }
  std::string out =
      R"(/* fdlibm's __sin and __cos kernels on [-pi/4, pi/4]; y is the tail of x
 * (core/law_math.hpp KernelSin, KernelCos). */
static double smc_ksin(double x, double y, int tail) {
  const double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
               S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
               S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double z = x * x, w = z * z;
  const double r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
  const double v = z * x;
  if (!tail) return x + v * (S1 + z * r);
  return x - ((z * (0.5 * y - v * r) - y) - v * S1);
}
static double smc_kcos(double x, double y) {
  const double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
               C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
               C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double z = x * x, w = z * z;
  const double r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
  const double hz = 0.5 * z;
  const double ww = 1.0 - hz;
  return ww + (((1.0 - ww) - hz) + (z * r - x * y));
}
/* sin x and cos x: the kernels for |x| <= pi/4, pi/2 - |x| with a two-part pi/2 up to pi/2,
 * <math.h> beyond (core/law_math.hpp SinCosSmall). */
static void smc_sincos(double x, double *s, double *c) {
  const double pio4 = 7.85398163397448278999e-01;
  const double pio2_hi = 1.57079632679489655800e+00, pio2_lo = 6.12323399573676603587e-17;
  const double a = fabs(x);
  double hi, r, y;
  if (a < 0x1p-26) {
    *s = x;
    *c = 1.0;
    return;
  }
  if (a <= pio4) {
    *s = smc_ksin(x, 0.0, 0);
    *c = smc_kcos(x, 0.0);
    return;
  }
  if (!(a < pio2_hi)) {
    *s = sin(x);
    *c = cos(x);
    return;
  }
  hi = pio2_hi - a;
  r = hi + pio2_lo;
  y = (hi - r) + pio2_lo;
  *s = copysign(smc_kcos(r, y), x);
  *c = smc_ksin(r, y, 1);
}
)";
  if (sin)
    out += "static double smc_sin(double x) { double s, c; smc_sincos(x, &s, &c); return s; }\n";
  if (cos)
    out += "static double smc_cos(double x) { double s, c; smc_sincos(x, &s, &c); return c; }\n";
  return out;
}

}  // namespace smctune::c_export
