// Tests of results/json_io: gain-set and scenario JSON (exact round trips, strict reading with
// messages that name the field), --set overrides, atomic writes and output-directory checks.
// Longer than the ~400-line guide: every reader and writer of the JSON formats with its bad-input
// messages, sharing one set of temporary-file fixtures; it is grouped by format below.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/controller.hpp"
#include "core/math.hpp"
#include "core/scenario.hpp"
#include "results/json_io.hpp"
#include "results/run_io.hpp"
#include "temp_dir.hpp"

namespace smctune {
namespace {

namespace fs = std::filesystem;
using ::testing::EndsWith;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

// ---- helpers ---------------------------------------------------------------------------------

/// Bit pattern of a double, so that comparisons distinguish -0.0 from 0.0 and every last ulp.
std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

#define EXPECT_BITS_EQ(a, b) EXPECT_EQ(Bits(a), Bits(b)) << #a << " = " << (a) << " vs " << (b)

void ExpectSameConfig(const ControllerConfig& a, const ControllerConfig& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.surface.kind, b.surface.kind);
  EXPECT_BITS_EQ(a.surface.alpha1, b.surface.alpha1);
  EXPECT_BITS_EQ(a.surface.alpha2, b.surface.alpha2);
  EXPECT_BITS_EQ(a.surface.gamma, b.surface.gamma);
  EXPECT_BITS_EQ(a.surface.q_over_p, b.surface.q_over_p);
  EXPECT_BITS_EQ(a.surface.beta, b.surface.beta);
  EXPECT_EQ(a.reaching.kind, b.reaching.kind);
  EXPECT_BITS_EQ(a.reaching.w, b.reaching.w);
  EXPECT_BITS_EQ(a.reaching.rho, b.reaching.rho);
  EXPECT_BITS_EQ(a.reaching.k3, b.reaching.k3);
  EXPECT_BITS_EQ(a.reaching.k4, b.reaching.k4);
  EXPECT_BITS_EQ(a.reaching.c2, b.reaching.c2);
  EXPECT_BITS_EQ(a.reaching.c3, b.reaching.c3);
  EXPECT_EQ(a.model, b.model);
  ASSERT_EQ(a.rbf.centres.size(), b.rbf.centres.size());
  for (std::size_t i = 0; i < a.rbf.centres.size(); ++i) {
    EXPECT_BITS_EQ(a.rbf.centres[i][0], b.rbf.centres[i][0]);
    EXPECT_BITS_EQ(a.rbf.centres[i][1], b.rbf.centres[i][1]);
  }
  ASSERT_EQ(a.rbf.widths.size(), b.rbf.widths.size());
  for (std::size_t i = 0; i < a.rbf.widths.size(); ++i)
    EXPECT_BITS_EQ(a.rbf.widths[i], b.rbf.widths[i]);
  EXPECT_BITS_EQ(a.rbf.w0, b.rbf.w0);
  EXPECT_BITS_EQ(a.rbf.v0, b.rbf.v0);
  EXPECT_BITS_EQ(a.rbf.r1, b.rbf.r1);
  EXPECT_BITS_EQ(a.rbf.r2, b.rbf.r2);
  EXPECT_BITS_EQ(a.rbf.b_floor, b.rbf.b_floor);
  EXPECT_EQ(a.use_observer, b.use_observer);
  EXPECT_BITS_EQ(a.observer.R, b.observer.R);
  EXPECT_BITS_EQ(a.observer.a1, b.observer.a1);
  EXPECT_BITS_EQ(a.observer.a2, b.observer.a2);
  EXPECT_BITS_EQ(a.observer.b1, b.observer.b1);
  EXPECT_BITS_EQ(a.observer.b2, b.observer.b2);
  EXPECT_EQ(a.observer.model, b.observer.model);
  EXPECT_BITS_EQ(a.k, b.k);
  EXPECT_EQ(a.reference_filter, b.reference_filter);
  EXPECT_BITS_EQ(a.differentiator.R, b.differentiator.R);
  EXPECT_BITS_EQ(a.differentiator.a0, b.differentiator.a0);
  EXPECT_BITS_EQ(a.differentiator.a1, b.differentiator.a1);
  EXPECT_BITS_EQ(a.differentiator.a2, b.differentiator.a2);
  EXPECT_BITS_EQ(a.differentiator.a3, b.differentiator.a3);
  EXPECT_BITS_EQ(a.differentiator.b, b.differentiator.b);
}

void ExpectSamePendulum(const PlantSpec& sa, const PlantSpec& sb) {
  ASSERT_TRUE(std::holds_alternative<InvertedPendulum::Params>(sa));
  ASSERT_TRUE(std::holds_alternative<InvertedPendulum::Params>(sb));
  const auto& a = std::get<InvertedPendulum::Params>(sa);
  const auto& b = std::get<InvertedPendulum::Params>(sb);
  EXPECT_BITS_EQ(a.mc, b.mc);
  EXPECT_BITS_EQ(a.mp, b.mp);
  EXPECT_BITS_EQ(a.l, b.l);
  EXPECT_BITS_EQ(a.g, b.g);
}

void ExpectSameScenario(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.name, b.name);
  ExpectSamePendulum(a.plant, b.plant);
  ASSERT_EQ(a.design_model.has_value(), b.design_model.has_value());
  if (a.design_model) ExpectSamePendulum(*a.design_model, *b.design_model);
  EXPECT_BITS_EQ(a.disturbance.state_gain, b.disturbance.state_gain);
  EXPECT_BITS_EQ(a.disturbance.amplitude, b.disturbance.amplitude);
  EXPECT_BITS_EQ(a.disturbance.omega, b.disturbance.omega);
  EXPECT_BITS_EQ(a.disturbance.offset, b.disturbance.offset);
  EXPECT_EQ(a.disturbance.expression, b.disturbance.expression);
  EXPECT_BITS_EQ(a.x0[0], b.x0[0]);
  EXPECT_BITS_EQ(a.x0[1], b.x0[1]);
  EXPECT_BITS_EQ(a.duration, b.duration);
  EXPECT_BITS_EQ(a.sample_time, b.sample_time);
  EXPECT_EQ(a.reference.kind, b.reference.kind);
  EXPECT_BITS_EQ(a.reference.value, b.reference.value);
  EXPECT_TRUE(a.reference == b.reference);
  EXPECT_BITS_EQ(a.noise_eta, b.noise_eta);
  EXPECT_EQ(a.noise_seed, b.noise_seed);
  EXPECT_BITS_EQ(a.metrics.t0, b.metrics.t0);
  EXPECT_BITS_EQ(a.metrics.arrival_band, b.metrics.arrival_band);
}

/// The message of the InputError that fn throws, or a marker that fails every HasSubstr check.
std::string InputErrorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("<not an InputError: ") + e.what() + ">";
  }
  return "<no error>";
}

std::string GainSetError(const std::string& text) {
  return InputErrorOf([&] { GainSetFromJson(Json::parse(text)); });
}
std::string GainSetError(const Json& j) {
  return InputErrorOf([&] { GainSetFromJson(j); });
}
std::string ScenarioError(const std::string& text) {
  return InputErrorOf([&] { ScenarioFromJson(Json::parse(text)); });
}

/// A fresh, empty directory under the system temp directory, removed afterwards.
class JsonFilesTest : public test_util::TempDirTest {
 protected:
  JsonFilesTest() : TempDirTest("smctune_json_") {}
  std::vector<std::string> Entries(const fs::path& d) const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(d)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  static std::string Slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
  }
  static void Spit(const fs::path& p, const std::string& text) {
    std::ofstream out(p, std::ios::binary);
    out << text;
  }
};

