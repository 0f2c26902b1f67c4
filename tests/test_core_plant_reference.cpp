// Unit tests of core/plant.hpp (inverted pendulum f, b), core/reference.hpp (eq. 58, noise) and
// core/disturbance.hpp, against the formulas of docs/spec.md sections 2 and 9.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/disturbance.hpp"
#include "core/math.hpp"
#include "core/plant.hpp"
#include "core/reference.hpp"

namespace smctune {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kPi = std::numbers::pi;

TEST(CorePlant, UprightAtRestHasZeroDriftAndKnownGain) {
  const InvertedPendulum plant(InvertedPendulum::Params{});
  const PlantTerms pt = plant.Eval(0.0, 0.0, 0.0);
  EXPECT_EQ(pt.f, 0.0);  // sin 0 = 0 exactly, so both terms of f vanish exactly
  const double expected_b = (1.0 / 1.1) / (0.5 * (4.0 / 3.0 - 0.1 / 1.1));
  // Same operations in a different order: a handful of roundings, each 0.5 ulp.
  EXPECT_NEAR(pt.b, expected_b, 4 * kEps * expected_b);
  EXPECT_NEAR(pt.b, 1.4634146341463414, 1e-15);  // 60/41, worked by hand: (10/11)/(0.5*(41/33))
  EXPECT_EQ(plant.type(), "inverted_pendulum");
}

TEST(CorePlant, NonzeroStateMatchesSpecFormula) {
  const InvertedPendulum plant(InvertedPendulum::Params{});
  const double mc = 1.0, mp = 0.1, l = 0.5, g = 9.8, M = mc + mp;
  for (const auto& [x1, x2] :
       std::vector<std::pair<double, double>>{{0.3, -1.2}, {-0.7, 2.5}, {1.2, 0.0}, {-1.5, -4.0}}) {
    const double c = std::cos(x1), s = std::sin(x1);
    const double den = l * (4.0 / 3.0 - mp * c * c / M);
    const double f = (g * s - mp * l * x2 * x2 * c * s / M) / den;
    const double b = (c / M) / den;
    const PlantTerms pt = plant.Eval(x1, x2, 0.0);
    // ~10 roundings in each expression, evaluated in a different order (1/M vs /M): 16 ulp of
    // the largest term (|g s / den| bounds the cancellation in f).
    EXPECT_NEAR(pt.f, f, 16 * kEps * std::abs(g * s / den)) << x1 << "," << x2;
    EXPECT_NEAR(pt.b, b, 16 * kEps * std::abs(b)) << x1 << "," << x2;
    // EvalWithSin with the same sin/cos is the same arithmetic: bit-identical.
    const PlantTerms pw = plant.EvalWithSin(x1, x2, s, c);
    EXPECT_EQ(pw.f, pt.f);
    EXPECT_EQ(pw.b, pt.b);
  }
  // f is odd in x1 and even in x2; b is even in x1 (cos), independent of x2. Exact symmetry:
  // sin(-x) = -sin(x) and cos(-x) = cos(x) bit for bit in glibc.
  EXPECT_EQ(plant.Eval(-0.4, 1.0, 0.0).f, -plant.Eval(0.4, 1.0, 0.0).f);
  EXPECT_EQ(plant.Eval(0.4, -1.0, 0.0).f, plant.Eval(0.4, 1.0, 0.0).f);
  EXPECT_EQ(plant.Eval(-0.4, 3.0, 0.0).b, plant.Eval(0.4, 0.0, 0.0).b);
}

TEST(CorePlant, CustomParamsEnterTheFormula) {
  InvertedPendulum::Params p;
  p.mc = 2.0, p.mp = 0.5, p.l = 1.0, p.g = 10.0;
  const InvertedPendulum plant(p);
  // x = (pi/2, 0): cos = 6e-17 ~ 0, so den = l*4/3 and f = g/den, b ~ 0.
  const PlantTerms pt = plant.Eval(kPi / 2, 0.0, 0.0);
  EXPECT_NEAR(pt.f, 10.0 / (4.0 / 3.0), 1e-14);  // cos^2(pi/2) ~ 4e-33: only rounding remains
  EXPECT_NEAR(pt.b, 0.0, 1e-15);                 // b ~ cos(pi/2)/M/den ~ 2e-17
  EXPECT_EQ(plant.params().mc, 2.0);
}

TEST(CorePlant, ParamsIsValidRejectsNonpositiveNamingTheField) {
  std::string err;
  EXPECT_TRUE(InvertedPendulum::Params{}.IsValid(&err));
  struct Case {
    double InvertedPendulum::Params::*field;
    const char* name;
  };
  for (const Case& c : {Case{&InvertedPendulum::Params::mc, "plant.mc"},
                        Case{&InvertedPendulum::Params::mp, "plant.mp"},
                        Case{&InvertedPendulum::Params::l, "plant.l"},
                        Case{&InvertedPendulum::Params::g, "plant.g"}}) {
    for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                       std::numeric_limits<double>::infinity()}) {
      InvertedPendulum::Params p;
      p.*(c.field) = bad;
      err.clear();
      EXPECT_FALSE(p.IsValid(&err)) << c.name << " = " << bad;
      EXPECT_NE(err.find(c.name), std::string::npos) << err;
      EXPECT_FALSE(p.IsValid(nullptr));
      try {
        InvertedPendulum plant(p);
        ADD_FAILURE() << "constructor accepted " << c.name << " = " << bad;
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(c.name), std::string::npos) << e.what();
      }
    }
  }
}

