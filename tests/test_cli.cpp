// End-to-end tests of the smctune executable: exit codes, one-line errors, nothing written on
// bad input, replay of written summaries and tuned gain sets, determinism across threads.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>

#include <CLI/CLI.hpp>

#include "cli/subcommands.hpp"
#include "cli_test_util.hpp"
#include "core/parameters.hpp"
#include "results/checks_json.hpp"
#include "results/json_io.hpp"
#include "tuner/study_store.hpp"
#include "tuner/tune_report.hpp"

namespace smctune {
namespace {

namespace fs = std::filesystem;
using cli_test::CmdResult;
using cli_test::ExpectBadInput;
using cli_test::Smctune;
using cli_test::WithoutProvenance;
using ::testing::HasSubstr;

class CliTest : public cli_test::TempDirTest {
 protected:
  CliTest() : TempDirTest("smctune_cli_") {}
  // A one-second paper-4.1 (and paper-4.2) to keep the end-to-end runs short.
  void WriteShortScenarios() {
    Write("s41.json", R"({"name": "short-4.1", "duration": 1.0})");
    Write("s42.json",
          R"({"name": "short-4.2", "duration": 1.0, "reference": {"type": "paper-eq58"},
              "noise": {"eta": 1e-4, "seed": 1}})");
  }
};

TEST_F(CliTest, ParamsPrintsTheGeneratedReference) {
  const CmdResult md = Smctune("params --markdown", tmp_);
  EXPECT_EQ(md.code, 0) << md.err;
  EXPECT_EQ(md.out, ParametersMarkdown());
  const CmdResult plain = Smctune("params", tmp_);
  EXPECT_EQ(plain.code, 0) << plain.err;
  EXPECT_THAT(plain.out, HasSubstr("gains.c2  (c2, 1): 0 < c2 < 1; used by reaching_law "
                                   "second_power\n"));
  // --set on a gain path the structure does not use says why, from the same table.
  ExpectBadInput(Smctune("simulate --controller NTSM --set gains.k3=5", tmp_),
                 "--set gains.k3: gains.k3 does not apply to reaching_law exponential");
}

TEST_F(CliTest, BadInputExitsTwoWithOneLineAndWritesNothing) {
  const std::string out = (tmp_ / "out").string();
  ExpectBadInput(Smctune("simulate --controller foo --out " + out, tmp_),
                 "controller = \"foo\" is not one of: NTSM, NFTSM");
  Write("bad.json", "{\"controller\": \"SPNFTSM\", ");
  ExpectBadInput(
      Smctune("simulate --gains " + (tmp_ / "bad.json").string() + " --out " + out, tmp_),
      "malformed JSON");
  Write("unknown.json", R"({"controller": "SPNFTSM", "gains": {"k5": 1}})");
  ExpectBadInput(
      Smctune("simulate --gains " + (tmp_ / "unknown.json").string() + " --out " + out, tmp_),
      "gains.k5 is not a known key");
  ExpectBadInput(Smctune("simulate --set gains.c2=1.2 --out " + out, tmp_),
                 "gains.c2 = 1.2 violates 0 < c2 < 1");
  ExpectBadInput(Smctune("simulate --set gains.k3=NaN --out " + out, tmp_), "gains.k3 = nan");
  ExpectBadInput(Smctune("simulate --sample-time 0 --out " + out, tmp_),
                 "scenario.sample_time = 0 violates");
  ExpectBadInput(Smctune("simulate --scenario nowhere.json", tmp_), "scenario \"nowhere.json\"");
  ExpectBadInput(Smctune("simulate --integrator euler", tmp_), "integrator = \"euler\"");
  ExpectBadInput(Smctune("simulate --substeps 0", tmp_), "integrator.substeps = 0");
  EXPECT_FALSE(fs::exists(out));
  // An output directory that cannot be created: under a regular file.
  Write("file", "x");
  const std::string bad_out = (tmp_ / "file" / "out").string();
  ExpectBadInput(Smctune("simulate --out " + bad_out, tmp_), "cannot write to output directory");
  ExpectBadInput(Smctune("paper --out " + bad_out, tmp_), "cannot write to output directory");
  ExpectBadInput(Smctune("tune --budget 10 --out " + bad_out, tmp_),
                 "cannot write to output directory");
  ExpectBadInput(Smctune("tune --algorithm LN_FOO --out " + out, tmp_), "LN_BOBYQA");
  ExpectBadInput(Smctune("tune --objective iae=1,bogus=2 --out " + out, tmp_), "bogus");
  ExpectBadInput(Smctune("tune --free k3,beta --out " + out, tmp_), "beta does not apply");
  ExpectBadInput(Smctune("tune --bounds k3=10:1 --out " + out, tmp_), "violates lo < hi");
  EXPECT_FALSE(fs::exists(out));
  // Unknown options are parse errors: exit 2 too.
  EXPECT_EQ(Smctune("simulate --no-such-flag", tmp_).code, 2);
}

TEST_F(CliTest, HelpOnEverySubcommand) {
  const CmdResult top = Smctune("--help", tmp_);
  EXPECT_EQ(top.code, 0);
  for (const Subcommand& sub : Subcommands()) {
    const CmdResult r = Smctune(std::string(sub.name) + " --help", tmp_);
    EXPECT_EQ(r.code, 0) << sub.name;
    EXPECT_THAT(r.out, HasSubstr(sub.help)) << sub.name;
    EXPECT_THAT(r.out, HasSubstr("--")) << sub.name;
    EXPECT_THAT(top.out, HasSubstr(sub.name));
  }
}

TEST(CliDocs, CommittedFileMatchesTheRegistration) {
  const std::string path = std::string(SMCTUNE_SOURCE_DIR) + "/docs/cli.md";
  std::ifstream in(path);
  ASSERT_TRUE(in) << "cannot open " << path;
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), CliMarkdown())
      << "docs/cli.md is stale: run `build/cli/smctune --cli-markdown > docs/cli.md`";
}