/// Every preset, with the atd differentiator, and with an estimated-model observer added.
std::vector<ControllerConfig> PresetVariants() {
  std::vector<ControllerConfig> out;
  for (PaperController which : AllPaperControllers()) {
    ControllerConfig c = PaperPreset(which);
    out.push_back(c);
    ControllerConfig atd = c;
    atd.reference_filter = ReferenceFilter::kAtd;
    out.push_back(atd);
    ControllerConfig est = c;
    est.use_observer = true;
    est.observer.model = ObserverModel::kEstimated;
    out.push_back(est);
    ControllerConfig none = c;
    none.reference_filter = ReferenceFilter::kNone;
    out.push_back(none);
  }
  return out;
}

/// A valid RBFDOSPNFTSM-structured set whose values do not print short.
ControllerConfig AwkwardConfig() {
  ControllerConfig c = PaperPreset(PaperController::kRbfdospnftsm);
  c.reference_filter = ReferenceFilter::kAtd;
  c.surface.alpha1 = 1e-300;
  c.surface.alpha2 = 0.1 + 0.2;  // 0.30000000000000004
  c.surface.q_over_p = 1.0 + (0.1 + 0.2);
  c.surface.gamma = 27.0 / 19.0;
  c.reaching.k3 = 1e300;
  c.reaching.k4 = 1.0 / 3.0;
  c.reaching.c2 = std::nextafter(1.0, 0.0);
  c.reaching.c3 = std::nextafter(1.0, 2.0);
  c.k = std::numbers::pi;
  c.observer.R = 21.0 / 19.0;
  c.observer.a1 = 2.2250738585072014e-308;  // smallest normal (subnormal gains are refused)
  c.observer.model = ObserverModel::kEstimated;
  c.rbf.centres = {{-0.0, 0.0}, {0.1 + 0.2, -27.0 / 19.0}, {1e-300, -1e300}};
  c.rbf.widths = {std::numbers::e, 1e-10 / 3.0, 123456789.123456789};
  c.rbf.w0 = -0.0;
  c.rbf.v0 = 2.2250738585072014e-308;  // smallest normal
  c.rbf.r1 = 0.0;
  c.rbf.b_floor = 0.7 * 0.1;
  c.differentiator.R = 25.000000000000004;
  c.differentiator.b = std::sqrt(2.0);
  return c;
}

// ---- gain sets -------------------------------------------------------------------------------

TEST(GainSetJson, RoundTripsEveryPresetVariantBitExactly) {
  const auto variants = PresetVariants();
  ASSERT_EQ(variants.size(), 20u);
  for (const ControllerConfig& c : variants) {
    SCOPED_TRACE(c.name + " filter " + ToString(c.reference_filter) + " observer " +
                 (c.use_observer ? ToString(c.observer.model) : "off"));
    const Json j = GainSetToJson(c);
    ExpectSameConfig(GainSetFromJson(j), c);
    // And through text.
    ExpectSameConfig(GainSetFromJson(Json::parse(j.dump(2))), c);
  }
}

TEST(GainSetJson, RoundTripsAwkwardDoublesBitExactly) {
  const ControllerConfig c = AwkwardConfig();
  std::string err;
  ASSERT_TRUE(c.IsValid(&err)) << err;
  const std::string text = GainSetToJson(c).dump();
  const ControllerConfig back = GainSetFromJson(Json::parse(text));
  ExpectSameConfig(back, c);
  EXPECT_TRUE(std::signbit(back.rbf.w0));
  EXPECT_TRUE(std::signbit(back.rbf.centres[0][0]));
  EXPECT_EQ(back.rbf.centres.size(), 3u);  // arrays replace, not overlay
  EXPECT_EQ(back.surface.alpha2, 0.1 + 0.2);
  EXPECT_NE(back.surface.alpha2, 0.3);
}

TEST(GainSetJson, TextRoundTripIsIdentical) {
  std::vector<ControllerConfig> all = PresetVariants();
  all.push_back(AwkwardConfig());
  for (const ControllerConfig& c : all) {
    SCOPED_TRACE(c.name);
    for (int indent : {-1, 2}) {
      const std::string first = GainSetToJson(c).dump(indent);
      const std::string second = GainSetToJson(GainSetFromJson(Json::parse(first))).dump(indent);
      EXPECT_EQ(first, second);
      EXPECT_EQ(Json::parse(first).dump(indent), first);
    }
  }
}

TEST(GainSetJson, EmitsOnlyTheKeysTheStructureUses) {
  auto keys = [](const Json& obj) {
    std::vector<std::string> k;
    for (const auto& item : obj.items()) k.push_back(item.key());
    return k;
  };
  using V = std::vector<std::string>;

  const Json ntsm = GainSetToJson(PaperPreset(PaperController::kNtsm));
  EXPECT_EQ(keys(ntsm), (V{"controller", "structure", "reference_filter", "gains"}));
  EXPECT_EQ(ntsm["controller"], "NTSM");
  EXPECT_EQ(ntsm["structure"]["surface"], "ntsm");
  EXPECT_EQ(ntsm["structure"]["reaching_law"], "exponential");
  EXPECT_EQ(ntsm["structure"]["model"], "exact");
  EXPECT_EQ(ntsm["structure"]["observer"], false);
  EXPECT_EQ(ntsm["reference_filter"], "fd");
  EXPECT_EQ(keys(ntsm["gains"]), (V{"q_over_p", "beta", "w", "rho"}));
  EXPECT_EQ(ntsm["gains"]["beta"].get<double>(), 10.0);
  EXPECT_EQ(ntsm["gains"]["w"].get<double>(), 1000.0);

  const Json sp = GainSetToJson(PaperPreset(PaperController::kSpnftsm));
  EXPECT_EQ(sp["structure"]["surface"], "nftsm");
  EXPECT_EQ(sp["structure"]["reaching_law"], "second_power");
  EXPECT_EQ(keys(sp["gains"]),
            (V{"alpha1", "alpha2", "gamma", "q_over_p", "k3", "k4", "c2", "c3"}));

  ControllerConfig full = PaperPreset(PaperController::kRbfdospnftsm);
  full.reference_filter = ReferenceFilter::kAtd;
  const Json dos = GainSetToJson(full);
  EXPECT_EQ(keys(dos), (V{"controller", "structure", "reference_filter", "gains", "observer", "rbf",
                          "differentiator"}));
  EXPECT_EQ(dos["structure"]["model"], "rbf");
  EXPECT_EQ(dos["structure"]["observer"], true);
  EXPECT_EQ(dos["gains"]["k"].get<double>(), 0.291);
  EXPECT_EQ(dos["gains"]["k4"].get<double>(), 0.1);
  EXPECT_EQ(keys(dos["observer"]), (V{"R", "a1", "a2", "b1", "b2", "model"}));
  EXPECT_EQ(dos["observer"]["model"], "design");
  EXPECT_EQ(keys(dos["rbf"]), (V{"centres", "widths", "w0", "v0", "r1", "r2", "b_floor"}));
  EXPECT_EQ(dos["rbf"]["centres"].size(), 5u);
  EXPECT_EQ(dos["rbf"]["centres"][0], Json::array({-1.0, -1.0}));
  EXPECT_EQ(keys(dos["differentiator"]), (V{"R", "a0", "a1", "a2", "a3", "b"}));
  EXPECT_EQ(dos["differentiator"]["R"].get<double>(), 25.0);
}

TEST(GainSetJson, PresetNameIsCaseInsensitiveAndCanonical) {
  const ControllerConfig c = GainSetFromJson(Json::parse(R"({"controller": "rbfDOspnftsm"})"));
  ExpectSameConfig(c, PaperPreset(PaperController::kRbfdospnftsm));
  EXPECT_EQ(c.name, "RBFDOSPNFTSM");
  EXPECT_EQ(GainSetFromJson(Json::parse(R"({"controller": "ntsm"})")).surface.kind,
            SurfaceKind::kNtsm);
}

