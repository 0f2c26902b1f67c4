// The parameter table (core/parameters.hpp) drives every reader, writer and validator of gains:
// these tests walk it entry by entry, so a new row is covered without a new test.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/controller.hpp"
#include "core/math.hpp"
#include "core/parameters.hpp"
#include "input_error_util.hpp"
#include "results/json_io.hpp"
#include "results/run_io.hpp"
#include "tuner/parameter_space.hpp"

namespace smctune {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

/// Structures that between them use every entry: RBFDOSPNFTSM with the differentiator, and
/// NTSM with the exponential law, the RBF model, the observer and the differentiator.
std::vector<ControllerConfig> Structures() {
  ControllerConfig a = PaperPreset(PaperController::kRbfdospnftsm);
  a.reference_filter = ReferenceFilter::kAtd;
  ControllerConfig b = a;
  b.surface.kind = SurfaceKind::kNtsm;
  b.reaching.kind = ReachingKind::kExponential;
  return {a, b, PaperPreset(PaperController::kNtsm), PaperPreset(PaperController::kSpnftsm)};
}

ControllerConfig UsingIt(const ParameterInfo& p) {
  for (const ControllerConfig& c : Structures())
    if (AppliesTo(p, c)) return c;
  ADD_FAILURE() << p.name << " applies to none of the test structures";
  return Structures().front();
}

/// A valid value different from c's, inside the default bounds (offset entries above their
/// other, as the tuner sets them); the first of a few fractions of the bounds that keeps every
/// rule (q_over_p must stay below a fixed gamma).
double OtherValidValue(const ParameterInfo& p, const ControllerConfig& c) {
  for (double f : {0.5, 0.25, 0.1}) {
    const double delta = p.tuning.lo + f * (p.tuning.hi - p.tuning.lo);
    const double v = p.greater_than.empty() ? delta : ParameterNamed(p.greater_than).Get(c) + delta;
    ControllerConfig t = c;
    p.Set(t, v);
    if (v != p.Get(c) && t.IsValid(nullptr)) return v;
  }
  ADD_FAILURE() << "no valid value found for " << p.name;
  return p.Get(c);
}

/// A value that breaks p's rule in c: just outside the domain, or (for a relation) equal to
/// the other value; +inf for a parameter whose only rule is finiteness.
double OutOfDomainValue(const ParameterInfo& p, const ControllerConfig& c) {
  const Domain& d = p.domain;
  if (std::isfinite(d.lo)) return d.lo_closed ? d.lo - 1.0 : d.lo;
  if (std::isfinite(d.hi)) return d.hi_closed ? d.hi + 1.0 : d.hi;
  if (!p.greater_than.empty()) return ParameterNamed(p.greater_than).Get(c);
  return std::numeric_limits<double>::infinity();
}

bool PartIsValid(const ParameterInfo& p, const ControllerConfig& c, std::string* err) {
  switch (p.part) {
    case Part::kSurface:
      return c.surface.IsValid(err);
    case Part::kReachingLaw:
      return c.reaching.IsValid(err);
    case Part::kObserver:
      return c.observer.IsValid(err);
    case Part::kRbf:
      return c.rbf.IsValid(err);
    case Part::kDifferentiator:
      return c.differentiator.IsValid(err);
    case Part::kController:
      return c.IsValid(err);
  }
  return true;
}

using testing_util::MessageOf;

TEST(ParameterTable, NamesAndPathsAreUniqueAndFindable) {
  std::set<std::string> names, paths;
  for (const ParameterInfo& p : GainParameters()) {
    EXPECT_TRUE(names.insert(std::string(p.name)).second) << p.name;
    EXPECT_TRUE(paths.insert(std::string(p.path)).second) << p.path;
    EXPECT_EQ(FindParameter(p.name), &p);
    EXPECT_EQ(FindParameter(p.path), &p);
    EXPECT_EQ(std::string(p.Block()) + "." + std::string(p.Key()), p.path);
    EXPECT_FALSE(p.unit.empty()) << p.name;
    EXPECT_FALSE(p.meaning.empty()) << p.name;
    if (!p.greater_than.empty()) {
      EXPECT_NE(FindParameter(p.greater_than), nullptr) << p.name;
    }
  }
  EXPECT_EQ(FindParameter("gains.k9"), nullptr);
}

TEST(ParameterTable, EveryEntryIsWrittenAndReadBack) {
  for (const ParameterInfo& p : GainParameters()) {
    SCOPED_TRACE(std::string(p.path));
    ControllerConfig c = UsingIt(p);
    const double v = OtherValidValue(p, c);
    ASSERT_NE(v, p.Get(c));
    p.Set(c, v);
    ASSERT_TRUE(c.IsValid(nullptr));
    // Written: the value sits at its JSON path.
    const Json j = GainSetToJson(c);
    ASSERT_TRUE(j.contains(std::string(p.Block())));
    const Json& block = j[std::string(p.Block())];
    ASSERT_TRUE(block.contains(std::string(p.Key())));
    EXPECT_EQ(block[std::string(p.Key())].get<double>(), v);
    // Read: a file that gives only this value changes exactly this field.
    Json only = GainSetToJson(UsingIt(p));
    only[std::string(p.Block())][std::string(p.Key())] = v;
    const ControllerConfig back = GainSetFromJson(only);
    EXPECT_EQ(p.Get(back), v);
    for (const ParameterInfo& q : GainParameters()) {
      if (&q != &p) {
        EXPECT_EQ(q.Get(back), q.Get(UsingIt(p))) << q.path;
      }
    }
  }
}

TEST(ParameterTable, EveryEntryRejectsAnOutOfDomainValueNamingItsPath) {
  for (const ParameterInfo& p : GainParameters()) {
    SCOPED_TRACE(std::string(p.path));
    ControllerConfig c = UsingIt(p);
    const double bad = OutOfDomainValue(p, c);
    p.Set(c, bad);
    const std::string head = std::string(p.path) + " = " + FormatValue(bad);
    std::string err;
    EXPECT_FALSE(c.IsValid(&err));
    EXPECT_THAT(err, StartsWith(head));
    std::string part_err;
    EXPECT_FALSE(PartIsValid(p, c, &part_err));  // the part's own IsValid states the same rule
    EXPECT_EQ(part_err, err);
    // The reader rejects it too (a non-finite number already as a number).
    Json j = GainSetToJson(UsingIt(p));
    j[std::string(p.Block())][std::string(p.Key())] = bad;
    EXPECT_THAT(MessageOf([&] { GainSetFromJson(j); }), StartsWith(head));
    // --set reports the same.
    Json s = GainSetToJson(UsingIt(p));
    ApplyGainSetOverride(s, std::string(p.path) + "=" + FormatValue(bad));
    EXPECT_THAT(MessageOf([&] { GainSetFromJson(s); }), StartsWith(head));
  }
}

TEST(ParameterTable, AKeyTheStructureDoesNotUseIsRejectedNamingItsPath) {
  int checked = 0;
  for (const ParameterInfo& p : GainParameters()) {
    for (const ControllerConfig& c : Structures()) {
      const std::string why = WhyNotApplicable(p, c);
      if (why.empty()) continue;
      SCOPED_TRACE(std::string(p.path) + " on " + c.name);
      Json j = GainSetToJson(c);
      j[std::string(p.Block())][std::string(p.Key())] = p.Get(UsingIt(p));
      const std::string msg = MessageOf([&] { GainSetFromJson(j); });
      // A block the structure does not use is named as a block, a key of a used block by path.
      EXPECT_TRUE(msg == std::string(p.path) + " does not apply " + why ||
                  msg == std::string(p.Block()) + " does not apply " + why)
          << msg;
      Json s = GainSetToJson(c);
      EXPECT_EQ(
          MessageOf([&] { ApplyGainSetOverride(s, std::string(p.path) + "=1"); }),
          "--set " + std::string(p.path) + ": " + std::string(p.path) + " does not apply " + why);
      ++checked;
    }
  }
  EXPECT_GT(checked, 20);
}

TEST(ParameterTable, EveryEntryIsTunableWithItsDefaultBounds) {
  for (const ParameterInfo& p : GainParameters()) {
    SCOPED_TRACE(std::string(p.path));
    const ControllerConfig c = UsingIt(p);
    const std::vector<std::string> names = ParameterSpace::ApplicableNames(c);
    EXPECT_NE(std::find(names.begin(), names.end(), std::string(p.name)), names.end());
    EXPECT_EQ(ParameterSpace::Canonical(std::string(p.path)), p.name);
    const FreeParameter f = ParameterSpace::DefaultBounds(std::string(p.path));
    EXPECT_EQ(f.lo, p.tuning.lo);
    EXPECT_EQ(f.hi, p.tuning.hi);
    EXPECT_EQ(f.scale, p.tuning.scale);
    const ParameterSpace space(c, {f});
    ASSERT_EQ(space.dim(), 1u);
    EXPECT_EQ(space.parameters()[0].name, p.name);
    const double base = p.greater_than.empty() ? 0.0 : ParameterNamed(p.greater_than).Get(c);
    const ControllerConfig lo = space.Decode({0.0}), hi = space.Decode({1.0});
    EXPECT_DOUBLE_EQ(p.Get(lo), base + p.tuning.lo);
    EXPECT_DOUBLE_EQ(p.Get(hi), base + p.tuning.hi);
    EXPECT_TRUE(lo.IsValid(nullptr));
    EXPECT_TRUE(hi.IsValid(nullptr));
    // Bounds reaching outside the domain are refused, naming the parameter and the rule.
    const Domain d = p.greater_than.empty() ? p.domain : Domain::Positive();
    if (std::isfinite(d.lo)) {
      const double out = d.lo_closed ? d.lo - 1.0 : d.lo;
      FreeParameter g = f;
      g.lo = out;
      g.scale = out > 0.0 ? g.scale : Scale::kLinear;
      const std::string msg = MessageOf([&] { ParameterSpace(c, {g}); });
      EXPECT_THAT(msg, HasSubstr("bounds of " + std::string(p.name)));
      EXPECT_THAT(msg, HasSubstr("violates"));
    }
  }
}

TEST(ParameterTable, DefaultFreeSetIsTheMarkedEntries) {
  const ControllerConfig c = PaperPreset(PaperController::kRbfdospnftsm);
  EXPECT_EQ(ParameterSpace::DefaultFree(c),
            (std::vector<std::string>{"alpha1", "alpha2", "k3", "k4", "c2", "c3", "k", "observer.R",
                                      "observer.a1", "observer.a2", "observer.b1", "observer.b2"}));
  EXPECT_EQ(ParameterSpace::DefaultFree(PaperPreset(PaperController::kNtsm)),
            (std::vector<std::string>{"beta", "w", "rho"}));
}

TEST(ParameterTable, GammaFollowsAFreeQOverPWhenItIsFixed) {
  const ControllerConfig c = PaperPreset(PaperController::kSpnftsm);  // gamma - q/p = 6/19
  const ParameterSpace space(c, {ParameterSpace::DefaultBounds("q_over_p")});
  const ControllerConfig hi = space.Decode({1.0});
  EXPECT_DOUBLE_EQ(hi.surface.q_over_p, 1.98);
  EXPECT_DOUBLE_EQ(hi.surface.gamma, 1.98 + (c.surface.gamma - c.surface.q_over_p));
  EXPECT_TRUE(hi.IsValid(nullptr));
}

TEST(ParameterTable, RuleTextsReadAsTheMessagesDo) {
  EXPECT_EQ(ParameterNamed("c2").RuleText(), "0 < c2 < 1");
  EXPECT_EQ(ParameterNamed("c3").RuleText(), "c3 > 1");
  EXPECT_EQ(ParameterNamed("r1").RuleText(), "r1 >= 0");
  EXPECT_EQ(ParameterNamed("q_over_p").RuleText(), "1 < q_over_p < 2");
  EXPECT_EQ(ParameterNamed("gamma").RuleText(), "gamma > q_over_p");
  EXPECT_EQ(ParameterNamed("w0").RuleText(), "finite");
  ControllerConfig c = PaperPreset(PaperController::kSpnftsm);
  c.surface.gamma = c.surface.q_over_p;
  std::string err;
  EXPECT_FALSE(c.IsValid(&err));
  EXPECT_EQ(err, "gains.gamma = " + FormatValue(c.surface.gamma) +
                     " violates gamma > q_over_p (= " + FormatValue(c.surface.q_over_p) + ")");
}

TEST(ParameterTable, CommittedGainFilesAreWrittenBackKeyForKey) {
  // results/gains/ was written by the hand-coded writer this table replaced: the table's
  // writer must give back the same keys in the same order with the same values.
  int files = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(SMCTUNE_SOURCE_DIR) + "/results/gains")) {
    SCOPED_TRACE(entry.path().string());
    Json j = ReadJsonFile(entry.path().string());
    j.erase(kGainSetAnnotationKey);
    EXPECT_EQ(GainSetToJson(GainSetFromJson(j)).dump(2), j.dump(2));
    ++files;
  }
  EXPECT_GE(files, 4);
}

TEST(ParameterDocs, CommittedFileMatchesTheTable) {
  const std::string path = std::string(SMCTUNE_SOURCE_DIR) + "/docs/parameters.md";
  std::ifstream in(path);
  ASSERT_TRUE(in) << "cannot open " << path;
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), ParametersMarkdown())
      << "docs/parameters.md is stale: run `build/cli/smctune params --markdown > "
         "docs/parameters.md`";
}

}  // namespace
}  // namespace smctune
