// `smctune simulate --plots`: the run's standard figures in the scenario's own units.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "cli_test_util.hpp"
#include "results/plots.hpp"

namespace smctune {
namespace {

namespace fs = std::filesystem;
using cli_test::CmdResult;
using cli_test::Slurp;
using cli_test::Smctune;
using ::testing::HasSubstr;

class SimulatePlots : public cli_test::TempDirTest {
 protected:
  SimulatePlots() : TempDirTest("smctune_simplots_") {}
};

// A metres-and-newtons plant: every figure script and the data file are written (and rendered
// where gnuplot is installed), their axes in the scenario's units; the observer's figure comes
// with a controller that has one.
TEST_F(SimulatePlots, DrawsTheRunInItsUnits) {
  const std::string sc =
      std::string(SMCTUNE_SOURCE_DIR) + "/examples/plants/mass-spring-scenario.json";
  const fs::path out = tmp_ / "s";
  const CmdResult r = Smctune(
      "simulate --controller RBFDOSPNFTSM --scenario " + sc + " --out " + out.string() + " --plots",
      tmp_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("and 6 figure script(s) in " + out.string() + "/plots"));
  for (const char* kind : {"angle", "rate", "s", "u", "phase", "dhat"})
    EXPECT_TRUE(fs::exists(out / "plots" / (std::string("run_") + kind + ".gp"))) << kind;
  EXPECT_THAT(Slurp(out / "plots" / "run_angle.gp"), HasSubstr("(m)"));
  EXPECT_THAT(Slurp(out / "plots" / "run_u.gp"), HasSubstr("(N)"));
  EXPECT_THAT(Slurp(out / "plots" / "run.dat"), HasSubstr("x1[m]"));
  if (GnuplotOnPath()) EXPECT_TRUE(fs::exists(out / "plots" / "run_angle.png"));
  // Without an observer there is no d_hat to draw.
  const CmdResult n = Smctune("simulate --controller SPNFTSM --scenario " + sc + " --out " +
                                  (tmp_ / "n").string() + " --plots",
                              tmp_);
  ASSERT_EQ(n.code, 0) << n.err;
  EXPECT_FALSE(fs::exists(tmp_ / "n" / "plots" / "run_dhat.gp"));
  EXPECT_TRUE(fs::exists(tmp_ / "n" / "plots" / "run_angle.gp"));
}

}  // namespace
}  // namespace smctune
