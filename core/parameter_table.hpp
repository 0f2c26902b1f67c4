#pragma once
// The parameter table (core/parameters.hpp says what derives from it), as a constant: the
// control law reads each gain by its row, GainIndex("k3"), so that a gain is its field, its
// table row and its formula (core/law_parts.hpp), and the lane kernels take every gain through
// one loop over the rows.

#include <array>
#include <cstddef>
#include <string_view>

#include "core/parameters.hpp"

namespace smctune {

namespace parameter_table_detail {
constexpr auto kNftsm = SurfaceKind::kNftsm;
constexpr auto kNtsm = SurfaceKind::kNtsm;
constexpr auto kExp = ReachingKind::kExponential;
constexpr auto kSp = ReachingKind::kSecondPower;
constexpr auto kLog = Scale::kLog;
constexpr auto kLin = Scale::kLinear;
constexpr UsedBy kObs = UsedBy::Observer();
constexpr UsedBy kRbfModel = UsedBy::Model(ModelKind::kRbf);
constexpr UsedBy kAtd = UsedBy::Filter(ReferenceFilter::kAtd);
constexpr UsedBy kNftsmOnly = UsedBy::Surface(kNftsm);
constexpr UsedBy kNtsmOnly = UsedBy::Surface(kNtsm);
constexpr UsedBy kExpOnly = UsedBy::Reaching(kExp);
constexpr UsedBy kSpOnly = UsedBy::Reaching(kSp);

// Bounds: around the paper's values (Table 2, Table 4, docs/spec.md section 15) by one to two
// decades, inside each domain; log scale for positive scale-free gains. Units: e1 in rad, e2 in
// rad/s, s in rad, R(s) and d in rad/s^2, u in N (plant.hpp).
// clang-format off
inline constexpr ParameterInfo kTable[] = {
    {"alpha1", "gains.alpha1", "rad^(1-gamma)", "weight of sig^gamma(e1) in the NFTSM surface",
     Part::kSurface, kNftsmOnly, Domain::Positive(), "", {0.005, 2.0, kLog, true},
     [](auto& c) -> auto& { return c.surface.alpha1; }},
    {"alpha2", "gains.alpha2", "rad^(1-q/p) s^(q/p)", "weight of sig^(q/p)(e2) in the NFTSM surface",
     Part::kSurface, kNftsmOnly, Domain::Positive(), "", {0.001, 0.5, kLog, true},
     [](auto& c) -> auto& { return c.surface.alpha2; }},
    {"gamma", "gains.gamma", "1", "exponent of e1 in the NFTSM surface (tuned as q_over_p + delta)",
     Part::kSurface, kNftsmOnly, Domain::Real(), "q_over_p", {0.01, 1.5, kLog, false},
     [](auto& c) -> auto& { return c.surface.gamma; }},
    {"q_over_p", "gains.q_over_p", "1", "exponent q/p of e2 in both surfaces",
     Part::kSurface, UsedBy::Any(), Domain::Open(1.0, 2.0), "", {1.02, 1.98, kLin, false},
     [](auto& c) -> auto& { return c.surface.q_over_p; }},
    {"beta", "gains.beta", "rad^(q/p-1) s^(-q/p)", "NTSM surface s = e1 + (1/beta) sig^(q/p)(e2)",
     Part::kSurface, kNtsmOnly, Domain::Positive(), "", {1.0, 100.0, kLog, true},
     [](auto& c) -> auto& { return c.surface.beta; }},
    {"w", "gains.w", "1/s^2", "linear gain of the exponential reaching law w s + rho sgn(s)",
     Part::kReachingLaw, kExpOnly, Domain::Positive(), "", {10.0, 1e4, kLog, true},
     [](auto& c) -> auto& { return c.reaching.w; }},
    {"rho", "gains.rho", "rad/s^2", "switching gain of the exponential reaching law",
     Part::kReachingLaw, kExpOnly, Domain::Positive(), "", {0.01, 20.0, kLog, true},
     [](auto& c) -> auto& { return c.reaching.rho; }},
    {"k3", "gains.k3", "rad^(1-c2)/s^2", "gain of sig^c2(s) in the second-power reaching law",
     Part::kReachingLaw, kSpOnly, Domain::Positive(), "", {1.0, 2000.0, kLog, true},
     [](auto& c) -> auto& { return c.reaching.k3; }},
    {"k4", "gains.k4", "rad^(1-c3)/s^2", "gain of sig^c3(s) in the second-power reaching law",
     Part::kReachingLaw, kSpOnly, Domain::Positive(), "", {1e-3, 20.0, kLog, true},
     [](auto& c) -> auto& { return c.reaching.k4; }},
    {"c2", "gains.c2", "1", "exponent of the near-surface term (finite-time reaching)",
     Part::kReachingLaw, kSpOnly, Domain::Open(0.0, 1.0), "", {0.05, 0.95, kLin, true},
     [](auto& c) -> auto& { return c.reaching.c2; }},
    {"c3", "gains.c3", "1", "exponent of the far-from-surface term (fast reaching)",
     Part::kReachingLaw, kSpOnly, Domain::Above(1.0), "", {1.05, 3.0, kLin, true},
     [](auto& c) -> auto& { return c.reaching.c3; }},
    {"k", "gains.k", "1", "feed-forward gain on the observer's estimate d_hat",
     Part::kController, kObs, Domain::Positive(), "", {0.01, 2.0, kLog, true},
     [](auto& c) -> auto& { return c.k; }},
    {"observer.R", "observer.R", "1/s", "bandwidth scale of the tanh disturbance observer",
     Part::kObserver, kObs, Domain::Positive(), "", {5.0, 500.0, kLog, true},
     [](auto& c) -> auto& { return c.observer.R; }},
    {"observer.a1", "observer.a1", "rad/s", "amplitude of the observer-error tanh term",
     Part::kObserver, kObs, Domain::Positive(), "", {0.1, 10.0, kLog, true},
     [](auto& c) -> auto& { return c.observer.a1; }},
    {"observer.a2", "observer.a2", "rad/s", "amplitude of the d_hat damping tanh term",
     Part::kObserver, kObs, Domain::Positive(), "", {0.1, 10.0, kLog, true},
     [](auto& c) -> auto& { return c.observer.a2; }},
    {"observer.b1", "observer.b1", "s/rad", "slope of the observer-error tanh term",
     Part::kObserver, kObs, Domain::Positive(), "", {0.1, 10.0, kLog, true},
     [](auto& c) -> auto& { return c.observer.b1; }},
    {"observer.b2", "observer.b2", "s/rad", "slope of the d_hat damping tanh term",
     Part::kObserver, kObs, Domain::Positive(), "", {0.1, 10.0, kLog, true},
     [](auto& c) -> auto& { return c.observer.b2; }},
    {"w0", "rbf.w0", "rad/s^2", "initial value of every entry of the RBF weights W (f_hat)",
     Part::kRbf, kRbfModel, Domain::Real(), "", {-10.0, 10.0, kLin, false},
     [](auto& c) -> auto& { return c.rbf.w0; }},
    {"v0", "rbf.v0", "rad/(s^2 N)", "initial value of every entry of the RBF weights V (b_hat)",
     Part::kRbf, kRbfModel, Domain::Real(), "", {0.01, 10.0, kLog, false},
     [](auto& c) -> auto& { return c.rbf.v0; }},
    {"r1", "rbf.r1", "1/s^4", "adaptation gain of W (W' = r1 G s h)",
     Part::kRbf, kRbfModel, Domain::NonNegative(), "", {0.0, 100.0, kLin, false},
     [](auto& c) -> auto& { return c.rbf.r1; }},
    {"r2", "rbf.r2", "1/(s^4 N^2)", "adaptation gain of V (V' = r2 G s h u)",
     Part::kRbf, kRbfModel, Domain::NonNegative(), "", {0.0, 20.0, kLin, false},
     [](auto& c) -> auto& { return c.rbf.r2; }},
    {"b_floor", "rbf.b_floor", "rad/(s^2 N)", "lower bound applied to b_hat",
     Part::kRbf, kRbfModel, Domain::Positive(), "", {0.01, 1.0, kLog, false},
     [](auto& c) -> auto& { return c.rbf.b_floor; }},
    {"differentiator.R", "differentiator.R", "1/s", "time scale of the tracking differentiator",
     Part::kDifferentiator, kAtd, Domain::Positive(), "", {5.0, 200.0, kLog, false},
     [](auto& c) -> auto& { return c.differentiator.R; }},
    {"differentiator.a0", "differentiator.a0", "rad s", "amplitude of the sigmoid on z0 - I",
     Part::kDifferentiator, kAtd, Domain::Positive(), "", {0.1, 100.0, kLog, false},
     [](auto& c) -> auto& { return c.differentiator.a0; }},
    {"differentiator.a1", "differentiator.a1", "rad s", "amplitude of the sigmoid on z1/R",
     Part::kDifferentiator, kAtd, Domain::Positive(), "", {0.1, 100.0, kLog, false},
     [](auto& c) -> auto& { return c.differentiator.a1; }},
    {"differentiator.a2", "differentiator.a2", "rad s", "amplitude of the sigmoid on z2/R^2",
     Part::kDifferentiator, kAtd, Domain::Positive(), "", {0.1, 100.0, kLog, false},
     [](auto& c) -> auto& { return c.differentiator.a2; }},
    {"differentiator.a3", "differentiator.a3", "rad s", "amplitude of the sigmoid on z3/R^3",
     Part::kDifferentiator, kAtd, Domain::Positive(), "", {0.1, 100.0, kLog, false},
     [](auto& c) -> auto& { return c.differentiator.a3; }},
    {"differentiator.b", "differentiator.b", "1/(rad s)", "slope of every sigmoid",
     Part::kDifferentiator, kAtd, Domain::Positive(), "", {1.0, 100.0, kLog, false},
     [](auto& c) -> auto& { return c.differentiator.b; }},
};
// clang-format on
}  // namespace parameter_table_detail

/// The table, in JSON order (gains, observer, rbf, differentiator).
inline constexpr const auto& kParameterTable = parameter_table_detail::kTable;
/// Rows of the table.
inline constexpr std::size_t kNumGains = std::size(kParameterTable);

/// The row of the entry with this name ("k3", "observer.R"); a name not in the table does not
/// compile.
consteval std::size_t GainIndex(std::string_view name) {
  for (std::size_t i = 0; i < kNumGains; ++i)
    if (kParameterTable[i].name == name) return i;
  throw "GainIndex: no parameter of this name";  // not a constant expression: a compile error
}

/// Every gain of c, by its row: what the control law reads (core/law_parts.hpp).
using GainArray = std::array<double, kNumGains>;
GainArray GainsOf(const ControllerConfig& c);

}  // namespace smctune
