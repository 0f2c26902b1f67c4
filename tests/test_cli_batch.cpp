// End-to-end: `tune --batch-threads` (the threads that run the (candidate, scenario)
// simulations of each evaluation and each pagmo generation) and `--lanes on` (those
// simulations on SIMD lanes) change nothing but provenance; bad values are one-line errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include "cli/mpi.hpp"
#include "cli_test_util.hpp"
#include "core/math.hpp"
#include "objectives/evaluate.hpp"
#include "results/json_io.hpp"

namespace smctune {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using cli_test::Slurp;

class CliBatchTest : public cli_test::TempDirTest {
 protected:
  CliBatchTest() : TempDirTest("smctune_cli_batch_") {}
  void SetUp() override {
    TempDirTest::SetUp();
    Write("s41.json", R"({"name": "short-4.1", "duration": 1.0})");
    Write("s42.json",
          R"({"name": "short-4.2", "duration": 1.0, "reference": {"type": "paper-eq58"}})");
  }
  int Run(const std::string& args) {
    const cli_test::CmdResult r = cli_test::Smctune(args, tmp_);
    err_ = r.err;
    return r.code;
  }
  std::string Common() const {
    return "tune --scenario " + (tmp_ / "s41.json").string() + " --scenario " +
           (tmp_ / "s42.json").string() +
           " --free alpha1,k3,k4,k --algorithm pagmo:cmaes,LN_BOBYQA --budget 60 --seed 3"
           " --starts 1 --threads 1";
  }
  std::string err_;
};

TEST_F(CliBatchTest, GainsAndHistoryDoNotDependOnBatchThreadsOrLanes) {
  // {output folder, batch threads, --lanes}: one by one, then on the lane kernel.
  const std::vector<std::tuple<std::string, int, std::string>> runs = {
      {"1", 1, "off"}, {"2", 2, "off"}, {"3", 3, "off"}, {"1L", 1, "on"}, {"2L", 2, "on"}};
  for (const auto& [dir, t, lanes] : runs)
    ASSERT_EQ(Run(Common() + " --batch-threads " + std::to_string(t) + " --lanes " + lanes +
                  " --out " + (tmp_ / dir).string()),
              0)
        << err_;
  Json a = ReadJsonFile((tmp_ / "1" / "gains.json").string());
  EXPECT_EQ(a["tuning"]["provenance"]["batch_threads"], 1);
  EXPECT_EQ(a["tuning"]["provenance"]["mpi_ranks"], 1);
  EXPECT_EQ(a["tuning"]["provenance"]["lanes"], 1);
  a["tuning"].erase("provenance");
  auto strip = [](const fs::path& p) {  // history without its wall-time column (the last)
    std::stringstream in(Slurp(p));
    std::string all, line;
    while (std::getline(in, line)) all += line.substr(0, line.rfind(',')) + "\n";
    return all;
  };
  const std::string h1 = strip(tmp_ / "1" / "history.csv");
  EXPECT_GT(std::count(h1.begin(), h1.end(), '\n'), 50);
  for (std::size_t i = 1; i < runs.size(); ++i) {
    const auto& [dir, t, lanes] = runs[i];
    Json b = ReadJsonFile((tmp_ / dir / "gains.json").string());
    EXPECT_EQ(b["tuning"]["provenance"]["batch_threads"], t);
    EXPECT_EQ(b["tuning"]["provenance"]["lanes"], lanes == "on" ? LaneWidth() : 1);
    b["tuning"].erase("provenance");
    EXPECT_EQ(a.dump(), b.dump()) << dir;
    EXPECT_EQ(h1, strip(tmp_ / dir / "history.csv")) << dir;
  }
}

// validate of an expression-plant ensemble (examples/ensembles/pendulum-expression-robust.json)
// writes the same bytes, every file, with lanes off or on and on 1 or 2 threads.
TEST_F(CliBatchTest, ExpressionEnsembleValidateDoesNotDependOnLanesOrThreads) {
  const std::string src = SMCTUNE_SOURCE_DIR;
  const std::vector<std::tuple<std::string, int, std::string>> runs = {
      {"v1", 1, "off"}, {"v1L", 1, "on"}, {"v2L", 2, "on"}};
  for (const auto& [dir, t, lanes] : runs)
    ASSERT_EQ(Run("validate --gains " + src + "/results/gains/rbfdospnftsm-robust.json" +
                  " --ensemble " + src + "/examples/ensembles/pendulum-expression-robust.json" +
                  " --first 1000 --samples 10 --threads " + std::to_string(t) + " --lanes " +
                  lanes + " --out " + (tmp_ / dir).string()),
              0)
        << err_;
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(tmp_ / "v1")) {
    if (!e.is_regular_file()) continue;
    ++files;
    const fs::path rel = fs::relative(e.path(), tmp_ / "v1");
    for (const char* other : {"v1L", "v2L"})
      EXPECT_EQ(Slurp(e.path()), Slurp(tmp_ / other / rel)) << other << "/" << rel.string();
  }
  EXPECT_GE(files, 3u);  // report.md, samples.csv, validation.json (and the plots)
}

TEST_F(CliBatchTest, BadBatchThreadsIsOneLineAndWritesNothing) {
  for (const char* v : {"-1", "257"}) {
    const fs::path out = tmp_ / "bad";
    EXPECT_EQ(Run(Common() + " --batch-threads " + v + " --out " + out.string()), 2);
    EXPECT_THAT(err_, HasSubstr(std::string("--batch-threads = ") + v +
                                " violates 0 <= --batch-threads <= 256"));
    EXPECT_EQ(std::count(err_.begin(), err_.end(), '\n'), 1) << err_;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  }
}

// Without an MPI launcher (this test process) the session is one rank: the command evaluator
// is the thread pool, the MPI evaluator computes every item in this process, a setup error is
// the rank's own, and a server loop returns at once.
TEST(CliMpi, OneRankWithoutALauncher) {
  EXPECT_EQ(MpiRank(), 0);
  EXPECT_EQ(MpiSize(), 1);
  EXPECT_EQ(MakeCommandEvaluator(2)->name(), "threads:2:dynamic");
  EXPECT_EQ(MakeCommandEvaluator(1)->name(), "serial");
  const MpiBatchEvaluator mpi(MakeBatchEvaluator(3));
  EXPECT_EQ(mpi.concurrency(), 3);
  EXPECT_EQ(mpi.processes(), 1);
  const auto item = [](const std::string& payload, std::size_t i) {
    return payload + std::to_string(i * i);
  };
  const std::vector<std::string> got = mpi.RunSerialised(5, "p", item);
  EXPECT_EQ(got, (std::vector<std::string>{"p0", "p1", "p4", "p9", "p16"}));
  mpi.Serve(PerItem(item));  // rank 0 serves nothing
  mpi.Stop();
  EXPECT_TRUE(MpiAllOk(true));
  EXPECT_FALSE(MpiAllOk(false));
  bool ran = false;
  SetUpOnEveryRank("x", [&] { ran = true; });
  EXPECT_TRUE(ran);
  try {
    SetUpOnEveryRank("x", [] { throw InputError("--budget = 0 violates budget > 0"); });
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--budget = 0 violates budget > 0");
  }
}

}  // namespace
}  // namespace smctune