TEST(CoreDisturbance, PaperDisturbanceAndNone) {
  const Disturbance d;  // sin x1 + 5 sin(pi t)
  // Direct evaluation of the formula of docs/spec.md section 2; same two sin calls, one add: 1 ulp
  // of the sum's terms.
  for (double t : {0.0, 0.25, 1.7, 7.9})
    for (double x1 : {-0.3, 0.0, 0.05})
      EXPECT_NEAR(d(t, x1), std::sin(x1) + 5.0 * std::sin(kPi * t), 6 * kEps) << t << "," << x1;
  EXPECT_NEAR(d(0.5, 0.0), 5.0, 4 * kEps);  // sin(pi/2) = 1 to rounding
  EXPECT_EQ(d.StatePartFromSin(std::sin(0.2)), d.StatePart(0.2));
  const Disturbance none = Disturbance::None();
  EXPECT_EQ(none(3.3, 0.4), 0.0);
  Disturbance bad;
  bad.omega = std::numeric_limits<double>::infinity();
  std::string err;
  EXPECT_FALSE(bad.IsValid(&err));
  EXPECT_NE(err.find("disturbance.omega"), std::string::npos) << err;
}

// ---- Eq. 58 reference -------------------------------------------------------------------------

ReferenceSpec Eq58() {
  ReferenceSpec r;
  r.kind = ReferenceKind::kPaperEq58;
  return r;
}

TEST(CoreReference, ConstantReference) {
  ReferenceSpec r;
  r.value = 0.25;
  const RefSample a = r.Eval(3.0);
  EXPECT_EQ(a.r, 0.25);
  EXPECT_EQ(a.r_dot, 0.0);
  EXPECT_EQ(a.r_ddot, 0.0);
}

TEST(CoreReference, Eq58SegmentBoundaryValues) {
  const ReferenceSpec ref = Eq58();
  // Holds 0.5, 0, -0.5, 0 between ramps; zero outside [0, 8).
  const double expected[] = {0.0, 0.5, 0.5, 0.0, 0.0, -0.5, -0.5, 0.0, 0.0};
  for (int k = 0; k <= 8; ++k) {
    const RefSample a = ref.Eval(k);
    // At a ramp start t = k, sin(2 pi k) is ~k*2.4e-16 instead of 0, divided by 4 pi: < 2e-16.
    EXPECT_NEAR(a.r, expected[k], 2e-16) << "t = " << k;
    // r_dot = 0.5 (1 - cos 2 pi k) = 0 exactly or to 1 ulp; r_ddot = pi sin(2 pi k) ~ 8k e-16.
    EXPECT_NEAR(a.r_dot, 0.0, 1e-16) << "t = " << k;
    EXPECT_NEAR(a.r_ddot, 0.0, 8 * 8e-16) << "t = " << k;
  }
  EXPECT_NEAR(ref.Eval(0.5).r, 0.25, 1e-16);  // 0.25 - sin(pi)/(4 pi): sin(pi) ~ 1.2e-16
  EXPECT_EQ(ref.Eval(1.5).r, 0.5);
  EXPECT_EQ(ref.Eval(5.5).r, -0.5);
  EXPECT_EQ(ref.Eval(-0.1).r, 0.0);
  EXPECT_EQ(ref.Eval(8.5).r, 0.0);
}