TEST(GainSetJson, CustomStartsFromRbfdospnftsmUnlessStructureSaysOtherwise) {
  ControllerConfig expected = PaperPreset(PaperController::kRbfdospnftsm);
  expected.name = "custom";
  ExpectSameConfig(GainSetFromJson(Json::parse(R"({"controller": "Custom"})")), expected);

  const ControllerConfig c = GainSetFromJson(Json::parse(R"({
      "controller": "custom",
      "structure": {"surface": "ntsm", "reaching_law": "exponential", "model": "exact",
                    "observer": false},
      "reference_filter": "atd",
      "gains": {"beta": 7.5, "w": 20},
      "differentiator": {"R": 40}})"));
  EXPECT_EQ(c.name, "custom");
  EXPECT_EQ(c.surface.kind, SurfaceKind::kNtsm);
  EXPECT_EQ(c.reaching.kind, ReachingKind::kExponential);
  EXPECT_EQ(c.model, ModelKind::kExact);
  EXPECT_FALSE(c.use_observer);
  EXPECT_EQ(c.reference_filter, ReferenceFilter::kAtd);
  EXPECT_EQ(c.surface.beta, 7.5);
  EXPECT_EQ(c.reaching.w, 20.0);
  EXPECT_EQ(c.reaching.rho, 1.0);  // preset value kept
  EXPECT_EQ(c.differentiator.R, 40.0);
  EXPECT_EQ(c.differentiator.a0, 10.0);
}

TEST(GainSetJson, OverlaysGivenFieldsOnThePreset) {
  const ControllerConfig c = GainSetFromJson(Json::parse(R"({
      "controller": "RBFDOSPNFTSM",
      "gains": {"k3": 50, "c2": 0.25, "k": 0.5},
      "observer": {"R": 80, "model": "estimated"},
      "rbf": {"widths": [1, 2, 3, 4, 6], "r1": 0}})"));
  ControllerConfig expected = PaperPreset(PaperController::kRbfdospnftsm);
  expected.reaching.k3 = 50.0;
  expected.reaching.c2 = 0.25;
  expected.k = 0.5;
  expected.observer.R = 80.0;
  expected.observer.model = ObserverModel::kEstimated;
  expected.rbf.widths = {1, 2, 3, 4, 6};
  expected.rbf.r1 = 0.0;
  ExpectSameConfig(c, expected);
}

TEST(GainSetJson, StructureOverrideOnAPresetKeepsThePresetName) {
  const ControllerConfig c =
      GainSetFromJson(Json::parse(R"({"controller": "SPNFTSM", "structure": {"observer": true},
                      "gains": {"k": 0.4}, "observer": {"b2": 3}})"));
  EXPECT_EQ(c.name, "SPNFTSM");
  EXPECT_TRUE(c.use_observer);
  EXPECT_EQ(c.k, 0.4);
  EXPECT_EQ(c.observer.b2, 3.0);
  EXPECT_EQ(c.model, ModelKind::kExact);
}

struct BadGainSet {
  const char* json;
  const char* message;  // expected substring
};

TEST(GainSetJson, RejectsBadInputNamingTheField) {
  const std::vector<BadGainSet> cases = {
      // shape and controller
      {R"([1, 2])", "gain set must be a JSON object, got array"},
      {R"({})", "controller is missing"},
      {R"({"controller": 5})", "controller must be a string, got number"},
      {R"({"controller": "PID"})", "controller \"PID\" is not one of: NTSM"},
      {R"({"controller": "NTSM", "gainz": {}})",
       "gainz is not a known key (valid: controller, structure"},
      // unknown and inapplicable keys
      {R"({"controller": "SPNFTSM", "gains": {"k5": 1}})",
       "gains.k5 is not a known key (valid: alpha1, alpha2, gamma"},
      {R"({"controller": "NFTSM", "gains": {"beta": 1}})",
       "gains.beta does not apply to surface nftsm"},
      {R"({"controller": "NTSM", "gains": {"alpha1": 1}})",
       "gains.alpha1 does not apply to surface ntsm"},
      {R"({"controller": "SPNFTSM", "gains": {"w": 1}})",
       "gains.w does not apply to reaching_law second_power"},
      {R"({"controller": "NTSM", "gains": {"k3": 1}})",
       "gains.k3 does not apply to reaching_law exponential"},
      {R"({"controller": "SPNFTSM", "gains": {"k": 1}})", "gains.k does not apply without"},
      {R"({"controller": "SPNFTSM", "observer": {"R": 1}})", "observer does not apply without"},
      {R"({"controller": "SPNFTSM", "rbf": {"w0": 1}})", "rbf does not apply to model exact"},
      {R"({"controller": "SPNFTSM", "differentiator": {"R": 1}})",
       "differentiator does not apply to reference_filter fd"},
      {R"({"controller": "RBFDOSPNFTSM", "structure": {"observer": false}, "gains": {"k": 1}})",
       "gains.k does not apply"},
      {R"({"controller": "NTSM", "structure": {"surfce": "ntsm"}})",
       "structure.surfce is not a known key"},
      {R"({"controller": "RBFDOSPNFTSM", "observer": {"r": 1}})",
       "observer.r is not a known key (valid: R, a1"},
      {R"({"controller": "RBFDOSPNFTSM", "rbf": {"width": [1]}})", "rbf.width is not a known key"},
      {R"({"controller": "NTSM", "reference_filter": "atd", "differentiator": {"c": 1}})",
       "differentiator.c is not a known key"},
      // wrong types and names
      {R"({"controller": "SPNFTSM", "gains": {"k3": "100"}})",
       "gains.k3 must be a number, got string"},
      {R"({"controller": "SPNFTSM", "gains": {"k3": true}})",
       "gains.k3 must be a number, got boolean"},
      {R"({"controller": "SPNFTSM", "gains": {"k3": null}})",
       "gains.k3 must be a number, got null"},
      {R"({"controller": "SPNFTSM", "gains": [1]})", "gains must be an object, got array"},
      {R"({"controller": "SPNFTSM", "structure": {"observer": "yes"}})",
       "structure.observer must be a boolean, got string"},
      {R"({"controller": "SPNFTSM", "structure": {"surface": "tsm"}})",
       "structure.surface = \"tsm\" is not one of: ntsm, nftsm"},
      {R"({"controller": "SPNFTSM", "structure": {"reaching_law": "power"}})",
       "structure.reaching_law = \"power\""},
      {R"({"controller": "SPNFTSM", "structure": {"model": "nn"}})", "structure.model = \"nn\""},
      {R"({"controller": "SPNFTSM", "reference_filter": "kalman"})",
       "reference_filter = \"kalman\" is not one of"},
      {R"({"controller": "SPNFTSM", "reference_filter": 1})",
       "reference_filter must be a string, got number"},
      {R"({"controller": "RBFDOSPNFTSM", "observer": {"model": "fake"}})",
       "observer.model = \"fake\""},
      {R"({"controller": "RBFDOSPNFTSM", "observer": {"model": true}})",
       "observer.model must be a string, got boolean"},
      {R"({"controller": "RBFDOSPNFTSM", "rbf": {"centres": [[0, 0], [1]]}})",
       "rbf.centres[1] must be an array of 2 numbers"},
      {R"({"controller": "RBFDOSPNFTSM", "rbf": {"centres": [[0, "a"]]}})",
       "rbf.centres[0][1] must be a number, got string"},
      {R"({"controller": "RBFDOSPNFTSM", "rbf": {"widths": [1, 2, "3", 4, 5]}})",
       "rbf.widths[2] must be a number, got string"},
      {R"({"controller": "RBFDOSPNFTSM", "rbf": {"widths": 5}})",
       "rbf.widths must be an array of numbers, got number"},
      // domain constraints (ControllerConfig::IsValid)
      {R"({"controller": "SPNFTSM", "gains": {"c2": 1.2}})", "gains.c2 = 1.2 violates 0 < c2 < 1"},
      {R"({"controller": "SPNFTSM", "gains": {"c3": 1}})", "gains.c3 = 1 violates c3 > 1"},
      {R"({"controller": "SPNFTSM", "gains": {"q_over_p": 2.5}})",
       "gains.q_over_p = 2.5 violates 1 < q_over_p < 2"},
      {R"({"controller": "NTSM", "gains": {"q_over_p": 1}})", "gains.q_over_p = 1 violates"},
      {R"({"controller": "SPNFTSM", "gains": {"gamma": 1.0}})",
       "gains.gamma = 1 violates gamma > q_over_p"},
      {R"({"controller": "SPNFTSM", "gains": {"gamma": 1.5, "q_over_p": 1.5}})",
       "gains.gamma = 1.5 violates gamma > q_over_p (= 1.5)"},
      {R"({"controller": "NTSM", "gains": {"beta": 0}})", "gains.beta = 0 violates beta > 0"},
      {R"({"controller": "NTSM", "gains": {"rho": -1}})", "gains.rho = -1 violates"},
      {R"({"controller": "RBFDOSPNFTSM", "gains": {"k": 0}})", "gains.k = 0 violates"},
      {R"({"controller": "RBFDOSPNFTSM", "observer": {"R": -5}})",
       "observer.R = -5 violates observer.R > 0"},
      {R"({"controller": "RBFDOSPNFTSM", "rbf": {"widths": [5, 5, 5]}})",
       "rbf.widths has 3 entries but rbf.centres has 5 nodes"},
      {R"({"controller": "RBFDOSPNFTSM", "rbf": {"widths": [5, 0, 5, 5, 5]}})",
       "rbf.widths[1] = 0 violates"},
      {R"({"controller": "RBFDOSPNFTSM", "rbf": {"centres": []}})",
       "rbf.centres must hold at least one node"},
      {R"({"controller": "RBFDOSPNFTSM", "rbf": {"b_floor": 0}})", "rbf.b_floor = 0 violates"},
      {R"({"controller": "SPNFTSM", "reference_filter": "atd", "differentiator": {"b": -1}})",
       "differentiator.b = -1 violates"},
  };
  for (const BadGainSet& bad : cases) {
    SCOPED_TRACE(bad.json);
    EXPECT_THAT(GainSetError(std::string(bad.json)), HasSubstr(bad.message));
  }
}

