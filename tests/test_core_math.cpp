// Unit tests of core/math.hpp: sgn, validators (the law's math: test_core_law_math.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/math.hpp"

namespace smctune {
namespace {

TEST(CoreMath, SgnAtKnownPoints) {
  EXPECT_EQ(Sgn(3.5), 1.0);
  EXPECT_EQ(Sgn(-1e-300), -1.0);
  EXPECT_EQ(Sgn(0.0), 0.0);
  EXPECT_EQ(Sgn(-0.0), 0.0);
  EXPECT_EQ(Sgn(std::numeric_limits<double>::infinity()), 1.0);
  EXPECT_EQ(Sgn(-std::numeric_limits<double>::infinity()), -1.0);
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
