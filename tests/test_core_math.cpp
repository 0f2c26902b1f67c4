// Unit tests of core/math.hpp: sig^a, sgn, FastTanh, validators.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/math.hpp"

namespace smctune {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

TEST(CoreMath, SgnAtKnownPoints) {
  EXPECT_EQ(Sgn(3.5), 1.0);
  EXPECT_EQ(Sgn(-1e-300), -1.0);
  EXPECT_EQ(Sgn(0.0), 0.0);
  EXPECT_EQ(Sgn(-0.0), 0.0);
  EXPECT_EQ(Sgn(std::numeric_limits<double>::infinity()), 1.0);
  EXPECT_EQ(Sgn(-std::numeric_limits<double>::infinity()), -1.0);
}

TEST(CoreMath, SigPowAtKnownPoints) {
  // Exact cases: powers with exactly representable results; std::pow is correctly rounded here.
  EXPECT_EQ(SigPow(4.0, 0.5), 2.0);
  EXPECT_EQ(SigPow(-4.0, 0.5), -2.0);
  EXPECT_EQ(SigPow(-2.0, 3.0), -8.0);
  EXPECT_EQ(SigPow(8.0, 1.0), 8.0);
  EXPECT_EQ(SigPow(-0.25, 1.5), -0.125);
  EXPECT_EQ(SigPow(0.0, 0.5), 0.0);
  EXPECT_EQ(SigPow(-0.0, 21.0 / 19.0), 0.0);
  // Odd symmetry, non-integer exponent: sig^a(-v) = -sig^a(v) bit for bit (copysign of one pow).
  for (double v : {1e-6, 0.3, 1.7, 42.0}) {
    const double a = 21.0 / 19.0;
    EXPECT_EQ(SigPow(-v, a), -SigPow(v, a));
    // Against exp(a log v): both are within a couple of ulps of the true value (a log v < 5).
    EXPECT_NEAR(SigPow(v, a), std::exp(a * std::log(v)), 8 * kEps * SigPow(v, a)) << v;
  }
  // No NaN for a negative base with a non-integer exponent (std::pow(-2, 0.5) is NaN).
  EXPECT_TRUE(std::isfinite(SigPow(-2.0, 0.5)));
  EXPECT_NEAR(SigPow(-2.0, 0.5), -std::sqrt(2.0), 2 * kEps);  // pow and sqrt both ~0.5 ulp
}

// Reference tanh in long double (64-bit mantissa: 2^11 times finer than double, so its own error
// is negligible against the double-precision bounds below).
long double RefTanh(double x) { return std::tanh(static_cast<long double>(x)); }

struct TanhErr {
  double max_abs = 0.0, max_rel = 0.0, x_abs = 0.0, x_rel = 0.0;
};

TanhErr SweepTanh() {
  TanhErr e;
  auto probe = [&e](double x) {
    const long double ref = RefTanh(x);
    const double fx = FastTanh(x);
    const double ae = static_cast<double>(std::abs(static_cast<long double>(fx) - ref));
    const double re = ref == 0.0L ? ae : ae / static_cast<double>(std::abs(ref));
    if (ae > e.max_abs) e.max_abs = ae, e.x_abs = x;
    if (re > e.max_rel) e.max_rel = re, e.x_rel = x;
  };
  // Log sweep 1e-8 .. 40 (both signs) plus a dense sweep around the 1e-3 branch switch.
  const int n = 200000;
  for (int i = 0; i <= n; ++i) {
    const double x = std::pow(10.0, -8.0 + 9.6 * i / n);
    probe(x);
    probe(-x);
  }
  for (int i = -20000; i <= 20000; ++i) {
    const double x = 1e-3 * (1.0 + 5e-6 * i);
    probe(x);
    probe(-x);
  }
  probe(std::nextafter(1e-3, 0.0));
  probe(1e-3);
  return e;
}

TEST(CoreMath, FastTanhMatchesTanhWithinRoundingOfItsFormula) {
  const TanhErr e = SweepTanh();
  // For |x| >= 1e-3 the value is 1 - 2/(e^{2|x|}+1): a difference against 1, so its absolute error
  // is a few half-ulps of 1 (1.1e-16 each): allow 4 of them.
  EXPECT_LE(e.max_abs, 4 * 0.5 * kEps) << "at x = " << e.x_abs;
  // Relative error is that absolute error over |tanh x| >= ~1e-3 at the branch switch.
  EXPECT_LE(e.max_rel, 4 * 0.5 * kEps / 1e-3) << "at x = " << e.x_rel;
  // Agreement with std::tanh (itself < 1 ulp) at a few ordinary points: same 4 half-ulp budget.
  for (double x : {-3.0, -0.7, -0.01, 0.0005, 0.2, 1.0, 5.0})
    EXPECT_NEAR(FastTanh(x), std::tanh(x), 4 * 0.5 * kEps) << x;
}

TEST(CoreMath, FastTanhMeetsTheErrorBoundsClaimedInItsComment) {
  // math.hpp promises: "absolute error below 4e-16 and relative error below 2e-14 for every x".
  const TanhErr e = SweepTanh();
  EXPECT_LT(e.max_abs, 4e-16) << "at x = " << e.x_abs;
  EXPECT_LT(e.max_rel, 2e-14) << "at x = " << e.x_rel;
}

TEST(CoreMath, FastTanhBranchSwitchIsContinuous) {
  // Both branches approximate tanh to < 4 half-ulps of 1 at 1e-3 (above), so the jump across the
  // switch is at most twice that.
  const double below = FastTanh(std::nextafter(1e-3, 0.0));
  const double at = FastTanh(1e-3);
  EXPECT_NEAR(at, below, 8 * 0.5 * kEps);
  // Taylor branch: truncation is 17 x^7/315 ~ 5e-23 at 1e-3, far below rounding (2 ulp of x).
  EXPECT_NEAR(FastTanh(5e-4), static_cast<double>(RefTanh(5e-4)), 2 * kEps * 5e-4);
  EXPECT_EQ(FastTanh(0.0), 0.0);
  EXPECT_EQ(FastTanh(-1e-3), -FastTanh(1e-3));  // odd by construction (copysign)
}

TEST(CoreMath, FastTanhSaturatesWithoutNaN) {
  const double inf = std::numeric_limits<double>::infinity();
  for (double x : {20.0, 40.0, 400.0, 1e300, inf}) {
    EXPECT_EQ(FastTanh(x), 1.0) << x;  // 2/(e^{2x}+1) < 0.5 ulp of 1 for x >= 19.1
    EXPECT_EQ(FastTanh(-x), -1.0) << x;
  }
  EXPECT_TRUE(std::isnan(FastTanh(std::numeric_limits<double>::quiet_NaN())));
}

TEST(CoreMath, ValidatorsNameFieldValueAndRule) {
  std::string err;
  EXPECT_TRUE(CheckPositive(&err, "gains.k3", 1.0));
  EXPECT_FALSE(CheckPositive(&err, "gains.k3", -2.5));
  EXPECT_EQ(err, "gains.k3 = -2.5 violates gains.k3 > 0");
  EXPECT_FALSE(CheckPositive(&err, "gains.k3", 0.0));
  EXPECT_NE(err.find("gains.k3"), std::string::npos);
  EXPECT_FALSE(CheckFinite(&err, "x", std::numeric_limits<double>::infinity()));
  EXPECT_NE(err.find("must be finite"), std::string::npos);
  EXPECT_TRUE(CheckNonNegative(&err, "r1", 0.0));
  EXPECT_FALSE(CheckNonNegative(&err, "r1", -1e-9));
  EXPECT_EQ(FormatValue(0.1), "0.1");
  for (double v : {21.0 / 19.0, 1e-300, -123.456, 2.0 / 3.0})  // shortest form must round-trip
    EXPECT_EQ(std::stod(FormatValue(v)), v) << FormatValue(v);
}

}  // namespace
}  // namespace smctune