TEST(CliDocs, EverySubcommandAndOptionIsDocumented) {
  const std::string md = CliMarkdown();
  const std::unique_ptr<CommandLine> cl = MakeCommandLine();
  ASSERT_EQ(cl->commands.size(), Subcommands().size());
  for (std::size_t i = 0; i < Subcommands().size(); ++i) {
    EXPECT_THAT(md, HasSubstr(std::string("\n## ") + Subcommands()[i].name + "\n"));
    for (const CLI::Option* o : cl->commands[i]->get_options())
      if (o->get_name() != "--help")
        EXPECT_THAT(md, HasSubstr("`" + o->get_name(false, true) + "`"));
  }
}

TEST_F(CliTest, SimulateWritesASummaryThatReplays) {
  const fs::path a = tmp_ / "a", b = tmp_ / "b";
  const CmdResult r =
      Smctune("simulate --controller rbfdospnftsm --set gains.k3=80 --out " + a.string(), tmp_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("| ise |"));
  const Json s = ReadJsonFile((a / "summary.json").string());
  for (const char* k :
       {"ise", "iae", "itae", "effort", "u_max", "tv_u", "arrival_time", "observer_ise"})
    EXPECT_TRUE(s["metrics"].contains(k)) << k;
  EXPECT_EQ(s["gain_set"]["gains"]["k3"].get<double>(), 80.0);
  // Without a design_model the resolved design model recorded is the plant.
  EXPECT_FALSE(s["scenario"].contains("design_model"));
  EXPECT_EQ(s["design_model"], s["scenario"]["plant"]);
  std::ifstream csv(a / "trajectory.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "t,x1,x2,r,v,xd,xd_dot,xd_ddot,e1,e2,u,s,d,d_hat,f_hat,b_hat,x1_meas,x2_meas,u_cmd");
  long rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 8000);
  // The summary is the fully resolved configuration: it replays to the same metrics.
  const CmdResult r2 =
      Smctune("simulate --gains " + (a / "summary.json").string() + " --scenario " +
                  (a / "summary.json").string() + " --out " + b.string(),
              tmp_);
  ASSERT_EQ(r2.code, 0) << r2.err;
  const Json s2 = ReadJsonFile((b / "summary.json").string());
  EXPECT_EQ(s2["metrics"], s["metrics"]);
}

TEST_F(CliTest, PaperWritesTable3Rows) {
  const CmdResult r = Smctune("paper --out " + (tmp_ / "p").string(), tmp_);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json t = ReadJsonFile((tmp_ / "p" / "table3.json").string());
  ASSERT_EQ(t["rows"].size(), 5u);
  for (const auto& row : t["rows"]) {
    for (const char* k : {"controller", "ise", "iae", "paper_ise", "paper_iae"})
      EXPECT_TRUE(row.contains(k)) << k;
    // Every Table 3 number reproduces within 2%.
    EXPECT_LT(std::abs(row["ise"].get<double>() / row["paper_ise"].get<double>() - 1.0), 0.02);
    EXPECT_LT(std::abs(row["iae"].get<double>() / row["paper_iae"].get<double>() - 1.0), 0.02);
  }
  EXPECT_THAT(r.out, HasSubstr("| RBFDOSPNFTSM |"));
}