TEST(GainSetJson, RejectsNonFiniteValuesSetThroughOverrides) {
  const Json base = GainSetToJson(PaperPreset(PaperController::kRbfdospnftsm));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"gains.k3=nan", "gains.k3 = nan must be finite"},
      {"gains.k3=NaN", "gains.k3 = nan must be finite"},
      {"gains.c2=inf", "gains.c2 = inf must be finite"},
      {"gains.k=-inf", "gains.k = -inf must be finite"},
      {"observer.R=1e999", "observer.R = inf must be finite"},
      {"rbf.widths.3=nan", "rbf.widths[3] = nan must be finite"},
      {"rbf.centres.1.0=inf", "rbf.centres[1][0] = inf must be finite"},
  };
  for (const auto& [assignment, message] : cases) {
    SCOPED_TRACE(assignment);
    Json j = base;
    ApplySetOverride(j, assignment);
    EXPECT_THAT(GainSetError(j), HasSubstr(message));
  }
  // A NaN stored directly in the JSON value is caught the same way.
  Json j = base;
  j["gains"]["alpha1"] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(GainSetError(j), HasSubstr("gains.alpha1 = nan must be finite"));
}

// ---- files -----------------------------------------------------------------------------------

class ReadJsonFileTest : public JsonFilesTest {};

// A table reference from a CSV file: read against the scenario file's directory whatever the
// working directory, written back as points, and bad rows named by line.
TEST_F(ReadJsonFileTest, TableReferenceFileResolvesAgainstTheScenarioFile) {
  fs::create_directories(tmp_ / "sub");
  Spit(tmp_ / "sub" / "ref.csv", "t,x\n0,0\n0.5,1\n2,1\n");
  Spit(tmp_ / "sub" / "s.json",
       R"({"duration": 2, "reference": {"type": "table", "file": "ref.csv"}})");
  const Scenario s = LoadScenario((tmp_ / "sub" / "s.json").string());
  ASSERT_EQ(s.reference.points.size(), 3u);
  EXPECT_EQ(s.reference.points[1][0], 0.5);
  EXPECT_EQ(s.reference.Eval(0.25).r, 0.5);
  const Json j = ScenarioToJson(s);
  EXPECT_FALSE(j["reference"].contains("file"));
  EXPECT_EQ(j["reference"]["points"].dump(), "[[0.0,0.0],[0.5,1.0],[2.0,1.0]]");

  Spit(tmp_ / "sub" / "bad.csv", "t,x\n0,0\n0.5,one\n");
  Spit(tmp_ / "sub" / "b.json",
       R"({"duration": 2, "reference": {"type": "table", "file": "bad.csv"}})");
  EXPECT_THAT(InputErrorOf([&] { LoadScenario((tmp_ / "sub" / "b.json").string()); }),
              HasSubstr((tmp_ / "sub" / "bad.csv").string() +
                        " line 3: a row of a reference table is two numbers \"t,x\""));
  Spit(tmp_ / "sub" / "m.json",
       R"({"duration": 2, "reference": {"type": "table", "file": "missing.csv"}})");
  EXPECT_THAT(
      InputErrorOf([&] { LoadScenario((tmp_ / "sub" / "m.json").string()); }),
      HasSubstr("scenario.reference.file: cannot open " + (tmp_ / "sub" / "missing.csv").string()));
}

TEST_F(ReadJsonFileTest, ParsesAFileKeepingKeyOrder) {
  const fs::path p = tmp_ / "gains.json";
  Spit(p, R"({"controller": "NTSM", "gains": {"w": 500, "beta": 2}})");
  const Json j = ReadJsonFile(p.string());
  EXPECT_EQ(j.dump(), R"({"controller":"NTSM","gains":{"w":500,"beta":2}})");
  const ControllerConfig c = GainSetFromJson(j);
  EXPECT_EQ(c.reaching.w, 500.0);
  EXPECT_EQ(c.surface.beta, 2.0);
}

TEST_F(ReadJsonFileTest, ReportsMalformedJsonWithThePath) {
  const fs::path p = tmp_ / "bad.json";
  Spit(p, "{\"controller\": \"NTSM\",\n \"gains\": {\"w\": }\n}");
  const std::string msg = InputErrorOf([&] { ReadJsonFile(p.string()); });
  // The message names the field the parser was reading, and the line.
  EXPECT_THAT(msg, StartsWith(p.string() + ": malformed JSON at gains.w: "));
  EXPECT_THAT(msg, HasSubstr("line 2"));
  EXPECT_THAT(msg, Not(HasSubstr("[json.exception")));

  Spit(p, "");
  EXPECT_THAT(InputErrorOf([&] { ReadJsonFile(p.string()); }),
              StartsWith(p.string() + ": malformed JSON: "));
  // A number a double cannot hold is a parse error; it names its field, array indices included.
  Spit(p, "{\"a\": 1e999}");
  EXPECT_THAT(InputErrorOf([&] { ReadJsonFile(p.string()); }),
              StartsWith(p.string() + ": malformed JSON at a: number overflow"));
  Spit(p, "{\"rbf\": {\"centres\": [[1, 2], [3, -1e400]]}}");
  EXPECT_THAT(InputErrorOf([&] { ReadJsonFile(p.string()); }),
              StartsWith(p.string() + ": malformed JSON at rbf.centres[1][1]: number overflow"));
}

