// SinCosSmall against glibc's sin/cos over the pendulum's range.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "core/math.hpp"

namespace smctune {
namespace {

// Distance in units in the last place between two doubles of the same sign region.
double Ulps(double a, double b) {
  if (a == b) return 0.0;
  const double ulp =
      std::nextafter(std::abs(b), std::numeric_limits<double>::infinity()) - std::abs(b);
  return std::abs(a - b) / ulp;
}

TEST(CoreSinCos, AgreesWithLibmToTwoUlpsBelowHalfPi) {
  // Both are below 1 ulp from the true value (fdlibm kernels; glibc's sin/cos), so they agree
  // to 2 ulp; measured over 2e6 points including both sides of pi/4 and up to pi/2.
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> U(-1.5707963267948966, 1.5707963267948966);
  double worst_s = 0.0, worst_c = 0.0;
  for (int i = 0; i < 2000000; ++i) {
    const double x = i < 1000 ? (i - 500) * 1e-3 : U(gen);
    double s, c;
    SinCosSmall(x, &s, &c);
    worst_s = std::max(worst_s, Ulps(s, std::sin(x)));
    worst_c = std::max(worst_c, Ulps(c, std::cos(x)));
  }
  EXPECT_LE(worst_s, 2.0);
  EXPECT_LE(worst_c, 2.0);
}

TEST(CoreSinCos, ExactSpecialValuesAndFallback) {
  double s, c;
  SinCosSmall(0.0, &s, &c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
  SinCosSmall(-0.0, &s, &c);
  EXPECT_TRUE(std::signbit(s));
  SinCosSmall(1e-300, &s, &c);
  EXPECT_EQ(s, 1e-300);
  EXPECT_EQ(c, 1.0);
  // Beyond pi/2 the libm functions are used as they are.
  for (double x : {1.5707963267948966, 2.0, -3.0, 10.0}) {
    SinCosSmall(x, &s, &c);
    EXPECT_EQ(s, std::sin(x)) << x;
    EXPECT_EQ(c, std::cos(x)) << x;
  }
  SinCosSmall(std::nan(""), &s, &c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

}  // namespace
}  // namespace smctune