TEST_F(CliTest, TunedGainsReplayExactlyAndThreadsDoNotChangeTheResult) {
  WriteShortScenarios();
  const std::string common = "tune --scenario " + (tmp_ / "s41.json").string() + " --scenario " +
                             (tmp_ / "s42.json").string() +
                             " --free alpha1,k3,k4,k --budget 60 --seed 5 --starts 2";
  const CmdResult r1 = Smctune(common + " --threads 1 --out " + (tmp_ / "t1").string(), tmp_);
  ASSERT_EQ(r1.code, 0) << r1.err;
  const CmdResult r2 = Smctune(common + " --threads 2 --out " + (tmp_ / "t2").string(), tmp_);
  ASSERT_EQ(r2.code, 0) << r2.err;
  Json g1 = ReadJsonFile((tmp_ / "t1" / "gains.json").string());
  Json g2 = ReadJsonFile((tmp_ / "t2" / "gains.json").string());
  // Same gains bit for bit (JSON prints round-trippable doubles).
  EXPECT_EQ(g1["gains"].dump(), g2["gains"].dump());
  EXPECT_EQ(g1["observer"].dump(), g2["observer"].dump());
  EXPECT_EQ(g1["tuning"]["metrics"].dump(), g2["tuning"]["metrics"].dump());
  // The checks, in the one JSON form of results/checks_json.hpp (that of comparison.json too),
  // read back whole; they do not depend on the thread count either.
  const Json& ch = g1["tuning"]["checks"];
  EXPECT_TRUE(StiffnessFromJson(ch["stiffness"], "checks.stiffness").pass);
  const ValidityReport v = ValidityFromJson(ch["integrator_validity"], "checks.validity");
  EXPECT_EQ(v.entries.size(), 2u * 2u * v.metrics.size());  // 2 scenarios x 2 refined runs
  EXPECT_GT(JacobianFromJson(ch["jacobian"], "checks.jacobian").max_radius, 0.0);
  EXPECT_FALSE(SensitivityFromJson(ch["sample_rate_sensitivity"]["tuned"], "tuned").empty());
  EXPECT_EQ(ch.dump(), g2["tuning"]["checks"].dump());
  // Same history apart from the wall-time column (the last one).
  auto strip = [](const fs::path& p) {
    std::ifstream in(p);
    std::string all, line;
    while (std::getline(in, line)) all += line.substr(0, line.rfind(',')) + "\n";
    return all;
  };
  EXPECT_EQ(strip(tmp_ / "t1" / "history.csv"), strip(tmp_ / "t2" / "history.csv"));
  // Replay: simulate --gains reproduces the recorded metrics on each scenario.
  for (const char* sc : {"s41.json", "s42.json"}) {
    const fs::path o = tmp_ / (std::string("replay_") + sc);
    const CmdResult r = Smctune("simulate --gains " + (tmp_ / "t1" / "gains.json").string() +
                                    " --scenario " + (tmp_ / sc).string() + " --out " + o.string(),
                                tmp_);
    ASSERT_EQ(r.code, 0) << r.err;
    const Json rep = ReadJsonFile((o / "summary.json").string());
    const std::string name = rep["scenario"]["name"];
    const Json& rec = g1["tuning"]["metrics"]["tuned"][name]["metrics"];
    for (const auto& [k, v] : rec.items()) {
      if (!v.is_number()) continue;
      const double a = v.get<double>(), b = rep["metrics"][k].get<double>();
      EXPECT_LE(std::abs(a - b), 1e-12 * std::abs(a)) << name << " " << k;
    }
  }
}

// ---- study store: interrupt, resume, output folders ------------------------------------------

TEST_F(CliTest, InterruptedStudiesResumeToTheUninterruptedResult) {
  WriteShortScenarios();
  const std::string common = "tune --scenario " + (tmp_ / "s41.json").string() +
                             " --free alpha1,k3,k4,k --budget 80 --seed 3 --starts 2"
                             " --algorithm GN_CRS2_LM,LN_BOBYQA --threads 2 --out ";
  ASSERT_EQ(Smctune(common + (tmp_ / "ref").string(), tmp_).code, 0);
  const std::string ref = WithoutProvenance(tmp_ / "ref" / "gains.json");
  const long ref_simulated =
      ReadJsonFile(
          (tmp_ / "ref" / "gains.json").string())["tuning"]["provenance"]["simulated_evaluations"]
          .get<long>();
  struct Case {
    const char* hook;
    int code;           // exit status of the interrupted run (shell convention 128 + signal)
    bool ends_cleanly;  // writes DIR with the best set so far (SIGINT/SIGTERM) or dies (kill -9)
  };
  for (const Case c : {Case{"INT:10", 130, true}, Case{"TERM:45", 143, true},
                       Case{"KILL:30", -1, false}, Case{"KILL:61:flush", -1, false}}) {
    SCOPED_TRACE(c.hook);
    const fs::path dir = tmp_ / (std::string("s_") + c.hook[0] + c.hook[5]);
    const CmdResult r =
        Smctune(common + dir.string(), tmp_, std::string("SMCTUNE_TEST_INTERRUPT=") + c.hook + " ");
    if (c.ends_cleanly) {
      EXPECT_EQ(r.code, c.code) << r.err;
      ASSERT_TRUE(fs::exists(dir / "gains.json"));  // the best valid set so far
      EXPECT_TRUE(ReadJsonFile((dir / "gains.json").string())["tuning"]["interrupted"].get<bool>());
      EXPECT_FALSE(fs::exists(dir.string() + ".partial"));
    } else {
      EXPECT_NE(r.code, 0);
      EXPECT_FALSE(fs::exists(dir));  // nothing appears half-written
      EXPECT_TRUE(fs::exists(dir.string() + ".partial/study.db"));
    }
    // A study that is not finished refuses a new run into the same place.
    ExpectBadInput(Smctune(common + dir.string(), tmp_), c.ends_cleanly ? "--force" : "--resume");
    const CmdResult res = Smctune("tune --resume " + dir.string(), tmp_);
    ASSERT_EQ(res.code, 0) << res.err;
    EXPECT_THAT(res.err, HasSubstr("stored evaluations"));
    EXPECT_EQ(WithoutProvenance(dir / "gains.json"), ref);
    // Every stored evaluation was answered from the store: only the rest was simulated.
    const Json pv = ReadJsonFile((dir / "gains.json").string())["tuning"]["provenance"];
    EXPECT_GT(pv["resumed_evaluations"].get<long>(), 0);
    EXPECT_EQ(pv["simulated_evaluations"].get<long>() + pv["resumed_evaluations"].get<long>(),
              ref_simulated);
    EXPECT_FALSE(fs::exists(dir.string() + ".partial"));
  }
}

