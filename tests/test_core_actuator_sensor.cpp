// Tests of the actuator (core/actuator.hpp), the sensor (core/sensor.hpp), their place in the
// closed loop (core/simulator.hpp), their scenario JSON, and the design plant.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/actuator.hpp"
#include "core/math.hpp"
#include "core/scenario.hpp"
#include "core/sensor.hpp"
#include "core/simulator.hpp"
#include "objectives/metrics.hpp"
#include "results/json_io.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<Sample> Record(const ControllerConfig& c, const Scenario& sc, SimResult* r = nullptr) {
  TrajectoryRecorder rec;
  const SimResult res = Simulate(c, sc, SimOptions{}, &rec);
  EXPECT_TRUE(res.ok()) << res.message;
  if (r) *r = res;
  return rec.samples;
}

Metrics RunMetrics(const Plant& plant, const Plant& design, const ControllerConfig& c,
                   const Scenario& sc) {
  MetricAccumulator acc(sc, c.use_observer);
  const SimResult r = Simulate(plant, design, c, sc, SimOptions{}, &acc);
  EXPECT_TRUE(r.ok()) << r.message;
  return acc.Result();
}

void ExpectSameMetrics(const Metrics& a, const Metrics& b, double duration) {
  for (const std::string& m : MetricNames()) {
    ASSERT_EQ(a.Has(m), b.Has(m)) << m;
    if (a.Has(m)) {
      EXPECT_EQ(a.Get(m, duration), b.Get(m, duration)) << m;  // bit for bit
    }
  }
}

std::string ValidityError(const Scenario& s) {
  std::string err;
  EXPECT_FALSE(s.IsValid(&err));
  return err;
}

// ---- Actuator ---------------------------------------------------------------------------------

TEST(CoreActuator, OffPassesTheCommandThrough) {
  const ActuatorSpec off;
  EXPECT_FALSE(off.Active());
  Actuator a(off, 1e-3);
  for (double u : {0.3, -1e9, 5e-324, 0.0, 17.25}) EXPECT_EQ(a.Apply(u), u);
}

TEST(CoreActuator, DelayShiftsByExactlyNSamples) {
  ActuatorSpec spec;
  spec.delay = 3;
  Actuator a(spec, 1e-3);
  std::vector<double> out;
  for (int k = 0; k < 10; ++k) out.push_back(a.Apply(1.0 + k));
  for (int k = 0; k < 3; ++k) EXPECT_EQ(out[k], 0.0);  // at rest before the run
  for (int k = 3; k < 10; ++k) EXPECT_EQ(out[k], 1.0 + (k - 3));
}

TEST(CoreActuator, RateLimitGivesTheAnalyticRamp) {
  ActuatorSpec spec;
  spec.rate_limit = 10.0;  // units/s: 0.01 per 1 ms period
  Actuator a(spec, 1e-3);
  // Step command 1 from rest: a_k = min(0.01 (k+1), 1) (rounding of 100 additions < 1e-13).
  for (int k = 0; k < 150; ++k) {
    const double got = a.Apply(1.0);
    if (k < 99)
      EXPECT_NEAR(got, 0.01 * (k + 1), 1e-13) << k;
    else
      EXPECT_EQ(got, 1.0) << k;  // a + (1 - a) is exact for a in [0.5, 1]
  }
  // Reversal to -1: down by 0.01 per period, 200 periods.
  double prev = 1.0;
  for (int k = 0; k < 200; ++k) {
    const double got = a.Apply(-1.0);
    EXPECT_NEAR(prev - got, 0.01, 1e-12) << k;
    prev = got;
  }
  EXPECT_NEAR(prev, -1.0, 1e-12);
}

TEST(CoreActuator, ValidationNamesFieldValueAndRule) {
  Scenario s = BuiltinScenario("paper-4.1");
  s.actuator.u_limit = 0.0;
  EXPECT_THAT(ValidityError(s), HasSubstr("scenario.actuator.u_limit = 0 violates"));
  s = BuiltinScenario("paper-4.1");
  s.actuator.rate_limit = -2.0;
  EXPECT_THAT(ValidityError(s), HasSubstr("scenario.actuator.rate_limit = -2 violates"));
  s.actuator.rate_limit = std::nan("");
  EXPECT_THAT(ValidityError(s), HasSubstr("scenario.actuator.rate_limit = nan violates"));
  s = BuiltinScenario("paper-4.1");
  s.actuator.delay = -1;
  EXPECT_THAT(ValidityError(s), HasSubstr("scenario.actuator.delay = -1 violates 0 <= delay"));
}