// The reader builds the document itself (appending keys without a lookup, ParseJsonText): the
// same document as nlohmann's parser, key order, value types and nesting included, and an object
// of many keys reads whole.
TEST_F(ReadJsonFileTest, BuildsTheSameDocumentAsNlohmannsParser) {
  const std::string text = R"({"z": 1, "a": -2, "u": 18446744073709551615, "f": 0.1,
    "s": "x\u00e9\"", "t": true, "n": null, "e": [], "o": {},
    "deep": [[1, {"b": [2.5e-300, "c"], "a": false}], {"k": {"j": [null]}}]})";
  const fs::path p = tmp_ / "doc.json";
  Spit(p, text);
  const Json got = ReadJsonFile(p.string()), want = Json::parse(text);
  EXPECT_EQ(got, want);
  EXPECT_EQ(got.dump(), want.dump());  // the same order of keys
  EXPECT_TRUE(got["u"].is_number_unsigned());
  EXPECT_TRUE(got["a"].is_number_integer());
  EXPECT_TRUE(got["f"].is_number_float());
  std::string many = "{";
  for (int i = 0; i < 50000; ++i)
    many += (i ? ", \"p" : "\"p") + std::to_string(i) + "\": " + std::to_string(i);
  Spit(p, many + "}");
  const Json big = ReadJsonFile(p.string());
  ASSERT_EQ(big.size(), 50000u);
  EXPECT_EQ(big.begin().key(), "p0");
  EXPECT_EQ(big["p49999"], 49999);
  Spit(p, many + ", \"p123\": 0}");
  EXPECT_EQ(InputErrorOf([&] { ReadJsonFile(p.string()); }), p.string() + ": duplicate key p123");
}

// A key given twice in one object is refused with its path (nlohmann would keep the last), and
// nothing may follow the document: garbage, or a NUL (which nlohmann's lexer takes for the end).
TEST_F(ReadJsonFileTest, RejectsDuplicateKeysAndTrailingBytes) {
  const fs::path p = tmp_ / "gains.json";
  Spit(p, R"({"controller": "NTSM", "gains": {"k3": 1, "w": 500, "k3": 2}})");
  EXPECT_EQ(InputErrorOf([&] { ReadJsonFile(p.string()); }),
            p.string() + ": duplicate key gains.k3");
  Spit(p, R"({"a": [{"x": 1}, {"y": 2, "x": 3, "y": 4}]})");
  EXPECT_EQ(InputErrorOf([&] { ReadJsonFile(p.string()); }), p.string() + ": duplicate key a[1].y");
  Spit(p, R"({"controller": "NTSM", "controller": "NTSM"})");
  EXPECT_EQ(InputErrorOf([&] { ReadJsonFile(p.string()); }),
            p.string() + ": duplicate key controller");
  // The same key in different objects is fine.
  Spit(p, R"({"a": {"x": 1}, "b": {"x": 2}, "c": [{"x": 3}, {"x": 4}]})");
  EXPECT_NO_THROW(ReadJsonFile(p.string()));

  Spit(p, std::string("{\"a\": 1}\0garbage", 17));
  EXPECT_EQ(InputErrorOf([&] { ReadJsonFile(p.string()); }),
            p.string() + ": a NUL byte at offset 8 (JSON text holds none)");
  Spit(p, "{\"a\": 1} {\"b\": 2}");
  EXPECT_THAT(InputErrorOf([&] { ReadJsonFile(p.string()); }),
              StartsWith(p.string() + ": malformed JSON: "));
  Spit(p, "{\"a\": 1}\n\t \n");  // trailing white space is fine
  EXPECT_NO_THROW(ReadJsonFile(p.string()));
}

// Names are bounded and messages quote at most an excerpt of what they name.
TEST_F(ReadJsonFileTest, NamesAreBoundedAndMessagesQuoteAnExcerpt) {
  Json s = {{"name", std::string(256, 'n')}};
  EXPECT_EQ(ScenarioFromJson(s).name.size(), 256u);
  s["name"] = std::string(8 << 20, 'n');  // 8 MB
  const std::string msg = InputErrorOf([&] { ScenarioFromJson(s); });
  EXPECT_THAT(msg, StartsWith("scenario.name is 8388608 bytes long, a name is at most 256 (\"nnn"));
  EXPECT_THAT(msg, EndsWith("...\")"));
  EXPECT_LT(msg.size(), 200u);
  // An unknown key of 1 MB, and a malformed document with a 1 MB key.
  Json k = {{std::string(1 << 20, 'k'), 1}};
  EXPECT_LT(InputErrorOf([&] { ScenarioFromJson(k); }).size(), 2000u);
  const fs::path p = tmp_ / "long.json";
  Spit(p, "{\"" + std::string(1 << 20, 'k') + "\": }");
  const std::string parse = InputErrorOf([&] { ReadJsonFile(p.string()); });
  EXPECT_THAT(parse, HasSubstr(": malformed JSON at kkk"));
  EXPECT_LT(parse.size(), 600u) << parse.size();
  Spit(p, "{\"a\": \"" + std::string(1 << 20, 'v') + "}");  // an unterminated string
  EXPECT_LT(InputErrorOf([&] { ReadJsonFile(p.string()); }).size(), 600u);
}

TEST_F(ReadJsonFileTest, RejectsDeepNestingBeforeParsing) {
  const fs::path p = tmp_ / "deep.json";
  // 10^6 nested arrays would overflow the stack of anything recursive that touched them.
  Spit(p, "{\"tuning\": " + std::string(1000000, '[') + std::string(1000000, ']') + "}");
  EXPECT_EQ(InputErrorOf([&] { ReadJsonFile(p.string()); }),
            p.string() + ": JSON nested deeper than 64 levels");
  // Brackets inside strings do not count; exactly the limit is fine.
  Spit(p, "{\"a\": \"[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[\"}");
  EXPECT_NO_THROW(ReadJsonFile(p.string()));
  Spit(p, std::string(64, '[') + std::string(64, ']'));
  EXPECT_NO_THROW(ReadJsonFile(p.string()));
  Spit(p, std::string(65, '[') + std::string(65, ']'));
  EXPECT_THAT(InputErrorOf([&] { ReadJsonFile(p.string()); }), HasSubstr("deeper than 64"));
}

TEST_F(ReadJsonFileTest, ReadsOnlyRegularFilesOfBoundedSize) {
  EXPECT_EQ(InputErrorOf([&] { ReadJsonFile("/dev/zero"); }),
            "cannot read /dev/zero: not a regular file");
  const fs::path fifo = tmp_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Opened without blocking and refused: a FIFO would otherwise wait for a writer forever.
  EXPECT_EQ(InputErrorOf([&] { ReadJsonFile(fifo.string()); }),
            "cannot read " + fifo.string() + ": not a regular file");
  const fs::path big = tmp_ / "big.json";
  {
    std::ofstream out(big);
    out << "[" << std::string(kMaxInputFileBytes, ' ') << "]";
  }
  EXPECT_THAT(InputErrorOf([&] { ReadJsonFile(big.string()); }),
              HasSubstr("exceeds the 16777216-byte limit of an input file"));
}

TEST_F(ReadJsonFileTest, ReportsMissingFilesAndDirectories) {
  const fs::path missing = tmp_ / "nope.json";
  EXPECT_EQ(InputErrorOf([&] { ReadJsonFile(missing.string()); }),
            "cannot open " + missing.string() + ": No such file or directory");
  EXPECT_EQ(InputErrorOf([&] { ReadJsonFile(tmp_.string()); }),
            "cannot read " + tmp_.string() + ": Is a directory");
}

// ---- scenarios -------------------------------------------------------------------------------

TEST(ScenarioJson, RoundTripsBuiltinsBitExactly) {
  for (const std::string& name : BuiltinScenarioNames()) {
    SCOPED_TRACE(name);
    const Scenario s = BuiltinScenario(name);
    const Json j = ScenarioToJson(s);
    ExpectSameScenario(ScenarioFromJson(j), s);
    const std::string text = j.dump(2);
    ExpectSameScenario(ScenarioFromJson(Json::parse(text)), s);
    EXPECT_EQ(ScenarioToJson(ScenarioFromJson(Json::parse(text))).dump(2), text);
  }
  const Json j42 = ScenarioToJson(BuiltinScenario("paper-4.2"));
  EXPECT_EQ(j42["reference"], Json::parse(R"({"type": "paper-eq58"})"));
  EXPECT_EQ(j42["noise"]["eta"].get<double>(), 1e-4);
  EXPECT_EQ(j42["plant"]["type"], "inverted_pendulum");
  EXPECT_EQ(j42["x0"][0].get<double>(), std::numbers::pi / 60.0);
}