// A store write failure (the disk full) is not a failed candidate: the run stops with exit 2
// and a line naming the store and SQLite's error, and the folder it leaves resumes to the
// uninterrupted result.
TEST_F(CliTest, AStoreWriteFailureStopsTheRunAndTheStudyResumes) {
  WriteShortScenarios();
  const std::string common = "tune --scenario " + (tmp_ / "s41.json").string() +
                             " --free alpha1,k3,k4,k --budget 60 --seed 3 --starts 2"
                             " --algorithm GN_CRS2_LM,LN_BOBYQA --threads 2 --out ";
  ASSERT_EQ(Smctune(common + (tmp_ / "ref").string(), tmp_).code, 0);
  const fs::path dir = tmp_ / "full";
  const CmdResult r = Smctune(common + dir.string(), tmp_, "SMCTUNE_TEST_STORE_FULL=20 ");
  EXPECT_EQ(r.code, 2) << r.err;
  const std::string last = r.err.substr(r.err.rfind('\n', r.err.size() - 2) + 1);
  EXPECT_THAT(last, HasSubstr("smctune: error: study store " + dir.string() +
                              ".partial/study.db: cannot record evaluations: database or disk "
                              "is full; the study so far is in "));
  EXPECT_THAT(last, HasSubstr("--resume " + dir.string() + " continues it"));
  EXPECT_FALSE(fs::exists(dir));
  ASSERT_TRUE(fs::exists(dir.string() + ".partial/study.db"));
  const CmdResult res = Smctune("tune --resume " + dir.string(), tmp_);
  ASSERT_EQ(res.code, 0) << res.err;
  EXPECT_EQ(WithoutProvenance(dir / "gains.json"), WithoutProvenance(tmp_ / "ref" / "gains.json"));
  EXPECT_EQ(cli_test::Slurp(dir / "history.csv").find("exception"), std::string::npos);
}

