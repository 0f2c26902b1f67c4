// End-to-end tests of `smctune sample` and `simulate --ensemble`: the written samples, the
// replay of one sample alone, bad input (exit 2, one line, nothing created).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_test_util.hpp"
#include "core/math.hpp"
#include "results/ensemble.hpp"
#include "results/json_io.hpp"

namespace smctune {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

class CliEnsembleTest : public cli_test::TempDirTest {
 protected:
  CliEnsembleTest() : TempDirTest("smctune_ens_") {}
  void SetUp() override {
    TempDirTest::SetUp();
    Write("e.json", R"({"base": {"name": "short", "duration": 1.0},
      "uncertain": {"x0.0": {"dist": "uniform", "low": -0.15, "high": 0.15},
                    "disturbance.amplitude": {"dist": "normal", "mean": 5, "sd": 1,
                                              "low": 3, "high": 7},
                    "noise.seed": {"dist": "seed"}},
      "seed": 3})");
  }
  /// Runs smctune with args; returns the exit code, stderr in err_.
  int Run(const std::string& args) {
    const cli_test::CmdResult r = cli_test::Smctune(args, tmp_);
    err_ = r.err;
    return r.code;
  }
  void ExpectBad(const std::string& args, const std::string& needle) {
    cli_test::ExpectBadInput(cli_test::Smctune(args, tmp_), needle);
  }
  std::vector<Json> Lines(const fs::path& p) {
    std::ifstream in(p);
    std::vector<Json> out;
    for (std::string line; std::getline(in, line);) out.push_back(Json::parse(line));
    return out;
  }
  std::string E() const { return (tmp_ / "e.json").string(); }
  std::string err_;
};

TEST_F(CliEnsembleTest, SampleWritesRangesThatAgreeIndexByIndex) {
  ASSERT_EQ(
      Run("sample --ensemble " + E() + " --first 0 --samples 10 --out " + (tmp_ / "a").string()), 0)
      << err_;
  ASSERT_EQ(
      Run("sample --ensemble " + E() + " --first 7 --samples 1 --out " + (tmp_ / "b").string()), 0)
      << err_;
  const std::vector<Json> a = Lines(tmp_ / "a" / "samples.jsonl");
  const std::vector<Json> b = Lines(tmp_ / "b" / "samples.jsonl");
  ASSERT_EQ(a.size(), 10u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(a[7], b[0]);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i]["index"], i);
    // Each line's scenario is complete and valid, with the drawn values in place.
    const Scenario s = ScenarioFromJson(a[i]["scenario"]);
    EXPECT_EQ(s.x0[0], a[i]["drawn"]["x0.0"].get<double>());
    EXPECT_EQ(s.disturbance.amplitude, a[i]["drawn"]["disturbance.amplitude"].get<double>());
    EXPECT_EQ(s.duration, 1.0);
  }
  EXPECT_EQ(a[7], SampleToJson(DrawSample(LoadEnsembleFile(E()), 7)));
}

TEST_F(CliEnsembleTest, SimulateRunsOneSampleAsItsScenarioFile) {
  ASSERT_EQ(
      Run("sample --ensemble " + E() + " --first 4 --samples 1 --out " + (tmp_ / "s").string()), 0)
      << err_;
  Write("s4.json", Lines(tmp_ / "s" / "samples.jsonl")[0]["scenario"].dump());
  ASSERT_EQ(Run("simulate --ensemble " + E() + " --sample 4 --out " + (tmp_ / "a").string()), 0)
      << err_;
  ASSERT_EQ(
      Run("simulate --scenario " + (tmp_ / "s4.json").string() + " --out " + (tmp_ / "b").string()),
      0)
      << err_;
  const Json a = ReadJsonFile((tmp_ / "a" / "summary.json").string());
  const Json b = ReadJsonFile((tmp_ / "b" / "summary.json").string());
  EXPECT_EQ(a["metrics"], b["metrics"]);
  EXPECT_EQ(a["scenario"]["name"], "short#4");
  EXPECT_EQ(a["ensemble_sample"]["index"], 4);
  EXPECT_EQ(a["ensemble_sample"]["seed"], 3);
  EXPECT_EQ(a["ensemble_sample"]["drawn"]["x0.0"], a["scenario"]["x0"][0]);
}

