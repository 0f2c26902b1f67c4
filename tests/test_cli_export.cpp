// `smctune export`, `--realisation` and `compare --realisation` through the executable (the
// generator and the replay are tested in test_results_c_export.cpp, bad input in
// test_cli_bad_inputs.cpp).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli_test_util.hpp"
#include "results/json_io.hpp"

namespace smctune {
namespace {

namespace fs = std::filesystem;
using cli_test::CmdResult;
using cli_test::Smctune;
using ::testing::HasSubstr;

class CliExport : public cli_test::TempDirTest {
 protected:
  CliExport() : TempDirTest("smctune_export_") {}
  std::string Gains() const {
    return std::string(SMCTUNE_SOURCE_DIR) + "/results/gains/rbfdospnftsm-paper-4.2-atd.json";
  }
};

TEST_F(CliExport, WritesTheFourFilesWithThePrefixAndNotesTheRealisation) {
  const CmdResult r = Smctune("export --gains " + Gains() + " --scenario paper-4.2 --out " +
                                  (tmp_ / "c").string() + " --prefix pend --real float",
                              tmp_);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"pend.h", "pend.c", "README.md", "replay.c"})
    EXPECT_TRUE(fs::exists(tmp_ / "c" / f)) << f;
  EXPECT_FALSE(fs::exists(tmp_ / "c.partial"));
  EXPECT_THAT(r.out, HasSubstr("tuned on the continuous realisation"));
  const std::string h = cli_test::Slurp(tmp_ / "c" / "pend.h");
  EXPECT_THAT(h, HasSubstr("#define pend_SAMPLE_TIME 0.001f"));
  EXPECT_THAT(h, HasSubstr("float pend_step(pend_state *s, float x1, float x2, float r);"));
  EXPECT_THAT(h, HasSubstr("gain_set_fnv1a64"));
  const std::string c = cli_test::Slurp(tmp_ / "c" / "pend.c");
  EXPECT_THAT(c, HasSubstr("static const float observer_R = "));
  EXPECT_THAT(c, ::testing::Not(HasSubstr("double")));
}

TEST_F(CliExport, RealisationFlagReachesTheSummaryAndCompareShowsBoth) {
  const CmdResult s = Smctune(
      "simulate --controller spnftsm --realisation discrete --duration 1 "
      "--out " +
          (tmp_ / "s").string(),
      tmp_);
  ASSERT_EQ(s.code, 0) << s.err;
  const Json j = ReadJsonFile((tmp_ / "s" / "summary.json").string());
  EXPECT_EQ(j["gain_set"]["realisation"], "discrete");
  const CmdResult c =
      Smctune("compare --gains " + Gains() + " --scenario paper-4.1 --realisation --out " +
                  (tmp_ / "cmp").string(),
              tmp_);
  ASSERT_EQ(c.code, 0) << c.err;
  const Json cmp = ReadJsonFile((tmp_ / "cmp" / "comparison.json").string());
  ASSERT_EQ(cmp["sets"].size(), 4u);  // paper, its twin, the set, its twin
  EXPECT_EQ(cmp["sets"][0]["realisation"], "continuous");
  EXPECT_EQ(cmp["sets"][1]["id"], "paper-discrete");
  EXPECT_EQ(cmp["sets"][1]["realisation"], "discrete");
  EXPECT_EQ(cmp["sets"][3]["realisation"], "discrete");
  EXPECT_THAT(cli_test::Slurp(tmp_ / "cmp" / "report.md"), HasSubstr("| realisation |"));
}

}  // namespace
}  // namespace smctune
