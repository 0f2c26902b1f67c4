// The robustness check (tuner/robustness.hpp): its mismatch ensemble, its verdict on a set known
// to be fragile, and the verdicts the committed gain sets carry.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/controller.hpp"
#include "objectives/cost.hpp"
#include "results/compare_report.hpp"
#include "results/ensemble.hpp"
#include "results/json_io.hpp"
#include "results/run_io.hpp"
#include "tuner/robustness.hpp"

#ifndef SMCTUNE_SOURCE_DIR
#error "SMCTUNE_SOURCE_DIR must name the source tree"
#endif

namespace smctune {
namespace {

namespace fs = std::filesystem;

TEST(RobustnessCheck, MismatchEnsembleKeepsTheDesignModelNominal) {
  const Scenario base = BuiltinScenario("paper-4.1");
  const Ensemble e = EnsembleFromJson(MismatchEnsembleJson(base));
  const auto& nominal = std::get<InvertedPendulum::Params>(base.plant);
  for (std::uint64_t i = 0; i < 16; ++i) {
    const Scenario s = DrawSample(e, i).scenario;
    const auto& p = std::get<InvertedPendulum::Params>(s.plant);
    const auto& d = std::get<InvertedPendulum::Params>(*s.design_model);
    EXPECT_EQ(d.l, nominal.l);
    EXPECT_EQ(d.mc, nominal.mc);
    // Uniform within +-20% of the nominal value.
    EXPECT_LE(std::abs(p.l / nominal.l - 1.0), 0.2 + 1e-15);
    EXPECT_LE(std::abs(p.mc / nominal.mc - 1.0), 0.2 + 1e-15);
  }
}

TEST(RobustnessCheck, ThePaperGainsAreNotFragileAgainstThemselves) {
  const ControllerConfig paper = PaperPreset(PaperController::kRbfdospnftsm);
  const RobustnessReport r =
      CheckRobustness(paper, paper, BuiltinScenario("paper-4.1"), SimOptions{});
  EXPECT_FALSE(r.fragile) << r.reason;
  EXPECT_EQ(r.tuned_p90_iae, r.paper_p90_iae);
  EXPECT_EQ(r.samples, 16);
}

// The check judges against the user's relative limits: the smallest on each metric, any
// aggregate; a set over the paper's p90 effort but within the allowed factor is not fragile.
TEST(RobustnessCheck, LimitsComeFromTheTunesRelativeConstraints) {
  const RobustnessOptions o = RobustnessLimitsFrom(
      {ParseConstraint("effort@quantile:0.9<=1.3x"), ParseConstraint("effort<=1.2x"),
       ParseConstraint("iae<=2x"), ParseConstraint("u_max<=50"), ParseConstraint("tv_u<=1x"),
       ParseConstraint("effort>=0.5x")});
  EXPECT_EQ(o.effort_limit, 1.2);
  EXPECT_EQ(o.iae_limit, 2.0);
  EXPECT_EQ(RobustnessLimitsFrom({ParseConstraint("effort<=40")}).effort_limit, 1.0);

  const ControllerConfig paper = PaperPreset(PaperController::kSpnftsm);
  ControllerConfig harder = paper;
  harder.reaching.k3 *= 3.0;  // more input on every mismatched plant
  const Scenario base = BuiltinScenario("paper-4.1");
  const RobustnessReport strict = CheckRobustness(harder, paper, base, SimOptions{});
  ASSERT_GT(strict.tuned_p90_effort, strict.paper_p90_effort);
  EXPECT_NE(strict.reason.find("p90 effort"), std::string::npos) << strict.reason;
  RobustnessOptions allowed;
  allowed.effort_limit = 1.01 * strict.tuned_p90_effort / strict.paper_p90_effort;
  allowed.iae_limit = 1e6;
  const RobustnessReport lenient = CheckRobustness(harder, paper, base, SimOptions{}, allowed);
  EXPECT_EQ(lenient.reason.find("p90 effort"), std::string::npos) << lenient.reason;
  EXPECT_EQ(lenient.tuned_p90_effort, strict.tuned_p90_effort);  // same runs, another rule
  allowed.effort_limit = 0.99 * strict.tuned_p90_effort / strict.paper_p90_effort;
  EXPECT_NE(CheckRobustness(harder, paper, base, SimOptions{}, allowed).reason.find("(limit "),
            std::string::npos);
}

// Every committed tuned set says whether it is fragile, and a fragile one says why it is kept.
TEST(RobustnessCheck, CommittedGainSetsCarryTheirVerdict) {
  for (const auto& f : fs::directory_iterator(fs::path(SMCTUNE_SOURCE_DIR) / "results/gains")) {
    const Json j = ReadJsonFile(f.path().string());
    if (!j.contains("tuning")) continue;
    SCOPED_TRACE(f.path().filename().string());
    const ControllerConfig c = LoadGainSetFile(f.path().string());
    ControllerConfig paper = PaperSetFor(c);
    paper.reference_filter = c.reference_filter;
    // The base the tune checked on (cli/cli_tune.cpp): an ensemble's base for a robust tune,
    // else the first tuned scenario (paper-4.1 for every committed nominal set).
    const Json& t = j["tuning"];
    const Scenario base = t.contains("ensemble")
                              ? ScenarioFromJson(EnsembleFromJson(t["ensemble"]["contents"]).base)
                              : BuiltinScenario("paper-4.1");
    RobustnessOptions o;
    for (const Json& text : t.value("constraints", Json::array()))
      o = RobustnessLimitsFrom({ParseConstraint(text.get<std::string>())}, o);
    const RobustnessReport r = CheckRobustness(c, paper, base, {}, o);
    std::printf("%s: fragile=%d p90 iae %.17g/%.17g effort %.17g/%.17g %s\n",
                f.path().filename().c_str(), r.fragile, r.tuned_p90_iae, r.paper_p90_iae,
                r.tuned_p90_effort, r.paper_p90_effort, r.reason.c_str());
    EXPECT_TRUE(j["tuning"].contains("fragile"));
    if (!j["tuning"].contains("fragile")) continue;
    EXPECT_EQ(j["tuning"]["fragile"].get<bool>(), r.fragile) << r.reason;
    if (r.fragile) {
      EXPECT_FALSE(j["tuning"].value("kept_because", std::string()).empty());
    }
  }
}

}  // namespace
}  // namespace smctune