TEST(CoreReference, Eq58IsC2AcrossEverySegmentEnd) {
  const ReferenceSpec ref = Eq58();
  const double delta = 1e-9;  // left limit taken this far before the boundary
  for (int k = 1; k <= 8; ++k) {
    const RefSample left = ref.Eval(k - delta), right = ref.Eval(k);
    // r' -> 0 at the ends, r' ~ pi^2 delta^2 there: the jump in r over delta is ~delta^3 plus
    // rounding of sin near 2 pi k (~k*2.4e-16/(4 pi)); 1e-14 covers both with margin.
    EXPECT_NEAR(left.r, right.r, 1e-14) << "t = " << k;
    // r'' ~ 2 pi^2 delta ~ 2e-8 at the left limit, so r' differs by <= pi^2 delta^2 + rounding.
    EXPECT_NEAR(left.r_dot, right.r_dot, 1e-14) << "t = " << k;
    // r''' = +-2 pi^2 cos(2 pi t) is bounded by 2 pi^2: r'' moves by <= 2 pi^2 delta ~ 2e-8.
    EXPECT_NEAR(left.r_ddot, right.r_ddot, 2 * kPi * kPi * delta * 1.01 + 1e-14) << "t = " << k;
  }
}

TEST(CoreReference, Eq58DerivativesMatchCentralDifferences) {
  const ReferenceSpec ref = Eq58();
  const double h = 1e-4;
  // Central difference error: h^2/6 max|r'''| (+ rounding eps |r| / h). For r', r''' is bounded by
  // 2 pi^2 (~19.7) -> 3.3e-8; rounding ~1e-12. For r'' from r', r'''' <= 4 pi^3 (~124) -> 2.1e-7.
  const double tol_dot = h * h / 6.0 * 2 * kPi * kPi * 1.1 + 1e-11;
  const double tol_ddot = h * h / 6.0 * 4 * kPi * kPi * kPi * 1.1 + 1e-11;
  int checked = 0;
  for (double t = 0.013; t < 8.0; t += 0.0417) {
    const double frac = t - std::floor(t);
    if (frac < 2 * h || frac > 1 - 2 * h) continue;  // both FD points inside one segment
    const RefSample a = ref.Eval(t);
    const RefSample p = ref.Eval(t + h), m = ref.Eval(t - h);
    EXPECT_NEAR(a.r_dot, (p.r - m.r) / (2 * h), tol_dot) << "t = " << t;
    EXPECT_NEAR(a.r_ddot, (p.r_dot - m.r_dot) / (2 * h), tol_ddot) << "t = " << t;
    ++checked;
  }
  EXPECT_GT(checked, 150);
  // Ramp peak: r'(0.5) = 0.5 (1 - cos pi) = 1 and r''(0.25) = pi sin(pi/2) = pi (1 ulp each).
  EXPECT_NEAR(ref.Eval(0.5).r_dot, 1.0, 2 * kEps);
  EXPECT_NEAR(ref.Eval(0.25).r_ddot, kPi, 2 * kEps * kPi);
  EXPECT_NEAR(ref.Eval(2.5).r_dot, -1.0, 2 * kEps);  // descending ramp
  EXPECT_NEAR(ref.Eval(6.25).r_ddot, kPi, 4 * kEps * kPi);
}

TEST(CoreReference, StepHoldsThenJumpsBySizeAtItsTime) {
  ReferenceSpec r;
  r.kind = ReferenceKind::kStep;
  r.value = 0.2;
  r.time = 0.5;
  r.size = -1.5;
  EXPECT_EQ(r.Eval(0.0).r, 0.2);
  EXPECT_EQ(r.Eval(std::nextafter(0.5, 0.0)).r, 0.2);
  EXPECT_EQ(r.Eval(0.5).r, 0.2 + -1.5);  // the step belongs to t >= time
  EXPECT_EQ(r.Eval(9.0).r, 0.2 + -1.5);
  EXPECT_EQ(r.Eval(0.5).r_dot, 0.0);
  EXPECT_EQ(r.Eval(0.5).r_ddot, 0.0);
}