// ---- Sensor -----------------------------------------------------------------------------------

TEST(CoreSensor, OffPassesTheStateThrough) {
  const SensorSpec off;
  EXPECT_FALSE(off.Active());
  const Sensor s(off);
  const Measurement m = s.Measure(7, 0.123456789, -4.5);
  EXPECT_EQ(m.x1, 0.123456789);
  EXPECT_EQ(m.x2, -4.5);
}

TEST(CoreSensor, QuantisesTheAngleToMultiplesOfTheResolution) {
  SensorSpec spec;
  spec.resolution = 2.0 * std::numbers::pi / 4096;  // 12-bit encoder
  const Sensor s(spec);
  for (double x1 : {0.0, 1e-5, 0.05, -0.3, 0.0007669903939428206, 1.2}) {
    const Measurement m = s.Measure(0, x1, 0.5);
    const double n = m.x1 / spec.resolution;
    EXPECT_NEAR(n, std::round(n), 1e-9) << x1;
    EXPECT_LE(std::abs(m.x1 - x1), 0.5 * spec.resolution * (1 + 1e-12)) << x1;
    EXPECT_EQ(m.x2, 0.5);  // the rate is not quantised
  }
  EXPECT_EQ(s.Measure(0, 0.4 * spec.resolution, 0).x1, 0.0);
  EXPECT_EQ(s.Measure(0, 0.6 * spec.resolution, 0).x1, spec.resolution);
}

struct Moments {
  double mean1 = 0, var1 = 0, mean2 = 0, var2 = 0, corr = 0;
};
Moments NoiseMoments(const SensorSpec& spec, long n) {
  const Sensor s(spec);
  double s1 = 0, s2 = 0, q1 = 0, q2 = 0, c = 0;
  for (long k = 0; k < n; ++k) {
    const Measurement m = s.Noise(k);
    s1 += m.x1;
    s2 += m.x2;
    q1 += m.x1 * m.x1;
    q2 += m.x2 * m.x2;
    c += m.x1 * m.x2;
  }
  Moments out;
  out.mean1 = s1 / n;
  out.mean2 = s2 / n;
  out.var1 = q1 / n - out.mean1 * out.mean1;
  out.var2 = q2 / n - out.mean2 * out.mean2;
  out.corr = (c / n - out.mean1 * out.mean2) / std::sqrt(out.var1 * out.var2);
  return out;
}

// N = 1e5 draws; every tolerance is 5 standard errors of the estimate.
TEST(CoreSensor, UniformNoiseHasMeanZeroAndVarianceASquaredOverThree) {
  SensorSpec spec;
  spec.noise = {SensorNoiseKind::kUniform, 1e-3, 2e-2, 11};
  const long n = 100000;
  const Moments m = NoiseMoments(spec, n);
  const double v1 = 1e-6 / 3, v2 = 4e-4 / 3;
  EXPECT_NEAR(m.mean1, 0.0, 5 * std::sqrt(v1 / n));
  EXPECT_NEAR(m.mean2, 0.0, 5 * std::sqrt(v2 / n));
  // Var(n^2) = a^4/5 - a^4/9 = 4 a^4 / 45.
  EXPECT_NEAR(m.var1, v1, 5 * std::sqrt(4.0 / 45 / n) * 1e-6);
  EXPECT_NEAR(m.var2, v2, 5 * std::sqrt(4.0 / 45 / n) * 4e-4);
  EXPECT_NEAR(m.corr, 0.0, 5 / std::sqrt(double(n)));
  const Sensor s(spec);
  for (long k = 0; k < 1000; ++k) {
    EXPECT_LE(std::abs(s.Noise(k).x1), 1e-3);
    EXPECT_LE(std::abs(s.Noise(k).x2), 2e-2);
  }
}