TEST_F(CliEnsembleTest, BadInputExitsTwoAndCreatesNothing) {
  const std::string out = (tmp_ / "out").string();
  ExpectBad("sample --ensemble " + E() + " --samples 0 --out " + out,
            "--samples = 0 violates 1 <= --samples <= 100000");
  ExpectBad("sample --ensemble " + E() + " --samples 100001 --out " + out,
            "--samples = 100001 violates");
  ExpectBad("sample --ensemble " + E() + " --first -1 --samples 3 --out " + out,
            "--first = -1 violates --first >= 0");
  ExpectBad("sample --ensemble " + E() + " --first 9223372036854775807 --samples 3 --out " + out,
            "runs past the last index");
  Write("bad.json", R"({"base": "paper-4.1", "uncertain": {"plant.lenght": {"dist": "seed"}}})");
  ExpectBad("sample --ensemble " + (tmp_ / "bad.json").string() + " --samples 3 --out " + out,
            "bad.json: uncertain.plant.lenght: the base scenario has no field plant.lenght");
  Write("joint.json", R"({"base": "paper-4.1", "uncertain": {
      "duration": {"dist": "choice", "values": [1.0, 8.0]},
      "metrics.t0": {"dist": "choice", "values": [0.0, 2.0]}}})");
  ExpectBad("sample --ensemble " + (tmp_ / "joint.json").string() + " --samples 50 --out " + out,
            "violates t0 < duration");
  ExpectBad("sample --ensemble " + (tmp_ / "none.json").string() + " --samples 3 --out " + out,
            "cannot open");
  ExpectBad("simulate --ensemble " + E() + " --out " + out, "--ensemble needs --sample I");
  ExpectBad("simulate --sample 3 --out " + out, "--sample needs --ensemble FILE");
  ExpectBad("simulate --ensemble " + E() + " --sample 3 --scenario paper-4.1 --out " + out,
            "--scenario and --ensemble both name the scenario");
  ExpectBad("simulate --ensemble " + E() + " --sample -2 --out " + out,
            "--sample = -2 violates --sample >= 0");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliEnsembleTest, ValidateIsIndependentOfThreadsAndRefusesTrainingSamples) {
  Write("g.json", R"({"controller": "SPNFTSM", "gains": {"k3": 80},
                       "tuning": {"ensemble": {"train": {"first": 0, "samples": 5}}}})");
  const std::string common = "validate --gains " + (tmp_ / "g.json").string() + " --ensemble " +
                             E() + " --first 5 " + "--samples 6 --out ";
  ASSERT_EQ(Run(common + (tmp_ / "v1").string() + " --threads 1"), 0) << err_;
  ASSERT_EQ(Run(common + (tmp_ / "v2").string() + " --threads 2"), 0) << err_;
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  for (const char* f : {"validation.json", "samples.csv", "report.md"})
    EXPECT_EQ(slurp(tmp_ / "v1" / f), slurp(tmp_ / "v2" / f)) << f;
  const Json v = ReadJsonFile((tmp_ / "v1" / "validation.json").string());
  ASSERT_EQ(v["sets"].size(), 2u);
  EXPECT_EQ(v["sets"][0]["id"], "paper");
  EXPECT_EQ(v["sets"][0]["controller"], "SPNFTSM");
  EXPECT_EQ(v["sets"][1]["samples"], 6);
  EXPECT_EQ(v["sets"][1]["train"]["first"], 0);
  EXPECT_EQ(v["ensemble"]["first"], 5);
  const std::string csv = slurp(tmp_ / "v1" / "samples.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 6 * 2);
  EXPECT_THAT(csv, HasSubstr("\n5,paper,"));
  EXPECT_THAT(csv, HasSubstr("x0.0,disturbance.amplitude,noise.seed\n"));
  // The paper row of sample 7 carries the metrics of simulate --ensemble --sample 7.
  ASSERT_EQ(Run("simulate --controller SPNFTSM --ensemble " + E() + " --sample 7 --out " +
                (tmp_ / "s7").string()),
            0)
      << err_;
  const Json s7 = ReadJsonFile((tmp_ / "s7" / "summary.json").string());
  const std::string iae = FormatValue(s7["metrics"]["iae"].get<double>());
  const auto row = csv.find("\n7,paper,ok,");
  ASSERT_NE(row, std::string::npos);
  const std::string line = csv.substr(row + 1, csv.find('\n', row + 1) - row - 1);
  double iae_csv = 0;
  {
    std::stringstream ls(line);
    std::string cell;
    for (int c = 0; c < 5 && std::getline(ls, cell, ','); ++c) iae_csv = std::atof(cell.c_str());
  }
  EXPECT_EQ(iae_csv, s7["metrics"]["iae"].get<double>()) << line << " vs " << iae;
  const std::string md = slurp(tmp_ / "v1" / "report.md");
  EXPECT_THAT(md, HasSubstr("## Verdict"));
  EXPECT_THAT(md, HasSubstr("| set1 (g.json) | paper |"));

  const std::string out = (tmp_ / "bad").string();
  ExpectBad("validate --gains " + (tmp_ / "g.json").string() + " --ensemble " + E() +
                " --first 3 --samples 4 --out " + out,
            "g.json was tuned on samples 0..4 (tuning.ensemble.train), which overlaps the "
            "validation samples 3..6; choose another --first or pass --allow-overlap");
  ExpectBad("validate --gains " + (tmp_ / "g.json").string() + " --ensemble " + E() +
                " --samples 4 --threads 0 --out " + out,
            "--threads = 0 violates 1 <= --threads <= 256");
  ExpectBad("validate --gains " + (tmp_ / "nope.json").string() + " --ensemble " + E() +
                " --samples 4 --out " + out,
            "cannot open");
  Write("long.json", R"({"base": "paper-4.1",
      "uncertain": {"duration": {"dist": "choice", "values": [8.0, 1e6]}}})");
  ExpectBad("validate --gains " + (tmp_ / "g.json").string() + " --ensemble " +
                (tmp_ / "long.json").string() + " --first 10 --samples 20 --out " + out,
            "s with scenario.sample_time = 0.001 s is 1e+09 control periods, above the limit");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(Run("validate --gains " + (tmp_ / "g.json").string() + " --ensemble " + E() +
                " --first 3 --samples 2 --allow-overlap --out " + out),
            0)
      << err_;
}