TEST(CoreReference, RampRisesBySlopeFromItsTime) {
  ReferenceSpec r;
  r.kind = ReferenceKind::kRamp;
  r.value = 1.0;
  r.time = 2.0;
  r.slope = 0.25;
  EXPECT_EQ(r.Eval(1.0).r, 1.0);
  EXPECT_EQ(r.Eval(1.0).r_dot, 0.0);
  EXPECT_EQ(r.Eval(2.0).r, 1.0);
  EXPECT_EQ(r.Eval(2.0).r_dot, 0.25);
  EXPECT_EQ(r.Eval(6.0).r, 2.0);  // 1 + 0.25 * 4, exact in binary
  EXPECT_EQ(r.Eval(6.0).r_ddot, 0.0);
}

TEST(CoreReference, SumOfSinesAndItsDerivativesMatchCentralDifferences) {
  ReferenceSpec r;
  r.kind = ReferenceKind::kSine;
  r.value = 0.1;
  r.sines = {{0.3, 0.5, 0.2}, {0.05, 3.0, -1.0}};
  const double t0 = 0.37;
  const double expect =
      0.1 + 0.3 * std::sin(2 * kPi * 0.5 * t0 + 0.2) + 0.05 * std::sin(2 * kPi * 3.0 * t0 - 1.0);
  EXPECT_NEAR(r.Eval(t0).r, expect, 4 * kEps);
  // Central differences: error h^2/6 max|r'''| with |r'''| <= sum a w^3 = 0.3 pi^3 +
  // 0.05 (6 pi)^3 ~ 355, so 1e-8/6 * 355 = 5.9e-7 for r'; for r'' from r', the fourth
  // derivative is <= 0.3 pi^4 + 0.05 (6 pi)^4 ~ 6.3e3 -> 1.1e-5. Rounding: eps |r| / h ~ 1e-12.
  const double h = 1e-4;
  for (double t = 0.0; t < 4.0; t += 0.173) {
    const RefSample a = r.Eval(t), p = r.Eval(t + h), m = r.Eval(t - h);
    EXPECT_NEAR(a.r_dot, (p.r - m.r) / (2 * h), 6.5e-7) << "t = " << t;
    EXPECT_NEAR(a.r_ddot, (p.r_dot - m.r_dot) / (2 * h), 1.2e-5) << "t = " << t;
  }
}

TEST(CoreReference, TableInterpolatesHoldsItsEndsAndGivesTheSegmentSlope) {
  ReferenceSpec r;
  r.kind = ReferenceKind::kTable;
  r.points = {{1.0, 0.0}, {2.0, 1.0}, {4.0, 0.0}};
  EXPECT_EQ(r.Eval(0.0).r, 0.0);  // before the first point: its value, no slope
  EXPECT_EQ(r.Eval(0.0).r_dot, 0.0);
  EXPECT_EQ(r.Eval(1.5).r, 0.5);
  EXPECT_EQ(r.Eval(1.5).r_dot, 1.0);
  EXPECT_EQ(r.Eval(2.0).r, 1.0);  // a knot takes the segment that starts there
  EXPECT_EQ(r.Eval(2.0).r_dot, -0.5);
  EXPECT_EQ(r.Eval(3.0).r, 0.5);
  EXPECT_EQ(r.Eval(4.0).r, 0.0);  // the last point and after: held
  EXPECT_EQ(r.Eval(4.0).r_dot, 0.0);
  EXPECT_EQ(r.Eval(7.0).r, 0.0);
  r.points = {{0.5, 3.0}};  // one point: a constant
  EXPECT_EQ(r.Eval(0.0).r, 3.0);
  EXPECT_EQ(r.Eval(1.0).r, 3.0);
}

