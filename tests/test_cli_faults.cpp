// The fault campaign of the study store, end to end on the smctune executable: kill -9 at
// seeded random points of a tune (between evaluations and inside a store flush), then resume;
// the result must be the uninterrupted run's, or the run must have ended with exit 2 and a
// line. The fixed cases (each signal, a write failure, damaged stores, a live folder, hostile
// names) are in test_cli.cpp and test_tuner_study_store.cpp; this campaign draws its points.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_test_util.hpp"
#include "core/math.hpp"
#include "results/json_io.hpp"

namespace smctune {
namespace {

namespace fs = std::filesystem;
using cli_test::CmdResult;
using cli_test::Smctune;
using cli_test::WithoutProvenance;
using ::testing::HasSubstr;

class FaultCampaign : public cli_test::TempDirTest {
 protected:
  FaultCampaign() : TempDirTest("smctune_faults_") {}
};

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

// A real full disk: a 1 MB tmpfs in a private mount namespace (root only: skipped elsewhere;
// test_cli.cpp's AStoreWriteFailureStopsTheRunAndTheStudyResumes injects the failure instead),
// filled to leave 48 KB to 192 KB, so the store, the history or gains.json runs out of room. Each
// run ends with exit 2 and either leaves nothing (its first records could not be written) or a
// folder whose resume, with the space back, gives the uninterrupted gains.
TEST_F(FaultCampaign, AFullDiskEndsWithExitTwoAndNothingOrAResumableStudy) {
  if (::geteuid() != 0 ||
      std::system("unshare -m sh -c 'mount -t tmpfs -o size=64k tmpfs /mnt' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "needs root and a private mount namespace (unshare -m, mount -t tmpfs)";
  Write("s.json", R"({"name": "short-4.1", "duration": 1.0})");
  const std::string args = "tune --scenario " + (tmp_ / "s.json").string() +
                           " --free alpha1,k3,k4 --budget 120 --seed 5 --starts 2"
                           " --algorithm GN_CRS2_LM,LN_BOBYQA --threads 2";
  ASSERT_EQ(Smctune(args + " --out " + (tmp_ / "ref").string(), tmp_).code, 0);
  const std::string ref = WithoutProvenance(tmp_ / "ref" / "gains.json");
  // mount, fill, tune, free the space, resume, copy out what is left; the namespace (and its
  // mount) ends with the script.
  Write("full.sh", R"(M=$1; O=$2; KEEP=$3; shift 3
mount -t tmpfs -o size=1m tmpfs "$M" || exit 77
free=$(df --output=avail -B1 "$M" | tail -1)
head -c $((free - KEEP)) /dev/zero > "$M/filler" 2>/dev/null
"$@" --out "$M/d" > "$O/full.out" 2> "$O/full.err"; echo $? > "$O/full.code"
rm -f "$M/filler"
ls "$M" > "$O/left.txt"
if [ -e "$M/d" ] || [ -e "$M/d.partial" ]; then
  )" + std::string(SMCTUNE_EXE) +
                       R"( tune --resume "$M/d" > "$O/resume.out" 2> "$O/resume.err"
  echo $? > "$O/resume.code"; cp -r "$M/d" "$O/d" 2>/dev/null
fi
exit 0
)");
  int resumed = 0, nothing = 0;
  for (long keep : {49152L, 98304L, 131072L, 196608L}) {
    SCOPED_TRACE(keep);
    const fs::path m = tmp_ / ("m" + std::to_string(keep)), o = tmp_ / ("o" + std::to_string(keep));
    fs::create_directories(m);
    fs::create_directories(o);
    const std::string cmd = "unshare -m sh " + (tmp_ / "full.sh").string() + " " + m.string() +
                            " " + o.string() + " " + std::to_string(keep) + " " +
                            std::string(SMCTUNE_EXE) + " " + args;
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    EXPECT_EQ(cli_test::Slurp(o / "full.code"), "2\n") << cli_test::Slurp(o / "full.err");
    const std::string left = cli_test::Slurp(o / "left.txt");
    if (left.empty()) {  // nothing recorded, nothing left
      ++nothing;
      EXPECT_THAT(cli_test::Slurp(o / "full.err"), HasSubstr("nothing was recorded"));
      continue;
    }
    ++resumed;
    EXPECT_EQ(cli_test::Slurp(o / "resume.code"), "0\n") << cli_test::Slurp(o / "resume.err");
    EXPECT_EQ(WithoutProvenance(o / "d" / "gains.json"), ref);
  }
  EXPECT_GT(nothing, 0);  // the cases each kind of ending was drawn for
  EXPECT_GT(resumed, 0);
}

// One argument for the test's own shell, quoted so that the shell runs nothing in it.
std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// The records of a CSV file (RFC 4180: quoted fields may hold commas, quotes and newlines), as
// field counts.
std::vector<std::size_t> CsvFieldCounts(const std::string& text) {
  std::vector<std::size_t> counts;
  std::size_t fields = 1;
  bool quoted = false, any = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    any = true;
    if (quoted) {
      if (ch == '"' && i + 1 < text.size() && text[i + 1] == '"')
        ++i;
      else if (ch == '"')
        quoted = false;
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      ++fields;
    } else if (ch == '\n') {
      counts.push_back(fields);
      fields = 1;
      any = false;
    }
  }
  if (any) counts.push_back(fields);
  return counts;
}

// File and scenario names with backquotes, $(), quotes, |, commas, a newline and HTML through
// every command that writes them (simulate, tune, compare, validate, pareto, sensitivity,
// report): each ends with exit 0, or 2 and one line; nothing is executed, also when every
// gnuplot script they leave is run again; no HTML page holds the markup raw; every CSV parses
// to its header's width.
TEST_F(FaultCampaign, HostileNamesRunNothingInAnyOutput) {
  const std::vector<std::string> names = {"a`touch PWNED_bq`.json",
                                          "b$(touch PWNED_sub).json",
                                          "c'q\"d.json",
                                          "d|e,f.json",
                                          "e\nf.json",
                                          "<img src=x onerror=alert(1)>.json"};
  Write("sc.json",
        R"({"name": "s`touch PWNED_sc`$(touch PWNED_sc2)|,\"<b>x</b>", "duration": 0.1})");
  Write("e.json", R"({"base": {"name": "s`touch PWNED_e`|<i>", "duration": 0.05},
    "uncertain": {"x0.0": {"dist": "uniform", "low": -0.1, "high": 0.1}}, "seed": 3})");
  const std::string sc = Quote((tmp_ / "sc.json").string());
  int i = 0, ok = 0;
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    Write(name, R"({"controller": "SPNFTSM", "gains": {"k3": 80}})");
    const std::string g = Quote((tmp_ / name).string());
    const std::string n = std::to_string(i++);
    const std::vector<std::string> cmds = {
        "simulate --gains " + g + " --scenario " + sc + " --out " +
            Quote((tmp_ / ("s" + n)).string()),
        "tune --gains " + g + " --scenario " + sc + " --budget 12 --starts 1 --out " +
            Quote((tmp_ / ("t" + n)).string()),
        "compare --gains " + g + " --scenario " + sc + " --out " +
            Quote((tmp_ / ("c" + n)).string()),
        "validate --gains " + g + " --ensemble " + Quote((tmp_ / "e.json").string()) +
            " --samples 2 --out " + Quote((tmp_ / ("v" + n)).string()),
        "pareto --gains " + g + " --scenario " + sc + " --budget 16 --out " +
            Quote((tmp_ / ("p" + n)).string()),
        "sensitivity --gains " + g + " --scenario " + sc + " --morris-trajectories 2 --out " +
            Quote((tmp_ / ("n" + n)).string()),
        "report --out " + Quote((tmp_ / ("r" + n)).string()) + " " +
            Quote((tmp_ / ("t" + n)).string()) + " " + Quote((tmp_ / ("c" + n)).string()) + " " +
            Quote((tmp_ / ("v" + n)).string())};
    for (const std::string& cmd : cmds) {
      const CmdResult r = Smctune(cmd, tmp_);
      ok += r.code == 0;
      EXPECT_TRUE(r.code == 0 || (r.code == 2 && std::count(r.err.begin(), r.err.end(), '\n') == 1))
          << cmd << "\n"
          << r.code << " " << r.err;
    }
  }
  EXPECT_EQ(ok, 42);  // every command ran: the names reached every output
  std::vector<fs::path> scripts;
  for (const auto& e : fs::recursive_directory_iterator(tmp_)) {
    const fs::path& p = e.path();
    if (!e.is_regular_file()) continue;
    if (p.extension() == ".gp") scripts.push_back(p);
    if (p.extension() == ".html") {
      const std::string html = cli_test::Slurp(p);
      EXPECT_EQ(html.find("<img src=x"), std::string::npos) << p;
      EXPECT_EQ(html.find("<b>x</b>"), std::string::npos) << p;
    }
    if (p.extension() == ".csv") {
      const std::vector<std::size_t> counts = CsvFieldCounts(cli_test::Slurp(p));
      for (std::size_t k = 1; k < counts.size(); ++k)
        ASSERT_EQ(counts[k], counts[0]) << p << " record " << k;
    }
  }
  EXPECT_FALSE(scripts.empty());
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0)
    for (const fs::path& gp : scripts)
      std::system(("cd " + Quote(gp.parent_path().string()) + " && gnuplot " +
                   Quote(gp.filename().string()) + " >/dev/null 2>&1")
                      .c_str());
  for (const auto& e : fs::recursive_directory_iterator(tmp_))
    EXPECT_NE(e.path().filename().string().rfind("PWNED", 0), 0u) << e.path();
  for (const auto& e : fs::directory_iterator(fs::current_path()))  // where smctune ran
    if (e.path().filename().string().rfind("PWNED", 0) == 0) ADD_FAILURE() << e.path();
}

}  // namespace
}  // namespace smctune
