// Unit tests of core/surface.hpp, core/reaching_law.hpp and core/controller.hpp against the
// formulas of docs/spec.md sections 3-5.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/controller.hpp"
#include "core/math.hpp"
#include "core/plant.hpp"
#include "core/reaching_law.hpp"
#include "core/reference.hpp"
#include "core/surface.hpp"

namespace smctune {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

SurfaceParams Ntsm() {
  SurfaceParams p;
  p.kind = SurfaceKind::kNtsm;
  return p;  // q/p = 21/19, beta = 10
}
SurfaceParams Nftsm() { return SurfaceParams{}; }  // alpha1 0.1, alpha2 0.02, gamma 27/19

// Formulas of docs/spec.md section 3 and surface.hpp written with std::pow, independent of the
// code's shared-logarithm evaluation.
SurfaceEval Expected(const SurfaceParams& p, double e1, double e2) {
  const double qp = p.q_over_p;
  const double sg2 = (e2 > 0) - (e2 < 0), sg1 = (e1 > 0) - (e1 < 0);
  SurfaceEval o;
  if (p.kind == SurfaceKind::kNtsm) {
    o.s = e1 + (1.0 / p.beta) * sg2 * std::pow(std::abs(e2), qp);
    o.g = qp / p.beta * std::pow(std::abs(e2), qp - 1.0);
    o.n = p.beta / qp * sg2 * std::pow(std::abs(e2), 2.0 - qp);
  } else {
    o.s = e1 + p.alpha1 * sg1 * std::pow(std::abs(e1), p.gamma) +
          p.alpha2 * sg2 * std::pow(std::abs(e2), qp);
    o.g = p.alpha2 * qp * std::pow(std::abs(e2), qp - 1.0);
    o.n = 1.0 / p.alpha2 / qp * sg2 * std::pow(std::abs(e2), 2.0 - qp) *
          (1.0 + p.alpha1 * p.gamma * std::pow(std::abs(e1), p.gamma - 1.0));
  }
  return o;
}

// exp(a log x) vs pow(x, a): the rounding of a*log(x) is amplified by |a log x| (< 20 here), plus a
// few roundings in the products: 64 ulp relative is a safe envelope.
constexpr double kPowRel = 64 * kEps;

TEST(CoreSurface, ValuesMatchFormulasAtKnownPoints) {
  const std::vector<std::pair<double, double>> pts = {{0.02, -0.3}, {-0.05, 0.7}, {1e-4, 1e-6},
                                                      {-0.3, -2.0}, {0.0, 0.4},   {0.1, 0.0}};
  for (const SurfaceParams& p : {Ntsm(), Nftsm()}) {
    for (const auto& [e1, e2] : pts) {
      const SurfaceEval got = EvalSurface(p, e1, e2, true);
      const SurfaceEval exp = Expected(p, e1, e2);
      const double scale_s = std::abs(e1) + std::abs(exp.s - e1);  // magnitude of the summands
      EXPECT_NEAR(got.s, exp.s, kPowRel * scale_s) << ToString(p.kind) << " " << e1 << "," << e2;
      EXPECT_NEAR(got.g, exp.g, kPowRel * std::abs(exp.g)) << e1 << "," << e2;
      EXPECT_NEAR(got.n, exp.n, kPowRel * std::abs(exp.n)) << e1 << "," << e2;
      EXPECT_GE(got.g, 0.0);
      // Without N, s and G are the same computation.
      const SurfaceEval no_n = EvalSurface(p, e1, e2, false);
      EXPECT_EQ(no_n.s, got.s);
      EXPECT_EQ(no_n.g, got.g);
      EXPECT_EQ(no_n.n, 0.0);
    }
  }
}

TEST(CoreSurface, HandWorkedNtsmValue) {
  // e2 = 1: |e2|^a = 1 for every a, so s = e1 + 1/beta, G = (q/p)/beta, N = beta p/q exactly
  // up to the division roundings (2 ulp).
  const SurfaceEval se = EvalSurface(Ntsm(), 0.25, 1.0, true);
  EXPECT_NEAR(se.s, 0.25 + 0.1, 2 * kEps);
  EXPECT_NEAR(se.g, (21.0 / 19.0) / 10.0, 2 * kEps);
  EXPECT_NEAR(se.n, 10.0 * 19.0 / 21.0, 2 * kEps * 10);
  // NFTSM at e1 = -1, e2 = -1: s = -1 - alpha1 - alpha2, N = -(1 + alpha1 gamma)/(alpha2 q/p).
  const SurfaceEval sf = EvalSurface(Nftsm(), -1.0, -1.0, true);
  EXPECT_NEAR(sf.s, -1.0 - 0.1 - 0.02, 4 * kEps);
  EXPECT_NEAR(sf.g, 0.02 * 21.0 / 19.0, 2 * kEps);
  EXPECT_NEAR(sf.n, -(1.0 + 0.1 * 27.0 / 19.0) / (0.02 * 21.0 / 19.0), 4 * kEps * 60);
}

TEST(CoreSurface, NotSingularAtZeroVelocityError) {
  for (const SurfaceParams& p : {Ntsm(), Nftsm()}) {
    const SurfaceEval se = EvalSurface(p, 0.03, 0.0, true);
    EXPECT_EQ(se.g, 0.0);
    EXPECT_EQ(se.n, 0.0);
    EXPECT_TRUE(std::isfinite(se.s));
    const SurfaceEval z = EvalSurface(p, 0.0, 0.0, true);
    EXPECT_EQ(z.s, 0.0);
  }
  // NFTSM s at e2 = 0 is e1 + alpha1 sig^gamma(e1): pow vs exp/log, kPowRel.
  const double e1 = -0.03;
  EXPECT_NEAR(EvalSurface(Nftsm(), e1, 0.0, false).s, e1 - 0.1 * std::pow(0.03, 27.0 / 19.0),
              kPowRel * 0.03);
}

// Along e1(t) = 0.1 sin t, e2 = e1' = 0.1 cos t, e2' = -0.1 sin t, ds/dt must equal G (e2' + N).
TEST(CoreSurface, DerivativeAlongTrajectoryIsGTimesE2dotPlusN) {
  auto e1 = [](double t) { return 0.1 * std::sin(t); };
  auto e2 = [](double t) { return 0.1 * std::cos(t); };
  auto e2dot = [](double t) { return -0.1 * std::sin(t); };
  const double h = 1e-5;
  for (const SurfaceParams& p : {Ntsm(), Nftsm()}) {
    // Points with |e2| >= 0.04, away from the e2 = 0 kink of |e2|^{q/p} (t = pi/2, 3 pi/2).
    for (double t : {0.3, 1.0, 2.0, 2.9, 3.6, 5.5, 6.0}) {
      const SurfaceEval se = EvalSurface(p, e1(t), e2(t), true);
      const double analytic = se.g * (e2dot(t) + se.n);
      const double fd = (EvalSurface(p, e1(t + h), e2(t + h), false).s -
                         EvalSurface(p, e1(t - h), e2(t - h), false).s) /
                        (2 * h);
      // FD truncation h^2/6 |s'''|: with |e2| >= 0.04 the |e2|^{q/p-3} factor is <= 0.04^-1.9 and
      // |s'''| < 1, so < 2e-11; rounding eps |s| / h ~ 1e-12. 1e-9 leaves a wide margin while a
      // wrong G or N (e.g. a dropped factor 1 + alpha1 gamma |e1|^{gamma-1}) is off by > 1e-3.
      EXPECT_NEAR(fd, analytic, 1e-9) << ToString(p.kind) << " t = " << t;
    }
  }
}

TEST(CoreSurface, IsValidNamesTheBrokenField) {
  std::string err;
  EXPECT_TRUE(Ntsm().IsValid(&err));
  EXPECT_TRUE(Nftsm().IsValid(&err));
  auto check = [&](SurfaceParams p, const std::string& field) {
    err.clear();
    EXPECT_FALSE(p.IsValid(&err)) << field;
    EXPECT_NE(err.find(field), std::string::npos) << err;
  };
  SurfaceParams p = Nftsm();
  p.q_over_p = 2.0;
  check(p, "gains.q_over_p");
  p = Nftsm();
  p.q_over_p = 1.0;
  check(p, "gains.q_over_p");
  p = Nftsm();
  p.gamma = 1.05;  // gamma must exceed q/p = 1.105
  check(p, "gains.gamma");
  p = Nftsm();
  p.alpha1 = 0.0;
  check(p, "gains.alpha1");
  p = Nftsm();
  p.alpha2 = -1.0;
  check(p, "gains.alpha2");
  p = Ntsm();
  p.beta = 0.0;
  check(p, "gains.beta");
  p = Ntsm();
  p.gamma = 0.5;  // NTSM does not use gamma: still valid
  EXPECT_TRUE(p.IsValid(&err)) << err;
}

// ---- Reaching laws -----------------------------------------------------------------------------

TEST(CoreReachingLaw, ExponentialAtKnownPoints) {
  ReachingLawParams p;
  p.kind = ReachingKind::kExponential;                      // w = 1000, rho = 1
  EXPECT_NEAR(ReachingTerm(p, 0.01), 11.0, 2 * kEps * 11);  // 1000*0.01 + 1, one rounding each
  EXPECT_NEAR(ReachingTerm(p, -0.01), -11.0, 2 * kEps * 11);
  EXPECT_EQ(ReachingTerm(p, 0.0), 0.0);
  EXPECT_EQ(ReachingTerm(p, 1e-300), 1.0);  // w s underflows against rho: sgn dominates
}

TEST(CoreReachingLaw, SecondPowerAtKnownPoints) {
  ReachingLawParams p;  // k3 = 100, k4 = 1, c2 = 0.5, c3 = 1.5
  // s = 0.04: 100 * 0.2 + 0.008 = 20.008 (exp(c log s) vs the exact powers: kPowRel).
  EXPECT_NEAR(ReachingTerm(p, 0.04), 20.008, kPowRel * 20.008);
  EXPECT_NEAR(ReachingTerm(p, -0.04), -20.008, kPowRel * 20.008);
  EXPECT_NEAR(ReachingTerm(p, 4.0), 100 * 2.0 + 8.0, kPowRel * 208);
  EXPECT_EQ(ReachingTerm(p, 0.0), 0.0);
  // Odd and increasing on a sweep.
  double prev = -std::numeric_limits<double>::infinity();
  for (double s = -2.0; s <= 2.0; s += 0.01) {
    const double r = ReachingTerm(p, s);
    EXPECT_GT(r, prev) << s;
    EXPECT_EQ(ReachingTerm(p, -s), -r);
    prev = r;
  }
}

TEST(CoreReachingLaw, IsValidNamesTheBrokenField) {
  std::string err;
  ReachingLawParams p;
  p.c2 = 1.0;
  EXPECT_FALSE(p.IsValid(&err));
  EXPECT_NE(err.find("gains.c2"), std::string::npos) << err;
  p = ReachingLawParams{};
  p.c3 = 1.0;
  EXPECT_FALSE(p.IsValid(&err));
  EXPECT_NE(err.find("gains.c3"), std::string::npos) << err;
  p = ReachingLawParams{};
  p.k3 = -1.0;
  EXPECT_FALSE(p.IsValid(&err));
  EXPECT_NE(err.find("gains.k3"), std::string::npos) << err;
  p = ReachingLawParams{};
  p.kind = ReachingKind::kExponential;
  p.rho = 0.0;
  EXPECT_FALSE(p.IsValid(&err));
  EXPECT_NE(err.find("gains.rho"), std::string::npos) << err;
}

// ---- Control law -------------------------------------------------------------------------------

TEST(CoreControlLaw, ExactModelGivesReachingLawAtTheInstant) {
  const InvertedPendulum plant(InvertedPendulum::Params{});
  const ReferenceSpec ref{ReferenceKind::kPaperEq58, 0.0};
  int checked = 0;
  for (PaperController pc :
       {PaperController::kNtsm, PaperController::kNftsm, PaperController::kSpnftsm}) {
    const ControllerConfig c = PaperPreset(pc);
    for (double t : {0.1, 0.3, 2.7, 6.4})
      for (const auto& [x1, x2] :
           std::vector<std::pair<double, double>>{{0.05, -0.2}, {-0.3, 1.1}, {0.6, 0.01}}) {
        const RefSample r = ref.Eval(t);
        const PlantTerms pt = plant.Eval(x1, x2, 0.0);
        ControlInputs in;
        in.e1 = x1 - r.r;
        in.e2 = x2 - r.r_dot;
        in.xd_ddot = r.r_ddot;
        in.f_hat = pt.f;
        in.b_hat = pt.b;
        const ControlOutput out = ControlLaw(c, in);
        const SurfaceEval se = EvalSurface(c.surface, in.e1, in.e2, true);
        EXPECT_EQ(out.s, se.s);
        EXPECT_EQ(out.g, se.g);
        // One step of the plant with no disturbance: e2' = f + b u - xd''.
        const double e2dot = pt.f + pt.b * out.u - r.r_ddot;
        const double sdot = se.g * (e2dot + se.n);
        const double target = -se.g * ReachingTerm(c.reaching, se.s);
        // u = -(f + N + R - xd'')/b, then b u re-adds: the residual is rounding of the largest
        // bracket term, a few ulp of (|f| + |N| + |R| + |xd''|), times G.
        const double scale = std::abs(pt.f) + std::abs(se.n) +
                             std::abs(ReachingTerm(c.reaching, se.s)) + std::abs(r.r_ddot);
        EXPECT_NEAR(sdot, target, 8 * kEps * scale * se.g) << ToString(pc) << " t=" << t;
        ++checked;
      }
  }
  EXPECT_EQ(checked, 36);
}

TEST(CoreControlLaw, ObserverAddsKdHatFeedForward) {
  ControllerConfig c = PaperPreset(PaperController::kRbfdospnftsm);
  ControlInputs in;
  in.e1 = 0.01, in.e2 = -0.05, in.xd_ddot = 0.3, in.f_hat = 0.7, in.b_hat = 1.3, in.d_hat = 2.0;
  const double with = ControlLaw(c, in).u;
  c.use_observer = false;
  const double without = ControlLaw(c, in).u;
  // u differs by -k d_hat / b_hat; the bracket's rounding is a few ulp of its terms (~40 here).
  EXPECT_NEAR(with - without, -0.291 * 2.0 / 1.3, 8 * kEps * 40);
  // u = -b_hat^{-1}[...]: doubling b_hat halves u (exactly, up to one rounding).
  ControlInputs in2 = in;
  in2.b_hat = 2.6;
  EXPECT_NEAR(ControlLaw(c, in2).u, 0.5 * without, 2 * kEps * std::abs(without));
}

TEST(CoreControlLaw, PaperPresetsCarryTable2Gains) {
  const ControllerConfig ntsm = PaperPreset(PaperController::kNtsm);
  EXPECT_EQ(ntsm.surface.kind, SurfaceKind::kNtsm);
  EXPECT_EQ(ntsm.reaching.kind, ReachingKind::kExponential);
  EXPECT_EQ(ntsm.surface.beta, 10.0);
  EXPECT_EQ(ntsm.reaching.w, 1000.0);
  EXPECT_EQ(ntsm.reaching.rho, 1.0);
  const ControllerConfig nf = PaperPreset(PaperController::kNftsm);
  EXPECT_EQ(nf.surface.kind, SurfaceKind::kNftsm);
  EXPECT_EQ(nf.reaching.kind, ReachingKind::kExponential);
  EXPECT_EQ(nf.surface.alpha1, 0.1);
  EXPECT_EQ(nf.surface.alpha2, 0.02);
  EXPECT_EQ(nf.surface.gamma, 27.0 / 19.0);
  EXPECT_EQ(nf.surface.q_over_p, 21.0 / 19.0);
  const ControllerConfig sp = PaperPreset(PaperController::kSpnftsm);
  EXPECT_EQ(sp.reaching.kind, ReachingKind::kSecondPower);
  EXPECT_EQ(sp.model, ModelKind::kExact);
  EXPECT_EQ(sp.reaching.k3, 100.0);
  EXPECT_EQ(sp.reaching.k4, 1.0);
  const ControllerConfig rb = PaperPreset(PaperController::kRbfspnftsm);
  EXPECT_EQ(rb.model, ModelKind::kRbf);
  EXPECT_FALSE(rb.use_observer);
  const ControllerConfig rbdo = PaperPreset(PaperController::kRbfdospnftsm);
  EXPECT_EQ(rbdo.model, ModelKind::kRbf);
  EXPECT_TRUE(rbdo.use_observer);
  EXPECT_EQ(rbdo.reaching.k4, 0.1);
  EXPECT_EQ(rbdo.k, 0.291);
  for (PaperController pc : AllPaperControllers()) {
    std::string err;
    EXPECT_TRUE(PaperPreset(pc).IsValid(&err)) << err;
    EXPECT_EQ(PaperControllerFromString(ToString(pc)), pc);
  }
  EXPECT_EQ(PaperControllerFromString("rbfdospnftsm"), PaperController::kRbfdospnftsm);
  EXPECT_THROW(PaperControllerFromString("SMC"), InputError);
}

}  // namespace
}  // namespace smctune