TEST(ScenarioJson, RoundTripsAwkwardValues) {
  Scenario s = BuiltinScenario("paper-4.1");
  s.name = "awkward";
  std::get<InvertedPendulum::Params>(s.plant).mp = 0.1 + 0.2;
  std::get<InvertedPendulum::Params>(s.plant).l = 27.0 / 19.0;
  s.disturbance.offset = -0.0;
  s.disturbance.omega = 1e-300;
  s.x0 = {std::numbers::pi / 3.0, -1e300};
  s.duration = 3.0;
  s.sample_time = 0.1;
  s.reference.value = 1.0 / 3.0;
  s.noise_eta = 0.7 * 0.1;
  s.noise_seed = std::numeric_limits<std::uint64_t>::max();
  s.metrics.t0 = 0.1 + 0.2;
  s.metrics.arrival_band = 5e-324;
  std::string err;
  ASSERT_TRUE(s.IsValid(&err)) << err;
  const std::string text = ScenarioToJson(s).dump();
  const Scenario back = ScenarioFromJson(Json::parse(text));
  ExpectSameScenario(back, s);
  EXPECT_EQ(back.noise_seed, 18446744073709551615ull);
  EXPECT_EQ(ScenarioToJson(back).dump(), text);
}

TEST(ScenarioJson, MissingKeysTakePaper41Values) {
  Scenario expected = BuiltinScenario("paper-4.1");
  expected.name = "custom";
  ExpectSameScenario(ScenarioFromJson(Json::object()), expected);

  const Scenario s = ScenarioFromJson(Json::parse(R"({
      "name": "short", "duration": 4, "plant": {"mp": 0.2},
      "reference": {"type": "paper-eq58"}, "noise": {"seed": 42}})"));
  expected.name = "short";
  expected.duration = 4.0;
  std::get<InvertedPendulum::Params>(expected.plant).mp = 0.2;
  expected.reference = ReferenceSpec{};
  expected.reference.kind = ReferenceKind::kPaperEq58;
  expected.noise_seed = 42;
  ExpectSameScenario(s, expected);

  EXPECT_EQ(ScenarioFromJson(Json::parse(R"({"reference": {"value": 0.25}})")).reference.value,
            0.25);
}

TEST(ScenarioJson, EveryReferenceKindRoundTripsBitExactly) {
  const std::vector<std::string> refs = {
      R"({"type": "constant", "value": 0.1})",
      R"({"type": "paper-eq58"})",
      R"({"type": "step", "value": -0.25, "time": 0.3, "size": 0.1})",
      R"({"type": "ramp", "time": 1, "slope": 0.7})",
      R"({"type": "sine", "value": 0.5, "sines": [{"amplitude": 0.3, "frequency": 0.5},
          {"amplitude": 1e-3, "frequency": 12.5, "phase": -1.0471975511965976}]})",
      R"({"type": "table", "points": [[0, 0], [0.1, 0.30000000000000004], [2, -1]]})",
      R"js({"type": "expression", "expression": "0.1*sin(t)", "dot": "0.1*cos(t)"})js"};
  std::vector<ReferenceKind> seen;
  for (const std::string& ref : refs) {
    SCOPED_TRACE(ref);
    const Scenario s =
        ScenarioFromJson(Json::parse(R"({"duration": 2, "reference": )" + ref + "}"));
    seen.push_back(s.reference.kind);
    const std::string text = ScenarioToJson(s).dump();
    const Scenario back = ScenarioFromJson(Json::parse(text));
    ExpectSameScenario(back, s);
    EXPECT_EQ(ScenarioToJson(back).dump(), text);
    // Only the keys the kind uses are written.
    const Json written = Json::parse(text);  // alive for the loop (items() holds a reference)
    for (const auto& item : written["reference"].items()) {
      if (item.key() != "type") {
        EXPECT_TRUE(ReferenceKeyApplies(item.key(), s.reference.kind)) << item.key();
      }
    }
  }
  for (const auto& n : kReferenceKindNames)
    EXPECT_NE(std::find(seen.begin(), seen.end(), n.value), seen.end()) << n.name;
  const Scenario sine = ScenarioFromJson(Json::parse(
      R"({"reference": {"type": "sine", "sines": [{"amplitude": 2, "frequency": 1}]}})"));
  EXPECT_EQ(sine.reference.sines.at(0).phase, 0.0);  // a missing phase is 0
  EXPECT_EQ(sine.reference.value, 0.0);
}

TEST(ScenarioJson, ReferenceKeysApplyToTheirKindsOnly) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"reference": {"type": "square"}})",
       "scenario.reference.type = \"square\" is not one of: constant, paper-eq58, step, ramp, "
       "sine, table"},
      {R"({"reference": {"type": "step", "slope": 1, "size": 1}})",
       "scenario.reference.slope does not apply to reference type step"},
      {R"({"reference": {"type": "table", "value": 1, "points": [[0, 1]]}})",
       "scenario.reference.value does not apply to reference type table"},
      {R"({"reference": {"type": "step"}})",
       "scenario.reference.size is missing (a step reference needs it)"},
      {R"({"reference": {"type": "ramp"}})",
       "scenario.reference.slope is missing (a ramp reference needs it)"},
      {R"({"reference": {"type": "sine"}})",
       "scenario.reference.sines is missing (a sine reference needs it)"},
      {R"({"reference": {"type": "sine", "sines": []}})",
       "scenario.reference.sines is empty: a sine reference needs one term"},
      {R"({"reference": {"type": "sine", "sines": [{"amplitude": 1}]}})",
       "scenario.reference.sines[0].frequency is missing (Hz)"},
      {R"({"reference": {"type": "sine", "sines": [{"amplitude": 1, "frequency": -2}]}})",
       "scenario.reference.sines[0].frequency = -2 violates"},
      {R"({"reference": {"type": "sine", "sines": [{"amplitude": 1, "frequency": 2, "f": 1}]}})",
       "scenario.reference.sines[0].f is not a known key"},
      {R"({"reference": {"type": "table"}})",
       "scenario.reference: a table reference takes points or file, exactly one of them"},
      {R"({"reference": {"type": "table", "points": [[0, 1]], "file": "t.csv"}})",
       "scenario.reference: a table reference takes points or file, exactly one of them"},
      {R"({"reference": {"type": "table", "points": [[1, 0], [0, 1]]}})",
       "scenario.reference.points[1][0] = 0 violates strictly increasing time"},
      {R"({"reference": {"type": "table", "points": [[0, 1, 2]]}})",
       "scenario.reference.points[0] must be an array of 2 numbers, got an array of 3"},
      {R"({"reference": {"type": "table", "points": 3}})",
       "scenario.reference.points must be an array, got number"},
      {R"({"reference": {"type": "step", "size": 1, "time": -0.5}})",
       "scenario.reference.time = -0.5 violates reference.time >= 0"},
  };
  for (const auto& [text, message] : cases) {
    SCOPED_TRACE(text);
    EXPECT_THAT(ScenarioError(text), HasSubstr(message));
  }
}