TEST(CoreReference, IsValidNamesTheFieldAndTheRule) {
  const auto message = [](const ReferenceSpec& r) {
    std::string err;
    EXPECT_FALSE(r.IsValid(&err));
    return err;
  };
  ReferenceSpec r;
  r.kind = ReferenceKind::kTable;
  EXPECT_NE(message(r).find("reference.points is empty"), std::string::npos);
  r.points = {{0.0, 0.0}, {1.0, 1.0}, {1.0, 2.0}};
  EXPECT_NE(message(r).find("reference.points[2][0] = 1 violates strictly increasing time"),
            std::string::npos)
      << message(r);
  r = {};
  r.kind = ReferenceKind::kSine;
  EXPECT_NE(message(r).find("reference.sines is empty"), std::string::npos);
  r.sines = {{1.0, 0.0, 0.0}};
  EXPECT_NE(message(r).find("reference.sines[0].frequency = 0 violates"), std::string::npos)
      << message(r);
  r = {};
  r.kind = ReferenceKind::kStep;
  r.time = -1.0;
  EXPECT_NE(message(r).find("reference.time = -1 violates reference.time >= 0"), std::string::npos)
      << message(r);
  r.time = 0.0;
  r.size = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(r).find("reference.size = nan violates must be finite"), std::string::npos)
      << message(r);
}

TEST(CoreReference, EveryKeyAppliesToSomeKind) {
  for (const ReferenceKey& k : kReferenceKeys) {
    bool some = false;
    for (const auto& n : kReferenceKindNames) some = some || ReferenceKeyApplies(k.key, n.value);
    EXPECT_TRUE(some) << k.key;
  }
  EXPECT_FALSE(ReferenceKeyApplies("value", ReferenceKind::kTable));
  EXPECT_FALSE(ReferenceKeyApplies("nonsense", ReferenceKind::kConstant));
}

TEST(CoreReference, KindStringsRoundTripAndRejectUnknown) {
  EXPECT_EQ(ReferenceKindFromString(ToString(ReferenceKind::kPaperEq58)),
            ReferenceKind::kPaperEq58);
  EXPECT_EQ(ReferenceKindFromString("constant"), ReferenceKind::kConstant);
  try {
    ReferenceKindFromString("eq58");
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("paper-eq58"), std::string::npos) << e.what();
  }
}

// ---- Noise --------------------------------------------------------------------------------------

TEST(CoreNoise, SameSeedSameSequenceDifferentSeedDifferent) {
  NoiseSource a(42), b(42), c(43);
  int differ = 0;
  for (int i = 0; i < 1000; ++i) {
    const double va = a.Next(), vb = b.Next(), vc = c.Next();
    EXPECT_EQ(va, vb) << i;
    differ += va != vc;
  }
  EXPECT_EQ(differ, 1000);  // 53-bit draws from unrelated streams never coincide by chance
}

TEST(CoreNoise, UniformOnMinusOneOneWithCltMoments) {
  NoiseSource n(7);
  const int count = 100000;
  double sum = 0.0, sum2 = 0.0, lo = 1.0, hi = -1.0;
  for (int i = 0; i < count; ++i) {
    const double v = n.Next();
    ASSERT_GE(v, -1.0);
    ASSERT_LT(v, 1.0);
    sum += v;
    sum2 += v * v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  const double mean = sum / count, m2 = sum2 / count;
  // CLT: sd of the sample mean is sqrt(Var U / N) = sqrt(1/3 / 1e5) = 1.83e-3; 5 sigma.
  EXPECT_NEAR(mean, 0.0, 5 * std::sqrt(1.0 / 3.0 / count));
  // E[U^2] = 1/3, Var(U^2) = 1/5 - 1/9 = 4/45: sd of the mean of U^2 is 9.4e-4; 5 sigma.
  EXPECT_NEAR(m2, 1.0 / 3.0, 5 * std::sqrt(4.0 / 45.0 / count));
  // The extreme of 1e5 uniforms is within ~1/N of the end with probability 1 - e^{-20}: 2e-4.
  EXPECT_LT(lo, -1.0 + 2e-4);
  EXPECT_GT(hi, 1.0 - 2e-4);
}

TEST(CoreNoise, FirstDrawOfSplitmix64IsPinned) {
  // splitmix64 with seed 0: first output 0xE220A8397B1DCDAF (Steele et al.; widely tabulated).
  NoiseSource n(0);
  const std::uint64_t z = 0xE220A8397B1DCDAFULL;
  EXPECT_EQ(n.Next(), 2.0 * (static_cast<double>(z >> 11) * 0x1.0p-53) - 1.0);
}

}  // namespace
}  // namespace smctune