TEST(CoreSensor, GaussianNoiseHasMeanZeroAndVarianceSigmaSquared) {
  SensorSpec spec;
  spec.noise = {SensorNoiseKind::kGaussian, 1e-3, 5e-2, 3};
  const long n = 100000;
  const Moments m = NoiseMoments(spec, n);
  EXPECT_NEAR(m.mean1, 0.0, 5 * 1e-3 / std::sqrt(double(n)));
  EXPECT_NEAR(m.mean2, 0.0, 5 * 5e-2 / std::sqrt(double(n)));
  // Var(n^2) = 2 sigma^4.
  EXPECT_NEAR(m.var1, 1e-6, 5 * std::sqrt(2.0 / n) * 1e-6);
  EXPECT_NEAR(m.var2, 25e-4, 5 * std::sqrt(2.0 / n) * 25e-4);
  EXPECT_NEAR(m.corr, 0.0, 5 / std::sqrt(double(n)));
}

TEST(CoreSensor, SameSeedSameOutputDifferentSeedDiffers) {
  SensorSpec spec;
  spec.noise = {SensorNoiseKind::kGaussian, 1e-3, 1e-3, 5};
  const Sensor a(spec), b(spec);
  SensorSpec other = spec;
  other.noise.seed = 6;
  const Sensor c(other);
  int differ = 0;
  for (long k = 0; k < 100; ++k) {
    EXPECT_EQ(a.Noise(k).x1, b.Noise(k).x1);
    EXPECT_EQ(a.Noise(k).x2, b.Noise(k).x2);
    differ += a.Noise(k).x1 != c.Noise(k).x1;
  }
  EXPECT_EQ(differ, 100);
}

TEST(CoreSensor, ValidationNamesFieldValueAndRule) {
  Scenario s = BuiltinScenario("paper-4.1");
  s.sensor.noise.x1 = -1e-3;
  EXPECT_THAT(ValidityError(s), HasSubstr("scenario.sensor.noise.x1 = -0.001 violates"));
  s = BuiltinScenario("paper-4.1");
  s.sensor.noise.x2 = kInf;
  EXPECT_THAT(ValidityError(s), HasSubstr("scenario.sensor.noise.x2 = inf violates"));
  s = BuiltinScenario("paper-4.1");
  s.sensor.resolution = -1.0;
  EXPECT_THAT(ValidityError(s), HasSubstr("scenario.sensor.resolution = -1 violates"));
}

// ---- In the closed loop -----------------------------------------------------------------------

TEST(CoreActuatorSensorLoop, DelayShiftsTheAppliedInputByExactlyNSamples) {
  Scenario sc = BuiltinScenario("paper-4.1");
  sc.actuator.delay = 2;
  const std::vector<Sample> S = Record(PaperPreset(PaperController::kRbfdospnftsm), sc);
  ASSERT_EQ(S.size(), 8000u);
  EXPECT_EQ(S[0].u, 0.0);
  EXPECT_EQ(S[1].u, 0.0);
  for (std::size_t k = 2; k < S.size(); ++k) EXPECT_EQ(S[k].u, S[k - 2].u_cmd) << k;
  // The delay is felt: the command differs from the undelayed run's.
  const std::vector<Sample> S0 =
      Record(PaperPreset(PaperController::kRbfdospnftsm), BuiltinScenario("paper-4.1"));
  EXPECT_NE(S[100].u_cmd, S0[100].u_cmd);
}

TEST(CoreActuatorSensorLoop, RateLimitBoundsTheAppliedIncrement) {
  Scenario sc = BuiltinScenario("paper-4.1");
  sc.actuator.rate_limit = 2000.0;  // 2 N per period; the unlimited command jumps by more
  const std::vector<Sample> S = Record(PaperPreset(PaperController::kSpnftsm), sc);
  const double step = sc.actuator.rate_limit * sc.sample_time;
  EXPECT_LE(std::abs(S[0].u), step);
  int binding = 0;
  for (std::size_t k = 1; k < S.size(); ++k) {
    EXPECT_LE(std::abs(S[k].u - S[k - 1].u), step * (1 + 1e-12)) << k;
    binding += S[k].u != S[k].u_cmd;
  }
  EXPECT_GT(binding, 0);
}

