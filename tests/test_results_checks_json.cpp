// Tests of results/checks_json.hpp: the one JSON form of every check report, its field names,
// round trips of real reports, null for non-finite numbers, bad input named by path.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <string>

#include "core/integrator.hpp"
#include "core/math.hpp"
#include "input_error_util.hpp"
#include "objectives/checks.hpp"
#include "results/checks_json.hpp"
#include "results/run_io.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;

// x -> 100 x -> / 100 rounds twice: within 2 ulps of x.
constexpr double kPctRoundTrip = 4.0 * std::numeric_limits<double>::epsilon();

std::set<std::string> Keys(const Json& j) {
  std::set<std::string> k;
  for (auto it = j.begin(); it != j.end(); ++it) k.insert(it.key());
  return k;
}

using testing_util::MessageOf;

Scenario Short(const std::string& name) {
  Scenario s = BuiltinScenario(name);
  s.duration = 0.5;
  return s;
}

ControllerConfig AtdPaper() {
  ControllerConfig c = PaperPreset(PaperController::kRbfdospnftsm);
  c.reference_filter = ReferenceFilter::kAtd;
  return c;
}

TEST(ResultsChecksJson, StiffnessRoundTripsUnderItsFieldNames) {
  const StiffnessReport r = CheckStiffness(AtdPaper(), 1e-3, IntegratorOptions{}, 0.5);
  const Json j = ToJson(r);
  EXPECT_EQ(Keys(j), (std::set<std::string>{"pass", "applies", "rk4_step", "margin", "limit",
                                            "rk4_limit", "observer_max_abs_lambda_h",
                                            "differentiator_max_abs_lambda_h"}));
  EXPECT_EQ(j["rk4_limit"].get<double>(), kRk4RealStabilityLimit);
  const StiffnessReport b = StiffnessFromJson(j, "s");
  EXPECT_EQ(b.pass, r.pass);
  EXPECT_EQ(b.applies, r.applies);
  EXPECT_EQ(b.step, r.step);
  EXPECT_EQ(b.margin, 0.5);
  EXPECT_EQ(b.limit, r.limit);
  EXPECT_GT(r.observer_lambda_h, 0.0);
  EXPECT_GT(r.differentiator_lambda_h, 0.0);
  EXPECT_EQ(b.observer_lambda_h, r.observer_lambda_h);
  EXPECT_EQ(b.differentiator_lambda_h, r.differentiator_lambda_h);
}

TEST(ResultsChecksJson, ValidityRoundTripsWithPercentFields) {
  const ValidityReport r = CheckIntegratorValidity(AtdPaper(), {Short("paper-4.2")}, SimOptions{},
                                                   {"ise", "tv_u"}, 0.01);
  ASSERT_EQ(r.entries.size(), 4u);  // 2 metrics x 2 refined integrators
  const Json j = ToJson(r);
  EXPECT_EQ(Keys(j), (std::set<std::string>{"pass", "tolerance_pct", "max_rel_dev_pct", "failure",
                                            "metrics", "rk4_substeps_factor", "dopri5_rtol",
                                            "dopri5_atol", "entries"}));
  EXPECT_EQ(Keys(j["entries"][0]), (std::set<std::string>{"scenario", "integrator", "metric",
                                                          "reference", "refined", "rel_dev_pct"}));
  EXPECT_NEAR(j["tolerance_pct"].get<double>(), 1.0, 1e-15);
  EXPECT_EQ(j["dopri5_rtol"].get<double>(), kValidityDopri5Rtol);
  const ValidityReport b = ValidityFromJson(j, "v");
  EXPECT_EQ(b.pass, r.pass);
  EXPECT_EQ(b.failure, r.failure);
  EXPECT_EQ(b.metrics, r.metrics);
  EXPECT_NEAR(b.tolerance, r.tolerance, kPctRoundTrip * r.tolerance);
  EXPECT_NEAR(b.max_rel_dev, r.max_rel_dev, kPctRoundTrip * r.max_rel_dev);
  ASSERT_EQ(b.entries.size(), r.entries.size());
  for (std::size_t i = 0; i < r.entries.size(); ++i) {
    EXPECT_EQ(b.entries[i].scenario, r.entries[i].scenario);
    EXPECT_EQ(b.entries[i].integrator, r.entries[i].integrator);
    EXPECT_EQ(b.entries[i].metric, r.entries[i].metric);
    EXPECT_EQ(b.entries[i].reference, r.entries[i].reference);
    EXPECT_EQ(b.entries[i].refined, r.entries[i].refined);
    EXPECT_NEAR(b.entries[i].rel_dev, r.entries[i].rel_dev, kPctRoundTrip * r.entries[i].rel_dev);
  }
}