TEST(ScenarioJson, RejectsBadInputNamingTheField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"("paper-4.1")", "scenario must be a JSON object, got string"},
      {R"({"sample_time": 0})", "scenario.sample_time = 0 violates"},
      {R"({"sample_time": -1e-3})", "scenario.sample_time = -0.001 violates"},
      {R"({"duration": 8.0005})", "scenario.duration = 8.0005 violates duration must be a whole"},
      {R"({"duration": 0.0005})", "scenario.sample_time = 0.001 violates sample_time <= duration"},
      {R"({"reference": {"type": 3}})", "scenario.reference.type must be a string, got number"},
      {R"({"reference": {"type": "paper-eq58", "value": 1}})",
       "scenario.reference.value does not apply to reference type paper-eq58"},
      {R"({"reference": {"kind": "constant"}})", "scenario.reference.kind is not a known key"},
      {R"({"noise": {"seed": -1}})", "scenario.noise.seed = -1 must be a non-negative integer"},
      {R"({"noise": {"seed": 1.5}})", "scenario.noise.seed = 1.5 must be a non-negative integer"},
      {R"({"noise": {"seed": "7"}})",
       "scenario.noise.seed must be a non-negative integer, got string"},
      {R"({"noise": {"eta": -1e-4}})", "scenario.noise.eta = -0.0001 violates"},
      {R"({"noise": {"sigma": 1}})", "scenario.noise.sigma is not a known key (valid: eta, seed)"},
      {R"({"durations": 8})", "scenario.durations is not a known key (valid: name, plant"},
      {R"({"name": 4})", "scenario.name must be a string, got number"},
      {R"({"plant": {"type": "cart"}})",
       "scenario.plant.type = \"cart\" is not one of: inverted_pendulum"},
      {R"({"plant": {"mc": "1"}})", "scenario.plant.mc must be a number, got string"},
      {R"({"plant": {"M": 1}})", "scenario.plant.M is not a known key"},
      {R"({"plant": {"mc": -1}})", "scenario.plant.mc = -1 violates"},
      {R"({"design_model": {"l": 0}})", "scenario.design_model.l = 0 violates"},
      {R"({"design_model": {"mass": 1}})", "scenario.design_model.mass is not a known key"},
      {R"({"design_model": {"type": "cart"}})",
       "scenario.design_model.type = \"cart\" is not one of: inverted_pendulum"},
      {R"({"design_model": []})", "scenario.design_model must be an object, got array"},
      {R"({"plant": 1})", "scenario.plant must be an object, got number"},
      {R"({"disturbance": {"omega": null}})",
       "scenario.disturbance.omega must be a number, got null"},
      {R"({"x0": [0.1]})", "scenario.x0 must be an array of 2 numbers, got an array of 1"},
      {R"({"x0": {"x1": 0}})", "scenario.x0 must be an array of 2 numbers, got object"},
      {R"({"x0": [0.1, false]})", "scenario.x0[1] must be a number, got boolean"},
      {R"({"x0": [2, 0]})", "scenario.x0[0] = 2 violates |x0[0]| < pi/2"},
      {R"({"metrics": {"t0": 9}})", "scenario.metrics.t0 = 9 violates t0 < duration"},
      {R"({"metrics": {"arrival_band": 0}})", "scenario.metrics.arrival_band = 0 violates"},
  };
  for (const auto& [text, message] : cases) {
    SCOPED_TRACE(text);
    EXPECT_THAT(ScenarioError(text), HasSubstr(message));
  }

  Json j = ScenarioToJson(BuiltinScenario("paper-4.2"));
  ApplySetOverride(j, "x0.1=nan");
  EXPECT_THAT(InputErrorOf([&] { ScenarioFromJson(j); }),
              HasSubstr("scenario.x0[1] = nan must be finite"));
}

// design_model (issue 8): optional, read over the plant, written only when present, and every
// parameter is addressable by path.
TEST(ScenarioJson, DesignModelIsReadOverThePlantAndRoundTrips) {
  const Scenario s = ScenarioFromJson(Json::parse(R"({
      "plant": {"mp": 0.2}, "design_model": {"l": 0.6}})"));
  ASSERT_TRUE(s.design_model.has_value());
  const auto& dm = std::get<InvertedPendulum::Params>(*s.design_model);
  EXPECT_EQ(dm.mp, 0.2);  // from the plant
  EXPECT_EQ(dm.l, 0.6);   // its own
  EXPECT_EQ(dm.mc, 1.0);  // paper default
  EXPECT_EQ(std::get<InvertedPendulum::Params>(s.plant).l, 0.5);
  const Json j = ScenarioToJson(s);
  EXPECT_EQ(j["design_model"]["l"].get<double>(), 0.6);
  EXPECT_EQ(j["design_model"]["mp"].get<double>(), 0.2);
  ExpectSameScenario(ScenarioFromJson(j), s);

  // Absent: not written, and the design plant is the plant.
  const Scenario p = BuiltinScenario("paper-4.1");
  EXPECT_FALSE(ScenarioToJson(p).contains("design_model"));
  EXPECT_FALSE(ScenarioFromJson(ScenarioToJson(p)).design_model.has_value());
  const auto plant = p.MakePlant(), design = p.MakeDesignPlant();
  EXPECT_EQ(design->Eval(0.3, -0.7, 0.0).f, plant->Eval(0.3, -0.7, 0.0).f);
  EXPECT_EQ(design->Eval(0.3, -0.7, 0.0).b, plant->Eval(0.3, -0.7, 0.0).b);
  const auto mismatched = s.MakeDesignPlant();
  EXPECT_EQ(mismatched->Eval(0.3, -0.7, 0.0).f,
            InvertedPendulum(dm).Eval(0.3, -0.7, 0.0).f);  // the design model, not the plant
  EXPECT_NE(mismatched->Eval(0.3, -0.7, 0.0).f, s.MakePlant()->Eval(0.3, -0.7, 0.0).f);

  // Every parameter can be overridden by path (the ensemble sampler's way in).
  Json o = j;
  ApplySetOverride(o, "design_model.g=9.81");
  ApplySetOverride(o, "plant.l=0.55");
  const Scenario back = ScenarioFromJson(o);
  EXPECT_EQ(std::get<InvertedPendulum::Params>(*back.design_model).g, 9.81);
  EXPECT_EQ(std::get<InvertedPendulum::Params>(back.plant).l, 0.55);
}

TEST(ScenarioJson, SeedAcceptsIntegersFromOverrides) {
  Json j = ScenarioToJson(BuiltinScenario("paper-4.2"));
  ApplySetOverride(j, "noise.seed=12345678901234567890");
  EXPECT_EQ(ScenarioFromJson(j).noise_seed, 12345678901234567890ull);
  ApplySetOverride(j, "noise.seed=7.0");
  EXPECT_EQ(ScenarioFromJson(j).noise_seed, 7u);
  ApplySetOverride(j, "noise.seed=-3");
  EXPECT_THAT(InputErrorOf([&] { ScenarioFromJson(j); }), HasSubstr("scenario.noise.seed = -3"));
}

// ---- --set overrides -------------------------------------------------------------------------

