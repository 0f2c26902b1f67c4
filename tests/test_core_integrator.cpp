// Unit tests of core/integrator.hpp: RK4 order and stability, dopri5 tolerance proportionality,
// statistics counters, and the failure statuses.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <string>

#include "core/integrator.hpp"
#include "core/math.hpp"

namespace smctune {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Readable names in failure messages (gtest would print the enum's bytes).
std::string Name(AdvanceStatus s) {
  switch (s) {
    case AdvanceStatus::kOk:
      return "kOk";
    case AdvanceStatus::kStepTooSmall:
      return "kStepTooSmall";
    case AdvanceStatus::kTooManySteps:
      return "kTooManySteps";
  }
  return "?";
}

IntegratorOptions Rk4(int substeps) {
  IntegratorOptions o;
  o.kind = IntegratorKind::kRk4;
  o.substeps = substeps;
  return o;
}
IntegratorOptions Dopri5(double rtol, double atol) {
  IntegratorOptions o;
  o.kind = IntegratorKind::kDopri5;
  o.rtol = rtol;
  o.atol = atol;
  return o;
}

// y' = lambda y, y(0) = 1, integrated over [0, 1]; returns |y(1) - e^lambda|.
double LinearError(const IntegratorOptions& o, double lambda) {
  Integrator in(o, 1);
  double y = 1.0;
  auto f = [lambda](double, const double* yy, double* dy) { dy[0] = lambda * yy[0]; };
  EXPECT_EQ(in.Advance(f, 0.0, 1.0, &y), AdvanceStatus::kOk);
  return std::abs(y - std::exp(lambda));
}

// Rotation y1' = y2, y2' = -y1 from (1, 0) over [0, T]: exact (cos T, -sin T).
double RotationError(const IntegratorOptions& o, double T, Integrator* out_stats = nullptr) {
  Integrator in(o, 2);
  double y[2] = {1.0, 0.0};
  auto f = [](double, const double* yy, double* dy) {
    dy[0] = yy[1];
    dy[1] = -yy[0];
  };
  EXPECT_EQ(in.Advance(f, 0.0, T, y), AdvanceStatus::kOk);
  if (out_stats) *out_stats = in;
  return std::hypot(y[0] - std::cos(T), y[1] + std::sin(T));
}

TEST(CoreIntegrator, Rk4IsFourthOrderOnLinearDecay) {
  // Errors ~1e-8 .. 1e-10 at these h: far above rounding (1e-16 per step), so the ratio measures
  // truncation. Observed order log2(e(h)/e(h/2)) -> 4 with an O(h) correction (~0.05 at h = 0.05).
  for (double lambda : {-1.0, -3.0, 0.7}) {
    for (int n : {20, 40}) {
      const double order = std::log2(LinearError(Rk4(n), lambda) / LinearError(Rk4(2 * n), lambda));
      EXPECT_NEAR(order, 4.0, 0.1) << "lambda " << lambda << " n " << n;
    }
  }
}

TEST(CoreIntegrator, Rk4IsFourthOrderOnRotation) {
  for (int n : {40, 80}) {
    const double ratio = RotationError(Rk4(n), 2 * M_PI) / RotationError(Rk4(2 * n), 2 * M_PI);
    // 2^(4 +- 0.1): ratio within [14.9, 17.1].
    EXPECT_NEAR(std::log2(ratio), 4.0, 0.1) << n;
  }
  // One RK4 step of the rotation is the degree-4 Taylor polynomial of e^{hJ}: with h = 0.1 the
  // error after 2 pi / h ~ 63 steps is ~ 63 * h^5/120 = 5e-6 in phase; check it is that size.
  const double e = RotationError(Rk4(63), 2 * M_PI);
  EXPECT_GT(e, 1e-7);
  EXPECT_LT(e, 1e-5);
}

TEST(CoreIntegrator, Rk4OneStepIsTheStabilityPolynomial) {
  // y1 = R(z) y0 with R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24 exactly for the linear test equation.
  for (double z : {-0.5, -1.0, -2.0, -2.7, -2.9, 0.3}) {
    Integrator in(Rk4(1), 1);
    double y = 1.0;
    auto f = [z](double, const double* yy, double* dy) { dy[0] = z * yy[0]; };
    in.Advance(f, 0.0, 1.0, &y);
    const double R = 1 + z + z * z / 2 + z * z * z / 6 + z * z * z * z / 24;
    EXPECT_NEAR(y, R, 16 * kEps * 4) << z;  // sum of 5 terms of size <= 4: a few ulp of 4
  }
  // |R(-kRk4RealStabilityLimit)| = 1: the constant is the real-axis stability boundary.
  // R'(z) ~ -1.5 there, so a 16-digit constant gives |R - 1| ~ 1e-15 plus term rounding ~ 1e-15.
  const double z = -kRk4RealStabilityLimit;
  const double R = 1 + z + z * z / 2 + z * z * z / 6 + z * z * z * z / 24;
  EXPECT_NEAR(R, 1.0, 1e-14);
}

TEST(CoreIntegrator, Rk4RealStabilityLimit) {
  // lambda h = -2.7: |R| = 0.879 < 1, bounded; lambda h = -2.9: |R| = 1.187 > 1, grows like
  // 1.187^n (200 steps: ~8e14).
  auto run = [](double lambda_h) {
    Integrator in(Rk4(200), 1);
    double y = 1.0;
    auto f = [lambda_h](double, const double* yy, double* dy) { dy[0] = lambda_h * yy[0]; };
    in.Advance(f, 0.0, 200.0, &y);  // h = 1
    return std::abs(y);
  };
  EXPECT_LT(run(-2.7), 1.0);
  EXPECT_LT(run(-2.7), 1e-10);  // 0.879^200 = 6e-12
  EXPECT_GT(run(-2.9), 1e14);   // 1.187^200 = 8e14
  EXPECT_LT(run(-2.78), 1.0);   // just inside the limit 2.785: |R| = 0.997
  EXPECT_GT(run(-2.79), 1.0);   // just outside: |R| = 1.0016
}

TEST(CoreIntegrator, Rk4StatsCountFourEvalsPerStep) {
  Integrator in(Rk4(7), 2);
  long calls = 0;
  auto f = [&calls](double, const double* yy, double* dy) {
    ++calls;
    dy[0] = yy[1];
    dy[1] = -yy[0];
  };
  double y[2] = {1.0, 0.0};
  in.Advance(f, 0.0, 0.7, y);
  in.Advance(f, 0.7, 1.4, y);
  EXPECT_EQ(in.stats().accepted, 14);
  EXPECT_EQ(in.stats().rejected, 0);
  EXPECT_EQ(in.stats().rhs_evals, 4 * 14);
  EXPECT_EQ(calls, in.stats().rhs_evals);
  EXPECT_NEAR(in.stats().h_smallest, 0.1, 1e-15);  // 0.7/7 in floating point: 1 ulp
  EXPECT_NEAR(in.stats().h_largest, 0.1, 1e-15);
}

TEST(CoreIntegrator, Rk4LastStageLandsExactlyOnT1) {
  // Advance() sets the last stage time to t1 itself, so a time-only RHS sees t1 bit for bit.
  Integrator in(Rk4(3), 1);
  double last_t = -1.0;
  auto f = [&last_t](double t, const double*, double* dy) {
    last_t = t;
    dy[0] = 0.0;
  };
  double y = 0.0;
  in.Advance(f, 0.1, 0.7, &y);
  EXPECT_EQ(last_t, 0.7);
}

TEST(CoreIntegrator, Dopri5MeetsItsToleranceAndScalesWithIt) {
  double prev = 0.0;
  for (double tol : {1e-6, 1e-8, 1e-10}) {
    // Rotation over T = 10 (|y| = 1, non-contractive): with local error <= tol per step the
    // global error of this tolerance-proportional pair is C tol with C = O(1) (observed ~1);
    // 10 tol allows for the ~100-300 steps' accumulation.
    const double e = RotationError(Dopri5(tol, 1e-3 * tol), 10.0);
    EXPECT_LT(e, 10 * tol) << tol;
    EXPECT_GT(e, 1e-3 * tol) << tol;  // not vastly better: the controller is not wasting steps
    // Error proportional to tol: a factor 100 in tol moves the error by 100^(1 +- 0.25).
    if (prev > 0) {
      EXPECT_NEAR(std::log10(prev / e), 2.0, 0.5) << tol;
    }
    prev = e;
    // Decay y' = -2 y over [0, 3]: relative error against e^-6 is rtol-scale (atol 1e-3 rtol
    // is below |y| rtol for |y| >= e^-6 = 2.5e-3 only by 2.5x: allow 10 rtol relative).
    Integrator in(Dopri5(tol, 1e-3 * tol), 1);
    double y = 1.0;
    auto g = [](double, const double* yy, double* dy) { dy[0] = -2.0 * yy[0]; };
    ASSERT_EQ(in.Advance(g, 0.0, 3.0, &y), AdvanceStatus::kOk);
    EXPECT_LT(std::abs(y - std::exp(-6.0)) / std::exp(-6.0), 10 * tol) << tol;
  }
}

TEST(CoreIntegrator, Dopri5StatsCountFsal) {
  // Per Advance() call: one k1 evaluation, then 6 per attempted step (k7 becomes the next k1).
  Integrator in(Dopri5(1e-8, 1e-11), 2);
  long calls = 0;
  auto f = [&calls](double, const double* yy, double* dy) {
    ++calls;
    dy[0] = yy[1];
    dy[1] = -yy[0];
  };
  double y[2] = {1.0, 0.0};
  const int n_calls = 5;
  for (int i = 0; i < n_calls; ++i) ASSERT_EQ(in.Advance(f, i, i + 1.0, y), AdvanceStatus::kOk);
  const IntegratorStats& s = in.stats();
  EXPECT_EQ(calls, s.rhs_evals);
  EXPECT_EQ(s.rhs_evals, n_calls + 6 * (s.accepted + s.rejected));
  EXPECT_GE(s.accepted, n_calls);
  EXPECT_GT(s.h_smallest, 0.0);
  EXPECT_LE(s.h_smallest, s.h_largest);
  EXPECT_LE(s.h_largest, 1.0);
  // A tight tolerance forces rejections from the initial full-span step guess.
  Integrator in2(Dopri5(1e-10, 1e-13), 2);
  double y2[2] = {1.0, 0.0};
  in2.Advance(f, 0.0, 5.0, y2);
  EXPECT_GT(in2.stats().rejected, 0);
  EXPECT_EQ(in2.stats().rhs_evals, 1 + 6 * (in2.stats().accepted + in2.stats().rejected));
}

TEST(CoreIntegrator, Dopri5BlowUpReturnsStepTooSmallNotNaN) {
  // y' = y^2, y(0) = 1: y = 1/(1 - t) blows up at t = 1. Integrating past it must fail with
  // kStepTooSmall (the step needed shrinks like 1 - t), never succeed and never throw.
  IntegratorOptions o = Dopri5(1e-9, 1e-12);
  o.h_min = 1e-10;
  Integrator in(o, 1);
  double y = 1.0;
  auto f = [](double, const double* yy, double* dy) { dy[0] = yy[0] * yy[0]; };
  AdvanceStatus st = AdvanceStatus::kOk;
  EXPECT_NO_THROW(st = in.Advance(f, 0.0, 2.0, &y));
  EXPECT_EQ(Name(st), "kStepTooSmall") << "y = " << y << ", h_smallest = " << in.stats().h_smallest;
  // No accepted step below h_min ("a step below h_min is a failure").
  EXPECT_GE(in.stats().h_smallest, o.h_min);
}

TEST(CoreIntegrator, Dopri5NeverAcceptsANonFiniteStep) {
  // An RHS that turns NaN at t > 0.5 cannot meet any tolerance: the error test must reject
  // (non-finite error -> shrink) until h < h_min, and the state must stay finite.
  IntegratorOptions o = Dopri5(1e-8, 1e-11);
  o.h_min = 1e-9;
  Integrator in(o, 1);
  double y = 1.0;
  auto f = [](double t, const double* yy, double* dy) {
    dy[0] = t > 0.5 ? std::numeric_limits<double>::quiet_NaN() : -yy[0];
  };
  const AdvanceStatus st = in.Advance(f, 0.0, 1.0, &y);
  EXPECT_EQ(Name(st), "kStepTooSmall");
  EXPECT_TRUE(std::isfinite(y)) << y;
}

TEST(CoreIntegrator, Dopri5StepBudget) {
  IntegratorOptions o = Dopri5(1e-12, 1e-15);
  o.max_steps = 5;
  Integrator in(o, 2);
  double y[2] = {1.0, 0.0};
  auto f = [](double, const double* yy, double* dy) {
    dy[0] = yy[1];
    dy[1] = -yy[0];
  };
  // ~1000 steps are needed at rtol 1e-12 over [0, 10]; a budget of 5 is exhausted.
  EXPECT_EQ(Name(in.Advance(f, 0.0, 10.0, y)), "kTooManySteps");
}

TEST(CoreIntegrator, Dopri5ExactForPolynomialOfLowDegree) {
  // y' = 3 t^2 (y = t^3) is integrated exactly by a 5th-order pair: error only from rounding.
  Integrator in(Dopri5(1e-6, 1e-9), 1);
  double y = 0.0;
  auto f = [](double t, const double*, double* dy) { dy[0] = 3 * t * t; };
  ASSERT_EQ(in.Advance(f, 0.0, 2.0, &y), AdvanceStatus::kOk);
  EXPECT_NEAR(y, 8.0, 64 * kEps * 8);  // a handful of steps, ~10 roundings each
}

TEST(CoreIntegrator, OptionsValidation) {
  std::string err;
  EXPECT_TRUE(Rk4(1).IsValid(&err));
  EXPECT_FALSE(Rk4(0).IsValid(&err));
  EXPECT_NE(err.find("integrator.substeps"), std::string::npos) << err;
  EXPECT_FALSE(Dopri5(1.0, 1e-12).IsValid(&err));
  EXPECT_NE(err.find("integrator.rtol"), std::string::npos) << err;
  EXPECT_FALSE(Dopri5(1e-6, 0.0).IsValid(&err));
  EXPECT_NE(err.find("integrator.atol"), std::string::npos) << err;
  IntegratorOptions o = Dopri5(1e-6, 1e-9);
  o.h_min = -1.0;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_NE(err.find("integrator.h_min"), std::string::npos) << err;
  EXPECT_EQ(FromString<IntegratorKind>("dopri5", "integrator"), IntegratorKind::kDopri5);
  EXPECT_EQ(ToString(IntegratorKind::kRk4), "rk4");
  EXPECT_THROW(FromString<IntegratorKind>("euler", "integrator"), InputError);
}

}  // namespace
}  // namespace smctune