TEST(CoreActuatorSensorLoop, SaturationAndRateLimitKeepTheInputInsideTheLimit) {
  Scenario sc = BuiltinScenario("paper-4.1");
  sc.actuator.u_limit = 12.0;
  sc.actuator.rate_limit = 5000.0;
  sc.actuator.delay = 1;
  SimResult r;
  const std::vector<Sample> S = Record(PaperPreset(PaperController::kSpnftsm), sc, &r);
  EXPECT_GT(r.saturated_steps, 0);
  for (const Sample& s : S) {
    EXPECT_LE(std::abs(s.u_cmd), 12.0);
    EXPECT_LE(std::abs(s.u), 12.0);
  }
}

TEST(CoreActuatorSensorLoop, ControllerSeesTheMeasuredStateMetricsTheTrueOne) {
  Scenario sc = BuiltinScenario("paper-4.1");
  sc.sensor.resolution = 1e-4;
  sc.sensor.noise = {SensorNoiseKind::kUniform, 0.0, 1e-3, 9};
  const ControllerConfig c = PaperPreset(PaperController::kSpnftsm);
  const std::vector<Sample> S = Record(c, sc);
  for (const Sample& s : S) {
    const double n = s.x1_meas / 1e-4;
    EXPECT_NEAR(n, std::round(n), 1e-6);
    EXPECT_LE(std::abs(s.x1_meas - s.x1), 0.5e-4 * (1 + 1e-9));
    EXPECT_LE(std::abs(s.x2_meas - s.x2), 1e-3);
    EXPECT_EQ(s.e1, s.x1_meas - s.xd);  // the law used the measurement
  }
  // Metrics are of the true state: ISE from the samples' x1.
  MetricAccumulator acc(sc, false);
  for (const Sample& s : S) acc.OnSample(s);
  double ise = 0;
  for (const Sample& s : S) ise += (s.x1 - s.r) * (s.x1 - s.r) * sc.sample_time;
  EXPECT_EQ(acc.Result()[MetricId::kIse], ise);
}

TEST(CoreActuatorSensorLoop, SensorNoiseSameSeedBitIdenticalAndItMatters) {
  Scenario sc = BuiltinScenario("paper-4.2");
  sc.sensor.noise = {SensorNoiseKind::kGaussian, 1e-4, 1e-2, 21};
  const ControllerConfig c = PaperPreset(PaperController::kRbfdospnftsm);
  const auto plant = sc.MakePlant();
  const Metrics a = RunMetrics(*plant, *plant, c, sc);
  ExpectSameMetrics(a, RunMetrics(*plant, *plant, c, sc), sc.duration);
  const Metrics clean = RunMetrics(*plant, *plant, c, BuiltinScenario("paper-4.2"));
  EXPECT_NE(a[MetricId::kIse], clean[MetricId::kIse]);
  EXPECT_GT(a[MetricId::kTvU],
            clean[MetricId::kTvU]);  // noise in the law shows in the input's variation
}

TEST(CoreActuatorSensorLoop, ExplicitlyOffIsBitIdenticalToDefault) {
  for (PaperController pc : {PaperController::kSpnftsm, PaperController::kRbfdospnftsm}) {
    const Scenario sc = BuiltinScenario("paper-4.2");
    Scenario off = sc;
    off.sensor.noise = {SensorNoiseKind::kGaussian, 0.0, 0.0, 77};  // zero amplitude: off
    off.actuator.delay = 0;
    const auto plant = sc.MakePlant();
    ExpectSameMetrics(RunMetrics(*plant, *plant, PaperPreset(pc), sc),
                      RunMetrics(*plant, *plant, PaperPreset(pc), off), sc.duration);
  }
}

// ---- Design plant -----------------------------------------------------------------------------