TEST_F(CliEnsembleTest, RobustTuneIsDeterministicForAnyThreadCountAndRecordsItsTraining) {
  const std::string common = "tune --ensemble " + E() +
                             " --train 3 --aggregate cvar:0.5 --free k3,k4 --budget 14"
                             " --algorithm LN_COBYLA --starts 2 --out ";
  ASSERT_EQ(Run(common + (tmp_ / "t1").string() + " --threads 1"), 0) << err_;
  ASSERT_EQ(Run(common + (tmp_ / "t2").string() + " --threads 2"), 0) << err_;
  Json a = ReadJsonFile((tmp_ / "t1" / "gains.json").string());
  Json b = ReadJsonFile((tmp_ / "t2" / "gains.json").string());
  a["tuning"].erase("provenance");
  b["tuning"].erase("provenance");
  EXPECT_EQ(a.dump(), b.dump());
  // The terminal shows the aggregate the cost read; the samples' rows go to per-sample.csv.
  const cli_test::CmdResult r =
      cli_test::Smctune(common + (tmp_ / "t3").string() + " --constraint 'effort<=2x'", tmp_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("| ensemble[0..2] (cvar:0.5 of 3 samples) | iae |"));
  EXPECT_THAT(r.out, Not(HasSubstr("short#0")));
  EXPECT_THAT(r.out, HasSubstr("per sample: per-sample.csv"));
  const std::string per = cli_test::Slurp(tmp_ / "t3" / "per-sample.csv");
  EXPECT_THAT(per,
              HasSubstr("scenario,group,metric,paper_outcome,tuned_outcome,paper,tuned,ratio\n"));
  EXPECT_THAT(per, HasSubstr("\nshort#2,ensemble[0..2],iae,ok,"));
  // The last progress line names the best cost the summary reports.
  const std::size_t at = r.out.find("\ncost ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const double cost = std::stod(r.out.substr(at + 6));
  const std::size_t last = r.err.rfind("best cost ");
  ASSERT_NE(last, std::string::npos) << r.err;
  EXPECT_NEAR(std::stod(r.err.substr(last + 10)), cost, 5e-5 * cost) << r.err;
  // What it was tuned on, for validate's overlap check and for redrawing the samples.
  const Json& e = a["tuning"]["ensemble"];
  EXPECT_EQ(e["train"]["first"], 0);
  EXPECT_EQ(e["train"]["samples"], 3);
  EXPECT_EQ(e["aggregate"], "cvar:0.5");
  EXPECT_EQ(e["seed"], 3);
  EXPECT_EQ(e["fnv1a64"].get<std::string>().size(), 16u);
  EXPECT_EQ(e["contents"]["seed"], 3);
  // Every set carries the robustness check and its verdict.
  EXPECT_TRUE(a["tuning"]["checks"]["robustness"].contains("tuned_p90_iae"));
  EXPECT_TRUE(a["tuning"]["fragile"].is_boolean());
  // validate refuses the training samples of the set it was given.
  const std::string g = (tmp_ / "t1" / "gains.json").string();
  ExpectBad("validate --gains " + g + " --ensemble " + E() + " --first 2 --samples 3 --out " +
                (tmp_ / "v").string(),
            "was tuned on samples 0..2");
  EXPECT_EQ(Run("validate --gains " + g + " --ensemble " + E() + " --first 3 --samples 3 --out " +
                (tmp_ / "v").string()),
            0)
      << err_;
  // The ensemble's identity: FNV-1a 64 of its compact JSON, the same for the same contents
  // whatever the whitespace; validate records it and finds it the same.
  EXPECT_EQ(e["fnv1a64"], EnsembleContentHash(ReadJsonFile(E())));
  EXPECT_EQ(e["fnv1a64"], EnsembleContentHash(e["contents"]));
  const Json same = ReadJsonFile((tmp_ / "v" / "validation.json").string());
  EXPECT_EQ(same["ensemble"]["fnv1a64"], e["fnv1a64"]);
  EXPECT_EQ(same["sets"][1]["tuned_on"]["same_ensemble"], true);
  EXPECT_THAT(err_, Not(HasSubstr("another ensemble")));
  // Another ensemble (another seed): its samples 0..2 are not the training samples, so they are
  // not refused, and validate says the ensembles differ.
  Json other = ReadJsonFile(E());
  other["seed"] = 4;
  Write("e2.json", other.dump(2));
  const std::string hash2 = EnsembleContentHash(other);
  ASSERT_NE(hash2, e["fnv1a64"].get<std::string>());
  ASSERT_EQ(Run("validate --gains " + g + " --ensemble " + (tmp_ / "e2.json").string() +
                " --first 0 --samples 3 --out " + (tmp_ / "v2").string()),
            0)
      << err_;
  EXPECT_THAT(err_, HasSubstr("was tuned on another ensemble (" + E() + ", fnv1a64 " +
                              e["fnv1a64"].get<std::string>() + ") than "));
  const Json v2 = ReadJsonFile((tmp_ / "v2" / "validation.json").string());
  EXPECT_EQ(v2["sets"][1]["tuned_on"]["same_ensemble"], false);
  EXPECT_THAT(cli_test::Slurp(tmp_ / "v2" / "report.md"),
              HasSubstr("was **tuned on a different ensemble**: " + E() + " (fnv1a64 " +
                        e["fnv1a64"].get<std::string>() + "), not this validation's " +
                        (tmp_ / "e2.json").string() + " (fnv1a64 " + hash2 + ")"));
  ExpectBad(
      "tune --ensemble " + E() + " --train 3 --aggregate cvar:1 --out " + (tmp_ / "bad").string(),
      "cvar:1");
  ExpectBad("tune --ensemble " + E() + " --train 0 --out " + (tmp_ / "bad").string(), "--samples");
  EXPECT_FALSE(fs::exists(tmp_ / "bad"));
}

// One reference filter on both sides: tune records the filter it tuned with (its default,
// kTuneReferenceFilter = atd, for a preset) and validate runs every set's paper set with that
// set's own filter, so the paper set validated is the one tune normalised by.
TEST_F(CliEnsembleTest, TuneOnDefaultsIsValidatedAgainstThePaperWithTheSameFilter) {
  Write("short.json", R"({"name": "short", "duration": 1.0})");
  const std::string t = (tmp_ / "t").string();
  const cli_test::CmdResult r =
      cli_test::Smctune("tune --scenario " + (tmp_ / "short.json").string() +
                            " --free k3 --budget 6 --starts 1 --algorithm LN_COBYLA --out " + t,
                        tmp_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("[tune] RBFDOSPNFTSM (reference filter atd), 1 free parameters"));
  EXPECT_THAT(r.out, HasSubstr("reference filter atd for both the paper's and the tuned gains"));
  const Json g = ReadJsonFile(t + "/gains.json");
  EXPECT_EQ(g["reference_filter"], "atd");
  ASSERT_EQ(Run("validate --gains " + t + "/gains.json --ensemble " + E() + " --samples 2 --out " +
                (tmp_ / "v").string()),
            0)
      << err_;
  const Json v = ReadJsonFile((tmp_ / "v" / "validation.json").string());
  ASSERT_EQ(v["sets"].size(), 2u);
  EXPECT_EQ(v["sets"][0]["id"], "paper");
  EXPECT_EQ(v["sets"][0]["reference_filter"], "atd");  // the preset alone would be fd
  EXPECT_EQ(v["sets"][1]["reference_filter"], "atd");
  EXPECT_THAT(cli_test::Slurp(tmp_ / "v" / "report.md"),
              HasSubstr("Reference filter: atd (every set and its paper set run with the set's "
                        "own filter)."));
  // compare runs the paper's gains with the set's filter too, and says so.
  ASSERT_EQ(Run("compare --scenario " + (tmp_ / "short.json").string() + " --gains " + t +
                "/gains.json --out " + (tmp_ / "c").string()),
            0)
      << err_;
  const Json c = ReadJsonFile((tmp_ / "c" / "comparison.json").string());
  EXPECT_EQ(c["variants"][0]["runs"][0]["set"], "paper");
  EXPECT_EQ(c["variants"][0]["runs"][0]["reference_filter"], "atd");
  EXPECT_THAT(cli_test::Slurp(tmp_ / "c" / "report.md"),
              HasSubstr("reference filter: each set's own (the paper's gains: the first set's, "
                        "atd)"));
  // Two sets of different filters get one paper set each.
  Json fd = g;
  fd["reference_filter"] = "fd";
  fd.erase("differentiator");  // a gain set lists only the parts it uses
  Write("fd.json", fd.dump());
  ASSERT_EQ(Run("validate --gains " + t + "/gains.json --gains " + (tmp_ / "fd.json").string() +
                " --ensemble " + E() + " --samples 2 --out " + (tmp_ / "v2").string()),
            0)
      << err_;
  const Json v2 = ReadJsonFile((tmp_ / "v2" / "validation.json").string());
  ASSERT_EQ(v2["sets"].size(), 4u);
  EXPECT_EQ(v2["sets"][0]["id"], "paper-atd");
  EXPECT_EQ(v2["sets"][1]["id"], "paper-fd");
  EXPECT_EQ(v2["sets"][1]["reference_filter"], "fd");
  EXPECT_EQ(v2["sets"][2]["paper"], "paper-atd");
  EXPECT_EQ(v2["sets"][3]["paper"], "paper-fd");
}

TEST_F(CliEnsembleTest, ValidateWritesPlotsAndCompareAddsItsHeldOutVerdict) {
  Write("g.json", R"({"controller": "SPNFTSM", "gains": {"k3": 80}})");
  Write("g2.json", R"({"controller": "SPNFTSM", "gains": {"k3": 90}})");
  Write("short.json", R"({"name": "short", "duration": 1.0})");
  const std::string g = (tmp_ / "g.json").string(), v = (tmp_ / "v").string();
  ASSERT_EQ(Run("validate --gains " + g + " --ensemble " + E() + " --samples 6 --out " + v), 0)
      << err_;
  const Json val = ReadJsonFile(v + "/validation.json");
  std::vector<std::string> figs;
  for (const Json& f : val["plots"]["figures"]) {
    figs.push_back(f["name"].get<std::string>());
    EXPECT_TRUE(fs::exists(tmp_ / "v" / f["script"].get<std::string>())) << f.dump();
    if (f["png"].is_string()) {
      EXPECT_TRUE(fs::exists(tmp_ / "v" / f["png"].get<std::string>()));
    }
  }
  EXPECT_EQ(figs, (std::vector<std::string>{"iae_cdf", "iae_paired_set1", "influence_set1",
                                            "effort_tv_u_box"}));
  // One data row per successful sample (CDF) and per paired sample (paired).
  auto rows = [&](const char* f) {
    std::ifstream in(tmp_ / "v" / "plots" / f);
    long n = 0;
    for (std::string line; std::getline(in, line);) n += !line.empty() && line[0] != '#';
    return n;
  };
  EXPECT_EQ(rows("cdf_paper.dat"), val["sets"][0]["ok"].get<long>());
  EXPECT_EQ(rows("paired_set1.dat"), val["sets"][1]["influence"]["n"].get<long>());
  EXPECT_EQ(val["sets"][1]["influence"]["spearman"].size(), 3u);  // the three drawn paths
  EXPECT_EQ(val["sets"][1]["gain_set_fnv1a64"].get<std::string>().size(), 16u);

  const std::string cmp = "compare --scenario " + (tmp_ / "short.json").string() + " --gains ";
  const std::string c = (tmp_ / "c").string();
  ASSERT_EQ(Run(cmp + g + " --validation " + v + " --out " + c), 0) << err_;
  const Json cj = ReadJsonFile(c + "/comparison.json");
  EXPECT_EQ(cj["validation"]["sets"][0]["set"], "set1");
  EXPECT_EQ(cj["validation"]["sets"][0]["validation_set"], "set1");
  EXPECT_EQ(cj["validation"]["report"], "../v/report.md");
  EXPECT_EQ(cj["validation"]["sets"][0]["iae_win_rate"], val["sets"][1]["win_rate"]["iae"]);
  std::ifstream in(tmp_ / "c" / "report.md");
  std::stringstream md;
  md << in.rdbuf();
  EXPECT_THAT(md.str(), HasSubstr("## Held-out validation\n\nFrom [" + v + "](../v/report.md)"));
  EXPECT_THAT(md.str(), HasSubstr("| set1 (g.json) | set1 (g.json) | paper | "));
  // compare shows validate's verdict (results/verdict_rule.hpp), not a second one.
  EXPECT_EQ(cj["validation"]["sets"][0]["verdict"], val["sets"][1]["verdict"]);
  EXPECT_THAT(md.str(),
              HasSubstr(" | **" + val["sets"][1]["verdict"]["text"].get<std::string>() + "** | "));
  // A user limit on the held-out p90 enters the verdict and validation.json.
  ASSERT_EQ(Run("validate --gains " + g + " --ensemble " + E() +
                " --samples 6 --constraint 'effort<=100x' --constraint 'iae<=100x' --out " +
                (tmp_ / "vu").string()),
            0)
      << err_;
  const Json vu = ReadJsonFile((tmp_ / "vu" / "validation.json").string());
  EXPECT_EQ(vu["user_constraints"], Json({"effort<=100x", "iae<=100x"}));
  ASSERT_EQ(vu["sets"][1]["verdict"]["limits"].size(), 2u);
  EXPECT_EQ(vu["sets"][1]["verdict"]["limits"][0]["source"], "user");
  // The constraints a set was tuned under are its limits (their text as recorded).
  Write("gc.json", R"({"controller": "SPNFTSM", "gains": {"k3": 80},
                       "tuning": {"constraints": ["effort<=2.5x", "u_max<=40"]}})");
  ASSERT_EQ(Run("validate --gains " + (tmp_ / "gc.json").string() + " --ensemble " + E() +
                " --samples 2 --out " + (tmp_ / "vc").string()),
            0)
      << err_;
  const Json vc = ReadJsonFile((tmp_ / "vc" / "validation.json").string());
  EXPECT_EQ(vc["sets"][1]["constraints"], Json({"effort<=2.5x", "u_max<=40"}));
  const Json& lim = vc["sets"][1]["verdict"]["limits"];
  ASSERT_EQ(lim.size(), 3u);  // effort and u_max as tuned, iae by default
  EXPECT_EQ(lim[0]["constraint"], "effort<=2.5x");
  EXPECT_EQ(lim[0]["source"], "tuned");
  EXPECT_EQ(lim[1]["reading"], vc["sets"][1]["metrics"]["u_max"]["p90"]);
  EXPECT_EQ(lim[2]["constraint"], "iae<=1x");

  // Bad input: one line, exit 2, nothing created.
  const std::string bad = (tmp_ / "bad").string();
  ExpectBad("validate --gains " + g + " --ensemble " + E() +
                " --samples 6 --constraint 'effort<=0x' --out " + bad,
            "--constraint \"effort<=0x\": limit must be a finite number > 0");
  ExpectBad("validate --gains " + g + " --ensemble " + E() +
                " --samples 6 --constraint 'observer_damping>=0.3' --out " + bad,
            "--constraint \"observer_damping>=0.3\": a design metric is a property of the gains");
  Write("gbad.json", R"({"controller": "SPNFTSM", "tuning": {"constraints": ["effort<=0x"]}})");
  ExpectBad("validate --gains " + (tmp_ / "gbad.json").string() + " --ensemble " + E() +
                " --samples 6 --out " + bad,
            "gbad.json: tuning.constraints: --constraint \"effort<=0x\": limit must be a finite "
            "number > 0");
  ExpectBad(cmp + g + " --validation " + (tmp_ / "nope").string() + " --out " + bad,
            "--validation " + (tmp_ / "nope").string() + ": no such folder");
  ExpectBad(cmp + g + " --validation " + (tmp_ / "c").string() + " --out " + bad,
            "validation.json does not exist (not a `smctune validate --out` folder)");
  fs::create_directories(tmp_ / "fake");
  Write("fake/validation.json", R"({"report": "smctune compare", "sets": []})");
  ExpectBad(cmp + g + " --validation " + (tmp_ / "fake").string() + " --out " + bad,
            "is not a smctune validate report");
  Write("fake/validation.json", R"({"report": "smctune validate", "sets": []})");
  ExpectBad(cmp + g + " --validation " + (tmp_ / "fake").string() + " --out " + bad,
            "fake/validation.json: ensemble.file must be a string");
  ExpectBad(cmp + (tmp_ / "g2.json").string() + " --validation " + v + " --out " + bad,
            "set1 (g2.json) (gain set ");
  ExpectBad(cmp + (tmp_ / "g2.json").string() + " --validation " + v + " --out " + bad,
            ") was not validated there (it holds: set1 (g.json) " +
                val["sets"][1]["gain_set_fnv1a64"].get<std::string>() +
                "); run validate with the same --gains");
  EXPECT_FALSE(fs::exists(bad));
}

}  // namespace
}  // namespace smctune