// history.csv without its wall_seconds column (the last), which a replay does not reproduce.
std::string HistoryWithoutWallTimes(const fs::path& p) {
  std::istringstream in(cli_test::Slurp(p));
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

// A damaged study.db is never replayed into a different result: the resume refuses it (exit 2,
// one line naming the damage) or, where the damage touched nothing the study holds, ends with
// the same gains and history.
TEST_F(CliTest, ADamagedStoreIsRefusedNeverReplayedDifferently) {
  WriteShortScenarios();
  const fs::path ref = tmp_ / "ref";
  ASSERT_EQ(
      Smctune("tune --scenario " + (tmp_ / "s41.json").string() +
                  " --free k3,k4 --budget 30 --seed 3 --algorithm LN_BOBYQA --out " + ref.string(),
              tmp_)
          .code,
      0);
  const std::string gains = WithoutProvenance(ref / "gains.json");
  const std::string history = HistoryWithoutWallTimes(ref / "history.csv");
  std::string bytes;
  {
    std::ifstream in(ref / "study.db", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  // Resumes a copy of the finished study whose study.db is `damaged`.
  auto resume = [&](const std::string& damaged, const std::string& name) {
    const fs::path d = tmp_ / name;
    fs::copy(ref, d, fs::copy_options::recursive);
    std::ofstream(d / "study.db", std::ios::binary | std::ios::trunc) << damaged;
    return std::make_pair(d, Smctune("tune --resume " + d.string(), tmp_));
  };
  // Row data: a bit of the cost of the history's third evaluation, where the evaluations table
  // and the history table hold it.
  std::istringstream rows(cli_test::Slurp(ref / "history.csv"));
  std::string line;
  for (int i = 0; i < 3; ++i) std::getline(rows, line);
  std::vector<std::string> cells;
  for (std::stringstream ls(line); std::getline(ls, cells.emplace_back(), ',');) {
  }
  const double cost = std::strtod(cells.at(3).c_str(), nullptr);
  std::string needle(sizeof cost, '\0');
  std::memcpy(needle.data(), &cost, sizeof cost);
  int found = 0;
  for (auto at = bytes.find(needle); at != std::string::npos; at = bytes.find(needle, at + 1)) {
    std::string damaged = bytes;
    damaged[at + 1] = static_cast<char>(damaged[at + 1] ^ 0x04);
    const auto [d, r] = resume(damaged, "row" + std::to_string(found++));
    ExpectBadInput(r, "study.db is damaged: ");
    EXPECT_THAT(r.err, HasSubstr("fails its checksum"));
  }
  EXPECT_GE(found, 2);  // in the evaluations and in the history
  // Flipped bits anywhere (seeded): refused with one line, or the same result.
  std::mt19937 rng(24);
  for (int trial = 0; trial < 12; ++trial) {
    std::string damaged = bytes;
    const int flips = 1 + static_cast<int>(rng() % 3);
    std::string where;
    for (int f = 0; f < flips; ++f) {
      const std::size_t at = rng() % damaged.size();
      damaged[at] = static_cast<char>(damaged[at] ^ (1 << (rng() % 8)));
      where.push_back(' ');
      where += std::to_string(at);
    }
    SCOPED_TRACE("bits flipped at" + where);
    const auto [d, r] = resume(damaged, "flip" + std::to_string(trial));
    if (r.code == 0) {
      EXPECT_EQ(WithoutProvenance(d / "gains.json"), gains);
      EXPECT_EQ(HistoryWithoutWallTimes(d / "history.csv"), history);
    } else {
      EXPECT_EQ(r.code, 2) << r.err;
      const std::string last = r.err.substr(r.err.rfind('\n', r.err.size() - 2) + 1);
      EXPECT_THAT(last, ::testing::StartsWith("smctune: error: ")) << r.err;
    }
  }
}

// A study without its command (the run was killed as it began, or the -wal that held its first
// writes is gone) says which.
TEST_F(CliTest, AStudyWithoutItsCommandSaysTheWalWasLost) {
  const fs::path d = tmp_ / "d";
  fs::create_directories(d.string() + ".partial");
  { const StudyStore store(d.string() + ".partial/study.db"); }
  ExpectBadInput(Smctune("tune --resume " + d.string(), tmp_),
                 "the study records no command: its write-ahead log " + d.string() +
                     ".partial/study.db-wal is missing (lost with what it held)");
}

// A live folder is locked (cli/study_dir.hpp): while a process holds the flock of
// DIR.partial/smctune.lock, a new run into DIR (with or without --force) and a --resume are
// refused naming its pid; once the holder is gone its lock is taken over.
TEST_F(CliTest, ALiveFolderIsRefusedNamingItsHolder) {
  WriteShortScenarios();
  const fs::path dir = tmp_ / "live";
  const std::string common = "tune --scenario " + (tmp_ / "s41.json").string() +
                             " --free k3,k4 --budget 40 --seed 3 --algorithm LN_BOBYQA --out " +
                             dir.string();
  // A killed run leaves DIR.partial (its lock file too, released by the kernel).
  EXPECT_NE(Smctune(common, tmp_, "SMCTUNE_TEST_INTERRUPT=KILL:20:flush ").code, 0);
  ASSERT_TRUE(fs::exists(dir.string() + ".partial/study.db"));
  // This process stands for a live run writing the folder.
  const std::string lock_file = dir.string() + ".partial/smctune.lock";
  const int fd = ::open(lock_file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string pid = std::to_string(::getpid());
  ASSERT_EQ(::ftruncate(fd, 0), 0);
  ASSERT_EQ(::pwrite(fd, pid.data(), pid.size(), 0), static_cast<ssize_t>(pid.size()));
  const std::string live = "a running smctune (pid " + pid + ") is writing " + dir.string() +
                           ".partial; wait for it to end or stop it";
  ExpectBadInput(Smctune("tune --resume " + dir.string(), tmp_),
                 "--resume " + dir.string() + ": " + live);
  ExpectBadInput(Smctune(common + " --force", tmp_), "--out " + dir.string() + ": " + live);
  const CmdResult plain = Smctune(common, tmp_);
  ExpectBadInput(plain, live);
  EXPECT_THAT(plain.err, ::testing::Not(HasSubstr("interrupted")));
  EXPECT_TRUE(fs::exists(dir.string() + ".partial/study.db"));  // nothing of it was touched
  ::close(fd);
  // The holder is gone: the study resumes, and its folder keeps no lock file.
  const CmdResult res = Smctune("tune --resume " + dir.string(), tmp_);
  ASSERT_EQ(res.code, 0) << res.err;
  EXPECT_TRUE(fs::exists(dir / "gains.json"));
  EXPECT_FALSE(fs::exists(dir / "smctune.lock"));
  EXPECT_FALSE(fs::exists(dir.string() + ".partial"));
}

// Names reach CSV files as fields (results/csv.hpp): a scenario named "pend,ulum" gives a
// history.csv that the tool's own compare reads.
TEST_F(CliTest, AScenarioNameWithACommaRoundTripsThroughHistoryCsv) {
  Write("s.json", R"({"name": "pend,ulum", "duration": 0.5})");
  const fs::path t = tmp_ / "t";
  const CmdResult tune = Smctune(
      "tune --scenario " + (tmp_ / "s.json").string() + " --free k3 --budget 6 --out " + t.string(),
      tmp_);
  ASSERT_EQ(tune.code, 0) << tune.err;
  EXPECT_THAT(cli_test::Slurp(t / "history.csv"), HasSubstr(",\"pend,ulum.iae\","));
  const CmdResult cmp = Smctune("compare --gains " + (t / "gains.json").string() + " --scenario " +
                                    (tmp_ / "s.json").string() + " --out " + (tmp_ / "c").string(),
                                tmp_);
  EXPECT_EQ(cmp.code, 0) << cmp.err;
  EXPECT_TRUE(fs::exists(tmp_ / "c" / "report.md"));
}

// A gains file named like Markdown and HTML: validate's report.md keeps every table row whole
// and holds no heading, tag or entity the name brought.
TEST_F(CliTest, ValidateReportEscapesLabels) {
  Write("e.json", R"({"base": {"name": "short", "duration": 0.05},
    "uncertain": {"x0.0": {"dist": "uniform", "low": -0.1, "high": 0.1}}, "seed": 3})");
  const std::string name = "g|x <img src=x onerror=alert(1)> &amp;\n# head.json";
  Write(name, R"({"controller": "SPNFTSM", "gains": {"k3": 80}})");
  const fs::path out = tmp_ / "v";
  const CmdResult r = Smctune("validate --gains '" + (tmp_ / name).string() + "' --ensemble " +
                                  (tmp_ / "e.json").string() + " --samples 2 --out " + out.string(),
                              tmp_);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string md = cli_test::Slurp(out / "report.md");
  for (auto at = md.find("<img"); at != std::string::npos; at = md.find("<img", at + 1))
    EXPECT_EQ(md[at - 1], '\\') << md;  // only as escaped text
  EXPECT_EQ(md.find("\n# head"), std::string::npos) << md;
  EXPECT_EQ(md.find(" &amp;"), std::string::npos) << md;
  EXPECT_THAT(md, HasSubstr("g\\|x \\<img src=x onerror=alert(1)> \\&amp;\\n# head.json"));
  // Every row of every table has as many unescaped | as its header.
  std::istringstream in(md);
  std::string line;
  std::size_t header_bars = 0;
  while (std::getline(in, line)) {
    std::size_t bars = 0;
    for (std::size_t i = 0; i < line.size(); ++i)
      if (line[i] == '|' && (i == 0 || line[i - 1] != '\\')) ++bars;
    if (bars == 0) {
      header_bars = 0;
    } else if (header_bars == 0) {
      header_bars = bars;
    } else {
      EXPECT_EQ(bars, header_bars) << line;
    }
  }
}

// The reproductions of issue 24 on JSON input: a key given twice, bytes after the document, an
// 8 MB name: each refused with one short line, nothing written.
TEST_F(CliTest, DuplicateKeysTrailingBytesAndHugeNamesAreRefused) {
  Write("dup.json", R"({"controller": "SPNFTSM", "gains": {"k3": 80, "k3": 90}})");
  ExpectBadInput(Smctune("simulate --gains " + (tmp_ / "dup.json").string() + " --out " +
                             (tmp_ / "o").string(),
                         tmp_),
                 (tmp_ / "dup.json").string() + ": duplicate key gains.k3");
  std::ofstream(tmp_ / "nul.json", std::ios::binary)
      << std::string("{\"controller\": \"SPNFTSM\"}\0garbage", 33);
  ExpectBadInput(Smctune("simulate --gains " + (tmp_ / "nul.json").string() + " --out " +
                             (tmp_ / "o").string(),
                         tmp_),
                 "a NUL byte at offset 25");
  Write("huge.json", "{\"name\": \"" + std::string(8 << 20, 'n') + "\", \"duration\": 0.1}");
  const CmdResult r = Smctune(
      "simulate --scenario " + (tmp_ / "huge.json").string() + " --out " + (tmp_ / "o").string(),
      tmp_);
  ExpectBadInput(r, "scenario.name is 8388608 bytes long, a name is at most 256");
  EXPECT_LT(r.err.size(), 300u);
  Write("ctl.json", "{\"controller\": \"" + std::string(1 << 20, 'c') + "\"}");
  const CmdResult c = Smctune(
      "simulate --gains " + (tmp_ / "ctl.json").string() + " --out " + (tmp_ / "o").string(), tmp_);
  ExpectBadInput(c, "is not one of");
  EXPECT_LT(c.err.size(), 400u);
  EXPECT_FALSE(fs::exists(tmp_ / "o"));
}

// A --force run over a finished study, killed: its resume ends with its own result in DIR (it
// failed with "cannot rename DIR.partial to DIR: Directory not empty").
TEST_F(CliTest, AKilledForceRunOverAFinishedStudyResumes) {
  WriteShortScenarios();
  const std::string first = "tune --scenario " + (tmp_ / "s41.json").string() +
                            " --free k3,k4 --budget 20 --seed 3 --algorithm LN_BOBYQA --out ";
  const std::string second = "tune --scenario " + (tmp_ / "s41.json").string() +
                             " --free k3,k4 --budget 40 --seed 4 --algorithm LN_BOBYQA --out ";
  const fs::path dir = tmp_ / "d", ref = tmp_ / "ref";
  ASSERT_EQ(Smctune(first + dir.string(), tmp_).code, 0);
  ASSERT_EQ(Smctune(second + ref.string(), tmp_).code, 0);
  EXPECT_NE(
      Smctune(second + dir.string() + " --force", tmp_, "SMCTUNE_TEST_INTERRUPT=KILL:20:flush ")
          .code,
      0);
  ASSERT_TRUE(fs::exists(dir.string() + ".partial/study.db"));
  ASSERT_TRUE(fs::exists(dir / "gains.json"));
  const CmdResult r = Smctune("tune --resume " + dir.string(), tmp_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(WithoutProvenance(dir / "gains.json"), WithoutProvenance(ref / "gains.json"));
  EXPECT_FALSE(fs::exists(dir.string() + ".partial"));
}

// A signal in the final checks (after the run, before gains.json) finishes the outputs whole
// instead of killing the run: the handlers stay until the last file is written.
TEST_F(CliTest, ASignalInTheFinalChecksStillWritesTheOutputs) {
  WriteShortScenarios();
  const std::string common = "tune --scenario " + (tmp_ / "s41.json").string() +
                             " --free k3,k4 --budget 20 --seed 3 --algorithm LN_BOBYQA --out ";
  ASSERT_EQ(Smctune(common + (tmp_ / "ref").string(), tmp_).code, 0);
  for (const char* sig : {"TERM", "INT"}) {
    SCOPED_TRACE(sig);
    const fs::path dir = tmp_ / sig;
    const CmdResult r = Smctune(common + dir.string(), tmp_,
                                std::string("SMCTUNE_TEST_INTERRUPT=") + sig + ":final ");
    EXPECT_EQ(r.code, std::string(sig) == "TERM" ? 143 : 130) << r.err;
    ASSERT_TRUE(fs::exists(dir / "gains.json"));
    EXPECT_TRUE(fs::exists(dir / "history.csv"));
    EXPECT_FALSE(fs::exists(dir.string() + ".partial"));
    EXPECT_EQ(WithoutProvenance(dir / "gains.json"),
              WithoutProvenance(tmp_ / "ref" / "gains.json"));
  }
}

// A study begun with relative input paths resumes from another working directory: the study
// records its input files by absolute path.
TEST_F(CliTest, AStudyWithRelativeInputsResumesFromElsewhere) {
  WriteShortScenarios();
  const std::string args = " --free k3,k4 --budget 40 --seed 3 --algorithm LN_BOBYQA --out ";
  ASSERT_EQ(Smctune("tune --scenario s41.json" + args + "ref", tmp_, "", tmp_).code, 0);
  EXPECT_NE(Smctune("tune --scenario s41.json" + args + "d", tmp_,
                    "SMCTUNE_TEST_INTERRUPT=KILL:20:flush ", tmp_)
                .code,
            0);
  ASSERT_TRUE(fs::exists(tmp_ / "d.partial" / "study.db"));
  fs::create_directories(tmp_ / "elsewhere");
  const CmdResult r =
      Smctune("tune --resume " + (tmp_ / "d").string(), tmp_, "", tmp_ / "elsewhere");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(WithoutProvenance(tmp_ / "d" / "gains.json"),
            WithoutProvenance(tmp_ / "ref" / "gains.json"));
}

TEST_F(CliTest, OutputFoldersAreRefusedOrReplacedWhole) {
  WriteShortScenarios();
  const std::string common =
      "tune --scenario " + (tmp_ / "s41.json").string() + " --free k3 --budget 8 --out ";
  const fs::path out = tmp_ / "o";
  fs::create_directories(out);
  Write("o/stale.txt", "from another run");
  ExpectBadInput(Smctune(common + out.string(), tmp_), "is not empty");
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  ASSERT_EQ(Smctune(common + out.string() + " --force", tmp_).code, 0);
  EXPECT_FALSE(fs::exists(out / "stale.txt"));
  for (const char* f : {"gains.json", "history.csv", "study.db"}) EXPECT_TRUE(fs::exists(out / f));
  // history.csv is the export of the store's history table, one row per evaluation.
  {
    const StudyStore store((out / "study.db").string());
    const StudyStore::History h = store.GetHistory();
    EXPECT_EQ(cli_test::Slurp(out / "history.csv"), HistoryCsv(h));
    EXPECT_EQ(h.parameters, std::vector<std::string>{"k3"});
    const Json g = ReadJsonFile((out / "gains.json").string());
    EXPECT_EQ(h.rows.size(), g["tuning"]["provenance"]["evaluations"].get<std::size_t>());
    EXPECT_GT(h.rows.size(), 0u);
  }
  // An empty folder is fine; bad input creates nothing at all.
  fs::create_directories(tmp_ / "empty");
  EXPECT_EQ(Smctune(common + (tmp_ / "empty").string(), tmp_).code, 0);
  ExpectBadInput(Smctune("tune --free nothing --out " + (tmp_ / "n").string(), tmp_), "nothing");
  EXPECT_FALSE(fs::exists(tmp_ / "n"));
  EXPECT_FALSE(fs::exists(tmp_ / "n.partial"));
  ExpectBadInput(Smctune("tune --resume " + (tmp_ / "n").string(), tmp_), "no study there");
  ExpectBadInput(Smctune("tune --resume " + out.string() + " --budget 5", tmp_),
                 "--resume DIR takes no other option");
  // A study whose input files changed since it began is not resumed.
  Write("s41.json", R"({"name": "short-4.1", "duration": 0.5})");
  ExpectBadInput(Smctune("tune --resume " + out.string(), tmp_), "inputs changed");
}

// Every other subcommand that writes --out follows tune's rules (cli/study_dir.hpp, one
// implementation): a non-empty folder is refused unless --force, which replaces it whole; the
// files appear together (no DIR.partial is left); bad input creates nothing.
TEST_F(CliTest, EveryOutputFolderFollowsTheRulesOfTune) {
  Write("s.json", R"({"name": "short", "duration": 0.05})");
  Write("g.json", R"({"controller": "SPNFTSM", "gains": {"k3": 80}})");
  Write("e.json", R"({"base": {"name": "short", "duration": 0.05},
    "uncertain": {"x0.0": {"dist": "uniform", "low": -0.1, "high": 0.1}}, "seed": 3})");
  const std::string s = (tmp_ / "s.json").string(), g = (tmp_ / "g.json").string(),
                    e = (tmp_ / "e.json").string();
  struct Case {
    std::string cmd;
    std::vector<std::string> files;
  };
  const std::vector<Case> cases = {
      {"simulate --scenario " + s, {"summary.json", "trajectory.csv"}},
      {"paper", {"table3.json", "table3.md"}},
      {"compare --gains " + g + " --scenario " + s, {"report.md", "comparison.json", "plots"}},
      {"validate --gains " + g + " --ensemble " + e + " --samples 2",
       {"validation.json", "samples.csv", "report.md"}},
      {"sample --ensemble " + e + " --samples 2", {"samples.jsonl"}},
  };
  int n = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.cmd);
    const fs::path out = tmp_ / ("o" + std::to_string(n++));
    fs::create_directories(out);
    std::ofstream(out / "stale.txt") << "another run\n";
    ExpectBadInput(Smctune(c.cmd + " --out " + out.string(), tmp_),
                   "--out " + out.string() + " is not empty: pass --force to replace it");
    EXPECT_TRUE(fs::exists(out / "stale.txt"));
    EXPECT_FALSE(fs::exists(out.string() + ".partial"));
    const CmdResult r = Smctune(c.cmd + " --out " + out.string() + " --force", tmp_);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_FALSE(fs::exists(out / "stale.txt"));  // replaced whole
    EXPECT_FALSE(fs::exists(out.string() + ".partial"));
    for (const std::string& f : c.files) EXPECT_TRUE(fs::exists(out / f)) << f;
    EXPECT_THAT(r.out, HasSubstr("wrote ")) << r.out;
    EXPECT_EQ(r.out.find(".partial"), std::string::npos) << "names the final folder: " << r.out;
    // A run killed half-way leaves DIR.partial: refused without --force.
    const fs::path fresh = tmp_ / ("p" + std::to_string(n));
    fs::create_directories(fresh.string() + ".partial");
    ExpectBadInput(Smctune(c.cmd + " --out " + fresh.string(), tmp_),
                   "an interrupted run is in " + fresh.string() + ".partial");
    EXPECT_FALSE(fs::exists(fresh));
  }
}

TEST_F(CliTest, AWarmStartNeverReturnsASetWorseThanItsStart) {
  WriteShortScenarios();
  const std::string sc = " --scenario " + (tmp_ / "s41.json").string();
  ASSERT_EQ(Smctune("tune" + sc + " --budget 60 --out " + (tmp_ / "a").string(), tmp_).code, 0);
  const Json a = ReadJsonFile((tmp_ / "a" / "gains.json").string());
  const CmdResult r = Smctune("tune" + sc + " --gains " + (tmp_ / "a" / "gains.json").string() +
                                  " --budget 12 --out " + (tmp_ / "b").string(),
                              tmp_);
  ASSERT_EQ(r.code, 0) << r.err;
  const Json b = ReadJsonFile((tmp_ / "b" / "gains.json").string());
  // The start (a's tuned set) is feasible, so it is accepted first and the result can only be
  // at least as good.
  EXPECT_TRUE(b["tuning"]["start_feasible"].get<bool>());
  EXPECT_TRUE(b["tuning"]["found"].get<bool>());
  // Costs are normalised by the base gains (here a's tuned set), so the start costs the weight
  // sum and the result at most that.
  const double start = b["tuning"]["cost"]["paper"].get<double>();
  const double tuned = b["tuning"]["cost"]["tuned"].get<double>();
  EXPECT_LE(tuned, start);
  if (!b["tuning"]["improved_on_start"].get<bool>()) {
    EXPECT_THAT(r.out, HasSubstr("found nothing better than the start point"));
  }
}

TEST_F(CliTest, DesignMetricConstraintsRefuseBadInputAndBindTheTune) {
  WriteShortScenarios();
  const std::string sc = " --scenario " + (tmp_ / "s41.json").string();
  const std::string out = (tmp_ / "out").string();
  ExpectBadInput(Smctune("tune --constraint 'observer_damping>=abc' --out " + out, tmp_),
                 "--constraint \"observer_damping>=abc\": limit must be a finite number > 0");
  ExpectBadInput(Smctune("tune --constraint 'observer_dampin>=0.3' --out " + out, tmp_),
                 "is not one of: ise, iae");
  ExpectBadInput(Smctune("tune --controller SPNFTSM" + sc +
                             " --constraint 'observer_damping>=0.3' --out " + out,
                         tmp_),
                 "observer_damping needs an observer (structure.observer = true), and SPNFTSM "
                 "has structure.observer = false");
  ExpectBadInput(
      // tune runs the differentiator (atd) unless told otherwise.
      Smctune("tune" + sc +
                  " --reference-filter fd --constraint 'differentiator_wn_ts<=0.3' --out " + out,
              tmp_),
      "and RBFDOSPNFTSM has reference_filter = fd");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".partial"));
  // A short tune under observer_damping >= 0.3 (with the observer's damping gains free): the
  // constraint is reported with its value, and the tuned set meets it.
  const CmdResult r = Smctune("tune" + sc +
                                  " --free k3,observer.R,observer.a2,observer.b2 --budget 60 "
                                  "--starts 1 --constraint 'u_max<=50' "
                                  "--constraint 'observer_damping>=0.3' --out " +
                                  out,
                              tmp_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("| design: observer_damping>=0.3 | 0.3 | 0.5 |"));
  const Json g = ReadJsonFile(out + "/gains.json");
  const Json& cv = g["tuning"]["constraint_values"];
  ASSERT_EQ(cv.size(), 2u);
  EXPECT_EQ(cv[1]["constraint"], "design: observer_damping>=0.3");
  EXPECT_EQ(cv[1]["limit"].get<double>(), 0.3);
  EXPECT_NEAR(cv[1]["value_paper"].get<double>(), 0.5, 1e-12);  // Table 2: a2 b2 / 2 sqrt(a1 b1)
  // The recorded value is the closed form of the written gains (docs/spec.md, "Disturbance
  // observer"), capped at 1 for real poles, and it meets the limit.
  const Json& ob = g["observer"];
  const double zeta =
      std::min(1.0, ob["a2"].get<double>() * ob["b2"].get<double>() /
                        (2.0 * std::sqrt(ob["a1"].get<double>() * ob["b1"].get<double>())));
  EXPECT_NEAR(cv[1]["value_tuned"].get<double>(), zeta, 1e-12);
  EXPECT_NEAR(g["tuning"]["design_metrics"]["tuned"]["observer_damping"].get<double>(), zeta,
              1e-12);
  EXPECT_GE(zeta, 0.3 * (1.0 - 1e-6));
  EXPECT_LE(cv[1]["g_tuned"].get<double>(), 1e-6);
  EXPECT_TRUE(g["tuning"]["checks"]["all_passed"].get<bool>());
}

}  // namespace
}  // namespace smctune
