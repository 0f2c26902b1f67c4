// The law's math (core/law_math.hpp) at width 1 against glibc: within 2 ulp over each function's
// range (random points plus the edges of every branch), and the special values. That every lane
// kernel gives the same bits is tests/test_core_batch_simulator.cpp's LawMathBitIdentical...
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/law_math.hpp"

namespace smctune {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// Units in the last place between a and b: the distance of their positions in the ordered set
// of doubles (0 for equal values, both NaN, or +0 and -0).
long long UlpDistance(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return 0;
  if (a == b) return 0;
  auto ord = [](double x) {
    std::int64_t i;
    std::memcpy(&i, &x, sizeof i);
    return i < 0 ? std::numeric_limits<std::int64_t>::min() - i : i;
  };
  const long long d = ord(a) - ord(b);
  return d < 0 ? -d : d;
}

struct Range {
  double lo, hi;
  bool log_scale;  // log-uniform magnitudes, both signs
};

// Largest distance of f from g over n random points of each range, the edges and extra points.
long long WorstUlp(const std::function<double(double)>& f, const std::function<double(double)>& g,
                   const std::vector<Range>& ranges, const std::vector<double>& extra,
                   double* where) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long long worst = 0;
  auto probe = [&](double x) {
    const long long d = UlpDistance(f(x), g(x));
    if (d > worst) worst = d, *where = x;
  };
  for (const Range& r : ranges) {
    probe(r.lo);
    probe(r.hi);
    for (int i = 0; i < 200000; ++i)
      probe(r.log_scale ? (i % 2 ? -1.0 : 1.0) * r.lo * std::pow(r.hi / r.lo, u(rng))
                        : r.lo + (r.hi - r.lo) * u(rng));
  }
  for (double x : extra) {
    probe(x);
    probe(std::nextafter(x, -kInf));
    probe(std::nextafter(x, kInf));
  }
  return worst;
}

double Sin(double x) {
  double s, c;
  law::SinCosSmall(x, &s, &c);
  return s;
}
double Cos(double x) {
  double s, c;
  law::SinCosSmall(x, &s, &c);
  return c;
}
double SinAny(double x) {
  double s, c;
  law::SinCosAny(x, &s, &c);
  return s;
}
double CosAny(double x) {
  double s, c;
  law::SinCosAny(x, &s, &c);
  return c;
}

TEST(LawMath, WithinTwoUlpOfGlibc) {
  struct Case {
    const char* name;
    std::function<double(double)> f, g;
    std::vector<Range> ranges;
    std::vector<double> extra;  // branch edges
  };
  const Case cases[] = {
      {"exp",
       [](double x) { return law::Exp(x); },
       [](double x) { return std::exp(x); },
       {{-745.0, 709.7, false}, {-1.0, 1.0, false}, {1e-300, 1.0, true}},
       {-708.0, 708.0, 0.34657359027997264, 709.78, -745.1, -744.0}},
      {"log",
       [](double x) { return law::Log(std::abs(x)); },
       [](double x) { return std::log(std::abs(x)); },
       {{4.9e-324, 1e308, true}, {0.5, 2.0, false}, {1.0 - 1e-6, 1.0 + 1e-6, false}},
       {1.0, 2.0, 1.4142135623730951, 0.7071067811865476, 2.2250738585072014e-308}},
      {"tanh",
       [](double x) { return law::Tanh(x); },
       [](double x) { return std::tanh(x); },
       {{1e-300, 40.0, true}, {-1.0, 1.0, false}, {0.015, 0.6, false}},
       {0.02, -0.02, 0.55, -0.55, 19.0}},
      {"sin",
       Sin,
       [](double x) { return std::sin(x); },
       {{-1.5707963267948966, 1.5707963267948966, false}},
       {0.7853981633974483, -0.7853981633974483, 1.4901161193847656e-08}},
      {"cos",
       Cos,
       [](double x) { return std::cos(x); },
       {{-1.5707963267948966, 1.5707963267948966, false}},
       {0.7853981633974483, -0.7853981633974483, 1.4901161193847656e-08}},
      {"sin (any x)",
       SinAny,
       [](double x) { return std::sin(x); },
       {{-1.6e6, 1.6e6, false}, {-10.0, 10.0, false}},
       {1.6470993291652855e6}},
      {"cos (any x)",
       CosAny,
       [](double x) { return std::cos(x); },
       {{-1.6e6, 1.6e6, false}, {-10.0, 10.0, false}},
       {1.6470993291652855e6}},
  };
  for (const Case& c : cases) {
    double where = 0.0;
    const long long worst = WorstUlp(c.f, c.g, c.ranges, c.extra, &where);
    EXPECT_LE(worst, 2) << c.name << " at x = " << where;
    RecordProperty(std::string("worst_ulp_") + c.name, std::to_string(worst));
  }
}