TEST(SetOverride, ParsesNumbersJsonAndStrings) {
  Json j = GainSetToJson(PaperPreset(PaperController::kRbfdospnftsm));

  ApplySetOverride(j, "gains.k3=42.5");
  EXPECT_TRUE(j["gains"]["k3"].is_number_float());
  EXPECT_EQ(j["gains"]["k3"].get<double>(), 42.5);

  ApplySetOverride(j, "gains.k4=0.30000000000000004");
  EXPECT_EQ(j["gains"]["k4"].get<double>(), 0.1 + 0.2);

  ApplySetOverride(j, "gains.c3=0x1.8p0");  // hex float via strtod
  EXPECT_EQ(j["gains"]["c3"].get<double>(), 1.5);

  ApplySetOverride(j, "gains.k=7");
  EXPECT_TRUE(j["gains"]["k"].is_number_integer());
  EXPECT_EQ(j["gains"]["k"].get<int>(), 7);

  ApplySetOverride(j, "gains.alpha1=nan");
  EXPECT_TRUE(std::isnan(j["gains"]["alpha1"].get<double>()));
  ApplySetOverride(j, "gains.alpha2=-inf");
  EXPECT_EQ(j["gains"]["alpha2"].get<double>(), -std::numeric_limits<double>::infinity());

  ApplySetOverride(j, "structure.observer=false");
  EXPECT_EQ(j["structure"]["observer"], false);

  ApplySetOverride(j, "rbf.widths=[1, 2, 3]");
  EXPECT_EQ(j["rbf"]["widths"], Json::parse("[1, 2, 3]"));
  ApplySetOverride(j, "rbf.widths.2=9.5");
  EXPECT_EQ(j["rbf"]["widths"], Json::parse("[1, 2, 9.5]"));
  ApplySetOverride(j, "rbf.centres.0.1=0.25");
  EXPECT_EQ(j["rbf"]["centres"][0], Json::parse("[-1.0, 0.25]"));

  // Strings: bare text, text that is JSON of another type, and a JSON string literal.
  ApplySetOverride(j, "reference_filter=atd");
  EXPECT_EQ(j["reference_filter"], "atd");
  ApplySetOverride(j, "observer.model=true");
  EXPECT_EQ(j["observer"]["model"], "true");
  ApplySetOverride(j, "observer.model=\"estimated\"");
  EXPECT_EQ(j["observer"]["model"], "estimated");
  ApplySetOverride(j, "controller=a=b");  // split at the first '='
  EXPECT_EQ(j["controller"], "a=b");
  ApplySetOverride(j, "gains.c2=fast");  // not a number: becomes a string, rejected on reading
  EXPECT_EQ(j["gains"]["c2"], "fast");
  ApplySetOverride(j, "gains.c2=");  // empty text is the empty string
  EXPECT_EQ(j["gains"]["c2"], "");
}

TEST(SetOverride, OverriddenGainSetReadsBack) {
  Json j = GainSetToJson(PaperPreset(PaperController::kSpnftsm));
  ApplySetOverride(j, "gains.k3=55");
  ApplySetOverride(j, "gains.c2=0.75");
  ApplySetOverride(j, "reference_filter=none");
  const ControllerConfig c = GainSetFromJson(j);
  EXPECT_EQ(c.reaching.k3, 55.0);
  EXPECT_EQ(c.reaching.c2, 0.75);
  EXPECT_EQ(c.reference_filter, ReferenceFilter::kNone);
  ApplySetOverride(j, "gains.c2=fast");
  EXPECT_THAT(GainSetError(j), HasSubstr("gains.c2 must be a number, got string"));
}

TEST(SetOverride, RejectsBadAssignmentsAndLeavesTheJsonUnchanged) {
  const Json base = GainSetToJson(PaperPreset(PaperController::kRbfdospnftsm));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"gains.k3", "--set \"gains.k3\": expected PATH=VALUE"},
      {"=5", "--set \"=5\": the path before '=' is empty"},
      {"gains.k5=1",
       "--set gains.k5: no key k5 in gains (valid: alpha1, alpha2, gamma, q_over_p, "
       "k3, k4, c2, c3, k)"},
      {"gain.k3=1", "--set gain.k3: no key gain in the top level (valid: controller, structure"},
      {"gains..k3=1", "--set gains..k3: empty path component"},
      {"gains.k3.x=1", "--set gains.k3.x: gains.k3 is a number, it has no key x"},
      {"rbf.widths.5=1", "--set rbf.widths.5: 5 is not an index of rbf.widths (size 5)"},
      {"rbf.widths.first=1", "--set rbf.widths.first: first is not an index of rbf.widths"},
      {"rbf.widths.-1=1", "--set rbf.widths.-1: -1 is not an index"},
      {"gains.k3=[1e999]", "--set gains.k3=[1e999]: cannot read the value"},
  };
  for (const auto& [assignment, message] : cases) {
    SCOPED_TRACE(assignment);
    Json j = base;
    EXPECT_THAT(InputErrorOf([&] { ApplySetOverride(j, assignment); }), HasSubstr(message));
    EXPECT_EQ(j, base);
  }
}

// ---- atomic writes ---------------------------------------------------------------------------

class AtomicWriteTest : public JsonFilesTest {};

TEST_F(AtomicWriteTest, WritesExactContentAndLeavesNoTempFile) {
  const fs::path p = tmp_ / "summary.json";
  WriteFileAtomic(p.string(), "first\n");
  EXPECT_EQ(Slurp(p), "first\n");
  std::string big(3 * 1024 * 1024 + 17, '\0');
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<char>(i * 31 + 7);
  WriteFileAtomic(p.string(), big);  // overwrites
  EXPECT_EQ(Slurp(p), big);
  WriteFileAtomic((tmp_ / "empty.txt").string(), "");
  EXPECT_EQ(fs::file_size(tmp_ / "empty.txt"), 0u);
  EXPECT_EQ(Entries(tmp_), (std::vector<std::string>{"empty.txt", "summary.json"}));
}

TEST_F(AtomicWriteTest, FailsNamingThePathAndLeavesNothingBehind) {
  // Missing parent directory: the temporary file cannot be created.
  const fs::path missing = tmp_ / "no-such-dir" / "out.json";
  const std::string msg = InputErrorOf([&] { WriteFileAtomic(missing.string(), "x"); });
  EXPECT_THAT(msg, StartsWith("cannot write " + missing.string() + ": "));
  EXPECT_THAT(msg, HasSubstr("No such file or directory"));

  // Target is a directory: the temporary is written, the rename fails, the temporary goes.
  fs::create_directory(tmp_ / "taken");
  fs::path taken = tmp_ / "taken";
  const std::string msg2 = InputErrorOf([&] { WriteFileAtomic(taken.string(), "content"); });
  EXPECT_THAT(msg2, StartsWith("cannot write " + taken.string() + ": renaming "));
  EXPECT_EQ(Entries(tmp_), (std::vector<std::string>{"taken"}));
  EXPECT_TRUE(fs::is_empty(taken));

  // Parent is a regular file.
  Spit(tmp_ / "file", "keep");
  const fs::path under_file = tmp_ / "file" / "out.json";
  EXPECT_THAT(InputErrorOf([&] { WriteFileAtomic(under_file.string(), "x"); }),
              HasSubstr("cannot write " + under_file.string() + ": cannot create temporary"));
  EXPECT_EQ(Slurp(tmp_ / "file"), "keep");
  EXPECT_EQ(Entries(tmp_), (std::vector<std::string>{"file", "taken"}));
}

// ---- output directories ----------------------------------------------------------------------

class OutputDirTest : public JsonFilesTest {};

TEST_F(OutputDirTest, CreatesNestedDirectoriesAndLeavesThemEmpty) {
  const fs::path out = tmp_ / "a" / "b" / "c";
  EnsureOutputDir(out.string());
  EXPECT_TRUE(fs::is_directory(out));
  EXPECT_TRUE(fs::is_empty(out));  // the probe file is gone
  EnsureOutputDir(out.string());   // existing directory is fine
  EXPECT_TRUE(fs::is_empty(out));
}

TEST_F(OutputDirTest, FailsClearlyUnderARegularFile) {
  Spit(tmp_ / "file", "keep");
  const fs::path under = tmp_ / "file" / "x";
  EXPECT_EQ(InputErrorOf([&] { EnsureOutputDir(under.string()); }),
            "cannot write to output directory " + under.string() + ": Not a directory");
  const std::string msg = InputErrorOf([&] { EnsureOutputDir((tmp_ / "file").string()); });
  EXPECT_THAT(msg,
              StartsWith("cannot write to output directory " + (tmp_ / "file").string() + ": "));
  EXPECT_EQ(Slurp(tmp_ / "file"), "keep");
  EXPECT_EQ(Entries(tmp_), (std::vector<std::string>{"file"}));

  if (fs::is_regular_file("/etc/passwd")) {  // never create directories under /etc by accident
    EXPECT_EQ(InputErrorOf([] { EnsureOutputDir("/etc/passwd/x"); }),
              "cannot write to output directory /etc/passwd/x: Not a directory");
  }
  EXPECT_THAT(InputErrorOf([] { EnsureOutputDir(""); }),
              HasSubstr("cannot write to output directory"));
}

}  // namespace
}  // namespace smctune