TEST(ResultsChecksJson, JacobianAndSensitivityRoundTrip) {
  const std::vector<Scenario> sc = {Short("paper-4.1")};
  const JacobianReport r = ProbeJacobian(AtdPaper(), sc, SimOptions{});
  const Json j = ToJson(r);
  EXPECT_EQ(Keys(j), (std::set<std::string>{"max_spectral_radius", "at_t", "scenario",
                                            "radius_times_h", "rk4_limit"}));
  const JacobianReport b = JacobianFromJson(j, "j");
  EXPECT_GT(r.max_radius, 0.0);
  EXPECT_EQ(b.max_radius, r.max_radius);
  EXPECT_EQ(b.max_radius_t, r.max_radius_t);
  EXPECT_EQ(b.scenario, r.scenario);
  EXPECT_EQ(b.radius_times_h, r.radius_times_h);

  std::vector<SensitivityEntry> s = SampleRateSensitivity(AtdPaper(), sc, SimOptions{}, {"iae"});
  ASSERT_EQ(s.size(), 1u);
  s.push_back({"x", "ise", 2.0, std::nan(""), std::nan("")});  // a failed Ts/2 run
  const Json a = SensitivityToJson(s);
  EXPECT_EQ(Keys(a[0]), (std::set<std::string>{"scenario", "metric", "value", "value_half_ts",
                                               "rel_change_pct"}));
  EXPECT_TRUE(a[1]["value_half_ts"].is_null());  // non-finite numbers are null
  const std::vector<SensitivityEntry> back = SensitivityFromJson(a, "s");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].value, s[0].value);
  EXPECT_EQ(back[0].value_half_ts, s[0].value_half_ts);
  EXPECT_NEAR(back[0].rel_change, s[0].rel_change, kPctRoundTrip * std::abs(s[0].rel_change));
  EXPECT_TRUE(std::isnan(back[1].value_half_ts));
  EXPECT_TRUE(std::isnan(back[1].rel_change));
}

TEST(ResultsChecksJson, BadInputNamesThePath) {
  Json s = ToJson(StiffnessReport{});
  s.erase("margin");
  EXPECT_THAT(MessageOf([&] { StiffnessFromJson(s, "tuning.checks.stiffness"); }),
              HasSubstr("tuning.checks.stiffness.margin is missing"));
  s["margin"] = "half";
  EXPECT_THAT(MessageOf([&] { StiffnessFromJson(s, "st"); }),
              HasSubstr("st.margin must be a number or null"));
  Json v = ToJson(ValidityReport{});
  v["pass"] = 1;
  EXPECT_THAT(MessageOf([&] { ValidityFromJson(v, "iv"); }),
              HasSubstr("iv.pass must be true or false"));
  v = ToJson(ValidityReport{});
  v["entries"] = {{{"scenario", "a"}}};
  EXPECT_THAT(MessageOf([&] { ValidityFromJson(v, "iv"); }),
              HasSubstr("iv.entries.0.integrator is missing"));
  EXPECT_THAT(MessageOf([&] { SensitivityFromJson(Json::object(), "sens"); }),
              HasSubstr("sens must be an array"));
  EXPECT_THAT(MessageOf([&] { JacobianFromJson(Json(3), "jac"); }),
              HasSubstr("jac must be an object"));
}

TEST(ResultsChecksJson, CommittedTunedSetsCarryTheOneForm) {
  // The tuned gain sets under results/gains/ were written by `tune`; their checks read back.
  int files = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(SMCTUNE_SOURCE_DIR) + "/results/gains")) {
    if (e.path().extension() != ".json") continue;
    const Json j = ReadJsonFile(e.path().string());
    if (!j.contains(kGainSetAnnotationKey)) continue;
    ++files;
    const Json& c = j[kGainSetAnnotationKey]["checks"];
    const std::string f = e.path().filename().string();
    EXPECT_TRUE(StiffnessFromJson(c["stiffness"], f + ": checks.stiffness").pass) << f;
    EXPECT_TRUE(ValidityFromJson(c["integrator_validity"], f + ": checks.validity").pass) << f;
    EXPECT_GT(JacobianFromJson(c["jacobian"], f + ": checks.jacobian").max_radius, 0.0) << f;
    EXPECT_FALSE(SensitivityFromJson(c["sample_rate_sensitivity"]["tuned"], f).empty()) << f;
  }
  EXPECT_GE(files, 1);
}

}  // namespace
}  // namespace smctune
