// Unit tests of core/observer.hpp (tanh disturbance observer) and core/differentiator.hpp
// (augmented tracking differentiator): steady state, linearised poles and frequency response.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "core/differentiator.hpp"
#include "core/integrator.hpp"
#include "core/observer.hpp"
#include "core/plant.hpp"

namespace smctune {
namespace {

constexpr double kPi = std::numbers::pi;
using cd = std::complex<double>;

// Closed loop [x1, x2, x2_hat, d_hat]: pendulum with a known feedback-linearising input
// u = (-f - 100 x1 - 20 x2) / b, disturbance d(t), and the observer on the true model.
template <class D>
struct ObserverLoop {
  const InvertedPendulum& plant;
  const ObserverParams& p;
  D d;
  void operator()(double t, const double* y, double* dy) const {
    const PlantTerms pt = plant.Eval(y[0], y[1], 0.0);
    const double u = (-pt.f - 100.0 * y[0] - 20.0 * y[1]) / pt.b;
    dy[0] = y[1];
    dy[1] = pt.f + pt.b * u + d(t);
    dy[2] = pt.f + pt.b * u + y[3];
    dy[3] = ObserverDhatDot(p, y[2] - y[1], y[3]);
  }
};

TEST(CoreObserver, ConstantDisturbanceIsEstimatedExactlyInSteadyState) {
  const InvertedPendulum plant(InvertedPendulum::Params{});
  const ObserverParams p;  // R = 50, a1 = a2 = b1 = b2 = 1: omega = 50, zeta = 0.5
  const double d0 = 2.0;
  auto dist = [d0](double) { return d0; };
  ObserverLoop<decltype(dist)> loop{plant, p, dist};
  double y[4] = {0.05, 0.0, 0.0, 0.0};  // x2_hat(0) = x2(0), d_hat(0) = 0
  const double h = 1e-4;
  Integrator in(IntegratorOptions{}, 4);
  // Envelope of |d_hat - d0| over windows two damped periods apart (P = 2 pi / omega_d).
  const double sigma = 25.0, omega_d = 25.0 * std::sqrt(3.0), P = 2 * kPi / omega_d;
  double win_a = 0.0, win_b = 0.0;
  const double a0 = 0.1, b0 = a0 + 2 * P;
  for (long k = 0; k < 12000; ++k) {
    const double t = k * h;
    in.Advance(loop, t, t + h, y);
    const double tn = t + h, err = std::abs(y[3] - d0);
    if (tn >= a0 && tn < a0 + P) win_a = std::max(win_a, err);
    if (tn >= b0 && tn < b0 + P) win_b = std::max(win_b, err);
  }
  // Linearised error decays like d0 e^{-zeta omega t}/sqrt(1 - zeta^2): at t = 1.2 s that is
  // 2.3 e^{-30} ~ 2e-13; 1e-9 leaves room for the weakly nonlinear start (tanh of |e| <= 0.04).
  EXPECT_NEAR(y[3], d0, 1e-9);
  // Equilibrium of the nonlinear observer: a1 tanh(b1 e) = -a2 tanh(b2 d0 / R), so
  // e = x2_hat - x2 = -atanh(tanh(0.04)) = -0.04 (same decay argument; e ~ d_hat / omega).
  EXPECT_NEAR(y[2] - y[1], -std::atanh(p.a2 / p.a1 * std::tanh(p.b2 * d0 / p.R)) / p.b1, 1e-9);
  // Decay rate zeta omega = 25 1/s: envelope ratio over 2 periods is e^{-2 sigma P} = e^{-7.26}.
  // Tolerance 2% on the log: tanh nonlinearity (|e| <= 0.04: 5e-4 relative) and sampling of
  // the window maximum with h (omega h = 5e-3: (omega h)^2/2 ~ 1e-5).
  EXPECT_NEAR(std::log(win_a / win_b), 2 * sigma * P, 0.02 * 2 * sigma * P);
}

TEST(CoreObserver, LinearPolesAreRootsOfCharacteristicPolynomial) {
  const ObserverParams p;
  const std::vector<cd> poles = p.LinearPoles();
  ASSERT_EQ(poles.size(), 2u);
  // s^2 + 50 s + 2500 = 0: s = -25 +- 25 sqrt(3) j. One sqrt and two divisions: ~1e-14 abs.
  const cd r1(-25.0, 25.0 * std::sqrt(3.0)), r2 = std::conj(r1);
  const bool order = std::abs(poles[0] - r1) < std::abs(poles[0] - r2);
  EXPECT_NEAR(std::abs(poles[0] - (order ? r1 : r2)), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(poles[1] - (order ? r2 : r1)), 0.0, 1e-12);
  for (const cd& s : poles) {
    EXPECT_NEAR(std::abs(s * s + 50.0 * s + 2500.0), 0.0, 1e-10);  // terms ~2500: 1e-13 relative
    EXPECT_NEAR(std::abs(s), 50.0, 1e-12);                         // omega = R sqrt(a1 b1)
    EXPECT_NEAR(-s.real() / std::abs(s), 0.5, 1e-14);              // zeta = a2 b2 / (2 sqrt(a1 b1))
  }
  // Overdamped case: zeta = 2 -> two real poles, R (-2 +- sqrt 3).
  ObserverParams q;
  q.a2 = 4.0;
  const std::vector<cd> pr = q.LinearPoles();
  std::vector<double> re = {pr[0].real(), pr[1].real()};
  std::sort(re.begin(), re.end());
  EXPECT_NEAR(re[0], 50.0 * (-2.0 - std::sqrt(3.0)), 1e-11);
  EXPECT_NEAR(re[1], 50.0 * (-2.0 + std::sqrt(3.0)), 1e-11);  // cancellation: ~1e-13 rel of 200
  EXPECT_EQ(pr[0].imag(), 0.0);
}

// Gain and phase of d_hat against a small sinusoidal d at frequency w, measured by projection
// over whole periods after the transient (start at 1 s: e^{-25} ~ 1e-11 of the initial error).
cd MeasuredResponse(const ObserverParams& p, double w, double amp) {
  const InvertedPendulum plant(InvertedPendulum::Params{});
  auto dist = [w, amp](double t) { return amp * std::sin(w * t); };
  ObserverLoop<decltype(dist)> loop{plant, p, dist};
  double y[4] = {0.0, 0.0, 0.0, 0.0};
  const double P = 2 * kPi / w;
  const int per = 1000;  // samples per period: the rectangle rule is exact for harmonics < 1000
  const double h = P / per;
  const long start = static_cast<long>(std::ceil(1.0 / P)) * per;
  const long n_meas = 8L * per;
  Integrator in(IntegratorOptions{}, 4);
  double cs = 0.0, sn = 0.0;
  for (long k = 0; k < start + n_meas; ++k) {
    if (k >= start) {
      const double t = k * h;
      sn += y[3] * std::sin(w * t);
      cs += y[3] * std::cos(w * t);
    }
    in.Advance(loop, k * h, (k + 1) * h, y);
  }
  // d_hat ~ amp |H| sin(w t + phi) = amp |H| (cos phi sin + sin phi cos).
  return cd(2.0 * sn / n_meas, 2.0 * cs / n_meas) / amp;
}

TEST(CoreObserver, LinearisedBandwidthGainAtNaturalFrequency) {
  const ObserverParams p;
  const double wn = p.R * std::sqrt(p.a1 * p.b1), zeta = p.a2 * p.b2 / (2 * std::sqrt(p.a1 * p.b1));
  // Amplitude 0.01: observer error |e| ~ amp/wn ~ 3e-4 and d_hat/R ~ 2e-4, so tanh is linear to
  // (3e-4)^2/3 ~ 3e-8; RK4 with w h = 2 pi/1000 has phase error ~(wh)^4/120 per step ~ 1e-11.
  // Tolerance 1e-5: far inside "a few %", far above these error sources.
  const cd H = MeasuredResponse(p, wn, 0.01);
  EXPECT_NEAR(std::abs(H), 1.0 / (2.0 * zeta), 1e-5);
  EXPECT_NEAR(std::arg(H), -kPi / 2, 1e-5);  // H(j wn) = 1/(2 zeta j): phase -90 degrees
  // Roll-off: at 2 wn, |H| = 1 / |1 - 4 + 2 j zeta * 2| = 1/sqrt(13) for zeta = 0.5.
  const cd H2 = MeasuredResponse(p, 2 * wn, 0.01);
  const cd lin = 1.0 / cd(1.0 - 4.0, 2.0 * zeta * 2.0);
  EXPECT_NEAR(std::abs(H2 - lin), 0.0, 1e-5);
}

TEST(CoreObserver, ValidationAndNames) {
  std::string err;
  EXPECT_TRUE(ObserverParams{}.IsValid(&err));
  ObserverParams p;
  p.b2 = 0.0;
  EXPECT_FALSE(p.IsValid(&err));
  EXPECT_NE(err.find("observer.b2"), std::string::npos) << err;
  p = ObserverParams{};
  p.R = -50.0;
  EXPECT_FALSE(p.IsValid(&err));
  EXPECT_NE(err.find("observer.R"), std::string::npos) << err;
  EXPECT_EQ(ObserverModelFromString(ToString(ObserverModel::kEstimated)),
            ObserverModel::kEstimated);
  EXPECT_THROW(ObserverModelFromString("nominal"), InputError);
  // "true", the name before design models, reads as the design model; it is written "design".
  EXPECT_EQ(ObserverModelFromString("true"), ObserverModel::kDesign);
  EXPECT_EQ(ToString(ObserverModel::kDesign), "design");
  // d_hat' at zero error and zero estimate is zero; sign opposes the observer error.
  EXPECT_EQ(ObserverDhatDot(ObserverParams{}, 0.0, 0.0), 0.0);
  EXPECT_LT(ObserverDhatDot(ObserverParams{}, 0.01, 0.0), 0.0);
  // Small-signal slope: -R^2 (a1 b1 e + a2 b2 d/R); tanh(x) = x to x^3/3 ~ 3e-13 relative here.
  EXPECT_NEAR(ObserverDhatDot(ObserverParams{}, 1e-6, 0.0), -2500.0 * 1e-6, 1e-15);
}

// ---- Differentiator -----------------------------------------------------------------------------

TEST(CoreDifferentiator, LinearPolesAreScaledRootsOfThePolynomial) {
  for (const DifferentiatorParams& p : {DifferentiatorParams{}, [] {
                                          DifferentiatorParams q;
                                          q.R = 40.0, q.a3 = 3.0, q.b = 6.0;
                                          return q;
                                        }()}) {
    const std::vector<cd> poles = p.LinearPoles();
    ASSERT_EQ(poles.size(), 4u);
    const double c3 = p.a3 * p.b / 4, c2 = p.a2 * p.b / 4, c1 = p.a1 * p.b / 4, c0 = p.a0 * p.b / 4;
    for (const cd& lam : poles) {
      const cd m = lam / p.R;
      const cd val = m * m * m * m + c3 * m * m * m + c2 * m * m + c1 * m + c0;
      // Eigenvalues of the companion matrix are backward stable: |p(m)| ~ eps times the sum of
      // the terms' magnitudes, times the conditioning; 1e-12 of that scale.
      const double scale = std::pow(std::abs(m), 4) + c3 * std::pow(std::abs(m), 3) +
                           c2 * std::norm(m) + c1 * std::abs(m) + c0;
      EXPECT_LT(std::abs(val), 1e-12 * scale) << lam;
      EXPECT_LT(lam.real(), 0.0) << "linearised ATD must be stable";
    }
    // Vieta: the roots m_i sum to -c3 and multiply to c0 (1e-12: rounding of the eigen-solver).
    cd sum = 0.0, prod = 1.0;
    for (const cd& lam : poles) sum += lam / p.R, prod *= lam / p.R;
    EXPECT_NEAR(sum.real(), -c3, 1e-12 * 10);
    EXPECT_NEAR(std::abs(sum.imag()), 0.0, 1e-12 * 10);
    EXPECT_NEAR(prod.real(), c0, 1e-12 * c0 * 10);
  }
}

TEST(CoreDifferentiator, DerivativeMatchesEquation59) {
  const DifferentiatorParams p;
  const double z[5] = {0.01, -0.2, 3.0, -40.0, 0.004};
  double dz[5];
  DifferentiatorDerivative(p, z, 0.7, dz);
  auto sigma = [&](double x, double a) { return a * (1.0 / (1.0 + std::exp(-p.b * x)) - 0.5); };
  const double R = p.R;
  const double expect3 =
      -std::pow(R, 4) * (sigma(z[0] - z[4], p.a0) + sigma(z[1] / R, p.a1) +
                         sigma(z[2] / (R * R), p.a2) + sigma(z[3] / (R * R * R), p.a3));
  EXPECT_EQ(dz[0], z[1]);
  EXPECT_EQ(dz[1], z[2]);
  EXPECT_EQ(dz[2], z[3]);
  EXPECT_EQ(dz[4], 0.7);
  // Logistic form vs the code's tanh form: each sigma differs by rounding, ~eps * a; the sum
  // is scaled by R^4 = 3.9e5: 1e-15 * 10 * 3.9e5 ~ 4e-9.
  EXPECT_NEAR(dz[3], expect3, 1e-15 * 10 * std::pow(R, 4));
}

TEST(CoreDifferentiator, TracksSlowSineWithinItsLinearLag) {
  const DifferentiatorParams p;  // Table 4
  const double A = 0.1, w = 1.0;
  // Linearised: z1/v = H(s) = c0 R^4 / P(s), P(s) = s^4 + c3 R s^3 + c2 R^2 s^2 + c1 R^3 s + c0
  // R^4, z2 = s H v, z3 = s^2 H v. At w = 1 << R, H(jw) - 1 ~ -(c1/c0) jw/R = -0.04 j.
  const double R = p.R, c3 = p.a3 * p.b / 4, c2 = p.a2 * p.b / 4, c1 = p.a1 * p.b / 4,
               c0 = p.a0 * p.b / 4;
  const cd jw(0.0, w);
  const cd H = c0 * std::pow(R, 4) /
               (std::pow(jw, 4) + c3 * R * std::pow(jw, 3) + c2 * R * R * jw * jw +
                c1 * R * R * R * jw + c0 * std::pow(R, 4));
  const double lag = A * std::abs(H - 1.0);  // |z_i - v^(i-1)| amplitude, linearised (w = 1)
  EXPECT_NEAR(lag, A * w / R, 1e-5);         // ~ (c1/c0) A w / R = 4e-3 to O((w/R)^2)

  auto f = [&](double t, const double* z, double* dz) {
    DifferentiatorDerivative(p, z, A * std::sin(w * t), dz);
  };
  double z[5] = {0, 0, 0, 0, 0};
  Integrator in(IntegratorOptions{}, 5);
  const double h = 1e-3;  // |lambda h| <= 118 * 1e-3 = 0.12, well inside RK4's 2.785
  double dev_lin[3] = {0, 0, 0}, dev_true[3] = {0, 0, 0};
  for (long k = 0; k < 10000; ++k) {
    in.Advance(f, k * h, (k + 1) * h, z);
    const double t = (k + 1) * h;
    if (t < 3.0) continue;  // slowest poles Re = -13.07: e^{-39} of the start-up transient left
    const cd e(std::cos(w * t), std::sin(w * t));  // v = A Im(e^{jwt})
    const double lin[3] = {A * std::imag(H * e), A * std::imag(jw * H * e),
                           A * std::imag(jw * jw * H * e)};
    const double truth[3] = {A * std::sin(w * t), A * w * std::cos(w * t),
                             -A * w * w * std::sin(w * t)};
    for (int i = 0; i < 3; ++i) {
      dev_lin[i] = std::max(dev_lin[i], std::abs(z[i + 1] - lin[i]));
      dev_true[i] = std::max(dev_true[i], std::abs(z[i + 1] - truth[i]));
    }
  }
  for (int i = 0; i < 3; ++i) {
    // Against the linearised response: sigma's arguments are at most b/2 * 4e-3 = 0.02
    // (|z0 - I| ~ lag/w, |z1/R| ~ A/R), so tanh deviates from linear by 0.02^2/3 = 1.3e-4 of
    // each term, i.e. <= 1.3e-4 * A w^i of the output; RK4 error ~(0.12)^4/120 * ... is smaller.
    EXPECT_LT(dev_lin[i], 2e-5) << "z" << i + 1;
    // Against the true v, v', v'': bounded by the filter's lag (plus the same 2e-5).
    EXPECT_LT(dev_true[i], lag * std::pow(w, i) + 2e-5) << "z" << i + 1;
    EXPECT_GT(dev_true[i], 0.9 * lag * std::pow(w, i)) << "the lag is real, not zero";
  }
}

TEST(CoreDifferentiator, Validation) {
  std::string err;
  EXPECT_TRUE(DifferentiatorParams{}.IsValid(&err));
  DifferentiatorParams p;
  p.a3 = 0.0;
  EXPECT_FALSE(p.IsValid(&err));
  EXPECT_NE(err.find("differentiator.a3"), std::string::npos) << err;
  p = DifferentiatorParams{};
  p.b = -1.0;
  EXPECT_FALSE(p.IsValid(&err));
  EXPECT_NE(err.find("differentiator.b"), std::string::npos) << err;
}

}  // namespace
}  // namespace smctune