TEST(LawMath, SpecialValues) {
  EXPECT_EQ(law::Exp(0.0), 1.0);
  EXPECT_EQ(law::Exp(-kInf), 0.0);
  EXPECT_EQ(law::Exp(kInf), kInf);
  EXPECT_EQ(law::Exp(709.8), kInf);  // overflow
  EXPECT_EQ(law::Exp(-746.0), 0.0);  // underflow
  EXPECT_GT(law::Exp(-745.0), 0.0);  // subnormal
  EXPECT_TRUE(std::isnan(law::Exp(kNan)));
  EXPECT_EQ(law::Log(1.0), 0.0);
  EXPECT_EQ(law::Log(0.0), -kInf);
  EXPECT_EQ(law::Log(-0.0), -kInf);
  EXPECT_EQ(law::Log(kInf), kInf);
  EXPECT_TRUE(std::isnan(law::Log(-1.0)));
  EXPECT_TRUE(std::isnan(law::Log(-kInf)));
  EXPECT_TRUE(std::isnan(law::Log(kNan)));
  EXPECT_EQ(law::Log(4.9406564584124654e-324), std::log(4.9406564584124654e-324));
  EXPECT_EQ(law::Tanh(0.0), 0.0);
  EXPECT_TRUE(std::signbit(law::Tanh(-0.0)));
  EXPECT_EQ(law::Tanh(kInf), 1.0);
  EXPECT_EQ(law::Tanh(-kInf), -1.0);
  EXPECT_EQ(law::Tanh(1e300), 1.0);
  EXPECT_TRUE(std::isnan(law::Tanh(kNan)));
  for (double x : {0.3, 0.01, 0.7, 3.0}) EXPECT_EQ(law::Tanh(-x), -law::Tanh(x)) << x;  // odd
  double s, c;
  law::SinCosSmall(-0.0, &s, &c);
  EXPECT_TRUE(std::signbit(s));
  EXPECT_EQ(c, 1.0);
  law::SinCosSmall(1e-300, &s, &c);
  EXPECT_EQ(s, 1e-300);
  for (double x : {1.5707963267948966, 2.0, -3.0, 10.0}) {  // beyond pi/2: libm as it is
    law::SinCosSmall(x, &s, &c);
    EXPECT_EQ(s, std::sin(x)) << x;
    EXPECT_EQ(c, std::cos(x)) << x;
  }
  for (double x : {1e7, -3e9, kInf, kNan}) {  // |x| >= 2^19 pi or not finite: libm
    law::SinCosAny(x, &s, &c);
    EXPECT_EQ(UlpDistance(s, std::sin(x)), 0) << x;
    EXPECT_EQ(UlpDistance(c, std::cos(x)), 0) << x;
  }
  law::SinCosSmall(kNan, &s, &c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  EXPECT_EQ(law::Sgn(-2.5), -1.0);
  EXPECT_EQ(law::Sgn(0.0), 0.0);
  EXPECT_EQ(law::Sgn(kNan), 0.0);
}

}  // namespace
}  // namespace smctune