TEST(CoreDesignPlant, MismatchChangesMetricsSameObjectIsBitIdentical) {
  const Scenario sc = BuiltinScenario("paper-4.1");
  const auto& nominal = std::get<InvertedPendulum::Params>(sc.plant);
  InvertedPendulum::Params pt = nominal;
  pt.l = 0.6;
  const InvertedPendulum design(nominal), truth(pt), design_copy(nominal);
  for (PaperController pc : {PaperController::kSpnftsm, PaperController::kRbfdospnftsm}) {
    const ControllerConfig c = PaperPreset(pc);
    MetricAccumulator acc(sc, c.use_observer);
    Simulate(design, c, sc, SimOptions{}, &acc);  // 5-argument overload: own design
    const Metrics same = acc.Result();
    ExpectSameMetrics(RunMetrics(design, design, c, sc), same, sc.duration);
    ExpectSameMetrics(RunMetrics(design, design_copy, c, sc), same, sc.duration);
    const Metrics mismatch = RunMetrics(truth, design, c, sc);
    const Metrics matched_truth = RunMetrics(truth, truth, c, sc);
    EXPECT_NE(mismatch[MetricId::kIse], same[MetricId::kIse]) << ToString(pc);
    EXPECT_NE(mismatch[MetricId::kIse], matched_truth[MetricId::kIse]) << ToString(pc);
    EXPECT_NE(mismatch[MetricId::kEffort], matched_truth[MetricId::kEffort]) << ToString(pc);
  }
}

// ---- Scenario JSON ----------------------------------------------------------------------------

TEST(ScenarioJsonActuatorSensor, WritesEveryFieldWithNullForNoLimit) {
  const Json j = ScenarioToJson(BuiltinScenario("paper-4.1"));
  EXPECT_EQ(j["actuator"], Json::parse(R"({"u_limit": null, "rate_limit": null, "delay": 0})"));
  EXPECT_EQ(j["sensor"], Json::parse(R"({"noise": {"type": "none", "x1": 0.0, "x2": 0.0,
                                           "seed": 1}, "resolution": 0.0})"));
}

TEST(ScenarioJsonActuatorSensor, RoundTripsExactly) {
  Scenario s = BuiltinScenario("paper-4.2");
  s.actuator = {25.5, 1e4 / 3, 4};
  s.sensor.noise = {SensorNoiseKind::kGaussian, 1e-4 / 3, 0.1 + 0.2, 18446744073709551615ull};
  s.sensor.resolution = 2 * std::numbers::pi / 4096;
  const std::string text = ScenarioToJson(s).dump();
  const Scenario b = ScenarioFromJson(Json::parse(text));
  EXPECT_EQ(b.actuator.u_limit, s.actuator.u_limit);
  EXPECT_EQ(b.actuator.rate_limit, s.actuator.rate_limit);
  EXPECT_EQ(b.actuator.delay, 4);
  EXPECT_EQ(b.sensor.noise.type, SensorNoiseKind::kGaussian);
  EXPECT_EQ(b.sensor.noise.x1, s.sensor.noise.x1);
  EXPECT_EQ(b.sensor.noise.x2, s.sensor.noise.x2);
  EXPECT_EQ(b.sensor.noise.seed, s.sensor.noise.seed);
  EXPECT_EQ(b.sensor.resolution, s.sensor.resolution);
  EXPECT_EQ(ScenarioToJson(b).dump(), text);
  const Scenario n = ScenarioFromJson(Json::parse(R"({"actuator": {"u_limit": null}})"));
  EXPECT_EQ(n.actuator.u_limit, kInf);
}

TEST(ScenarioJsonActuatorSensor, RejectsBadInputNamingTheField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"actuator": {"u_limit": 0}})", "scenario.actuator.u_limit = 0 violates"},
      {R"({"actuator": {"rate_limit": "fast"}})",
       "scenario.actuator.rate_limit must be a number, got string"},
      {R"({"actuator": {"delay": 1.5}})", "scenario.actuator.delay = 1.5 must be a non-negative"},
      {R"({"actuator": {"delay": -2}})", "scenario.actuator.delay = -2 must be a non-negative"},
      {R"({"actuator": {"lag": 1}})", "scenario.actuator.lag is not a known key"},
      {R"({"sensor": {"noise": {"type": "pink"}}})",
       "scenario.sensor.noise.type = \"pink\" is not one of: none, uniform, gaussian"},
      {R"({"sensor": {"noise": {"x1": -1}}})", "scenario.sensor.noise.x1 = -1 violates"},
      {R"({"sensor": {"resolution": -0.5}})", "scenario.sensor.resolution = -0.5 violates"},
      {R"({"sensor": {"bits": 12}})", "scenario.sensor.bits is not a known key"},
  };
  for (const auto& [text, message] : cases) {
    SCOPED_TRACE(text);
    try {
      ScenarioFromJson(Json::parse(text));
      ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(message));
    }
  }
}

}  // namespace
}  // namespace smctune
