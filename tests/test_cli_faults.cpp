// The fault campaign of the study store, end to end on the smctune executable: kill -9 at
// seeded random points of a tune (between evaluations and inside a store flush), then resume;
// the result must be the uninterrupted run's, or the run must have ended with exit 2 and a
// line. The fixed cases (each signal, a write failure, damaged stores, a live folder, hostile
// names) are in test_cli.cpp and test_tuner_study_store.cpp; this campaign draws its points.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "cli_test_util.hpp"
#include "core/math.hpp"
#include "results/json_io.hpp"

namespace smctune {
namespace {

namespace fs = std::filesystem;
using cli_test::CmdResult;
using cli_test::Smctune;
using ::testing::HasSubstr;

class FaultCampaign : public cli_test::TempDirTest {
 protected:
  FaultCampaign() : TempDirTest("smctune_faults_") {}
};

// gains.json without its provenance block (wall times, thread count, resumed evaluations).
std::string WithoutProvenance(const fs::path& p) {
  Json j = ReadJsonFile(p.string());
  j["tuning"].erase("provenance");
  return j.dump();
}

// Eight kill points drawn from a fixed seed over the run's 120 evaluations, half of them inside
// a store flush: every killed run leaves no DIR, and its resume gives the uninterrupted gains.
TEST_F(FaultCampaign, SeededKillsAnywhereResumeToTheUninterruptedResult) {
  Write("s.json", R"({"name": "short-4.1", "duration": 1.0})");
  const std::string common = "tune --scenario " + (tmp_ / "s.json").string() +
                             " --free alpha1,k3,k4 --budget 120 --seed 5 --starts 2"
                             " --algorithm GN_CRS2_LM,LN_BOBYQA --threads 2 --out ";
  ASSERT_EQ(Smctune(common + (tmp_ / "ref").string(), tmp_).code, 0);
  const std::string ref = WithoutProvenance(tmp_ / "ref" / "gains.json");
  SplitMix64 draws(20261225);  // the campaign's seed
  for (int i = 0; i < 8; ++i) {
    const long at = 1 + static_cast<long>(draws.Next() % 119);
    const std::string hook = "KILL:" + std::to_string(at) + (i % 2 ? ":flush" : "");
    SCOPED_TRACE(hook);
    const fs::path dir = tmp_ / ("k" + std::to_string(i));
    const CmdResult r =
        Smctune(common + dir.string(), tmp_, "SMCTUNE_TEST_INTERRUPT=" + hook + " ");
    ASSERT_NE(r.code, 0) << "the kill point was not reached";
    EXPECT_FALSE(fs::exists(dir));  // nothing half-written where the result goes
    const CmdResult res = Smctune("tune --resume " + dir.string(), tmp_);
    ASSERT_EQ(res.code, 0) << res.err;
    EXPECT_THAT(res.err, HasSubstr("stored evaluations"));
    EXPECT_EQ(WithoutProvenance(dir / "gains.json"), ref);
    EXPECT_FALSE(fs::exists(dir.string() + ".partial"));
  }
}

}  // namespace
}  // namespace smctune
