// `smctune report` and `--report` through the executable: the page folder, what the terminal
// says, and bad input (exit 2, one line, nothing created).
#include "cli_test_util.hpp"

namespace smctune::cli_test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

class ReportCli : public TempDirTest {
 protected:
  ReportCli() : TempDirTest("smctune_report_cli_") {}

  // A small validate folder: the tuned paper-4.1 set against the paper's gains on 4 samples.
  std::string Validate(const std::string& name, const std::string& extra = "") {
    const std::string src = SMCTUNE_SOURCE_DIR;
    const CmdResult r = Smctune("validate --gains " + src +
                                    "/results/gains/rbfdospnftsm-paper-4.1.json --ensemble " + src +
                                    "/examples/ensembles/pendulum-robust.json --first 1000 "
                                    "--samples 4 --out " +
                                    (tmp_ / name).string() + " " + extra,
                                tmp_);
    EXPECT_EQ(r.code, 0) << r.err;
    return (tmp_ / name).string();
  }
  bool Exists(const std::string& name) const { return fs::exists(tmp_ / name); }
};

TEST_F(ReportCli, WritesOnePageWithItsLibrariesAndSaysWhereAndWhat) {
  const std::string v = Validate("v");
  const CmdResult r = Smctune("report " + v + " --out " + (tmp_ / "page").string(), tmp_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("/page/index.html: 1 section(s), 4 figure(s); open file://"));
  EXPECT_THAT(r.out, HasSubstr("Held-out validation: set1 (rbfdospnftsm-paper-4.1.json) "));
  EXPECT_THAT(r.out, HasSubstr("against paper on held-out samples, IAE win rate "));
  for (const char* f : {"index.html", "smctune-report.js", "smctune-report.css",
                        "lib/dygraph.min.js", "lib/dygraph.min.css", "lib/d3.min.js"})
    EXPECT_TRUE(Exists(std::string("page/") + f)) << f;
  EXPECT_FALSE(Exists("page.partial"));
  const std::string html = Slurp(tmp_ / "page" / "index.html");
  EXPECT_THAT(html, HasSubstr("<script src=\"lib/d3.min.js\"></script>"));
  EXPECT_THAT(html, Not(HasSubstr("http://")));
  EXPECT_THAT(html, Not(HasSubstr("https://")));
  // The same folders give the same page.
  ASSERT_EQ(Smctune("report " + v + " --out " + (tmp_ / "again").string(), tmp_).code, 0);
  EXPECT_EQ(Slurp(tmp_ / "again" / "index.html"), html);
  // A second run into a written folder needs --force, which replaces it.
  ExpectBadInput(Smctune("report " + v + " --out " + (tmp_ / "page").string(), tmp_), "not empty");
  EXPECT_EQ(Smctune("report " + v + " --out " + (tmp_ / "page").string() + " --force", tmp_).code,
            0);
}

TEST_F(ReportCli, BadInputIsOneLineAndCreatesNothing) {
  const std::string v = Validate("v");
  fs::create_directories(tmp_ / "empty");
  fs::create_directories(tmp_ / "bad");
  Write("bad/validation.json", "{\"report\": ");
  fs::create_directories(tmp_ / "other");
  Write("other/validation.json", "{\"report\": \"smctune compare\"}");
  fs::create_directories(tmp_ / "js");
  Write("file", "x");
  const std::string R = " --out " + (tmp_ / "R").string();
  const struct {
    std::string args, env, needle;
  } rows[] = {
      {"report" + R, "", "dirs is required"},
      {"report " + (tmp_ / "missing").string() + R, "", "is not a folder"},
      {"report " + (tmp_ / "empty").string() + R, "", "holds none of comparison.json"},
      {"report " + v + " " + v + "/." + R, "", "is given twice"},
      {"report " + v + " --out " + v, "", "is one of the study folders it reads"},
      {"report " + (tmp_ / "bad").string() + R, "", "bad/validation.json"},
      {"report " + (tmp_ / "other").string() + R, "", "is not the output of smctune validate"},
      {"report " + v + R, "SMCTUNE_JAVASCRIPT_DIR=" + (tmp_ / "js").string() + " ",
       "install the Debian package libjs-dygraphs"},
      {"report " + v + " --out " + (tmp_ / "file" / "R").string(), "", "file/R"},
  };
  for (const auto& row : rows) {
    SCOPED_TRACE(row.args);
    ExpectBadInput(Smctune(row.args, tmp_, row.env), row.needle);
    EXPECT_FALSE(Exists("R"));
    EXPECT_FALSE(Exists("R.partial"));
  }
}

TEST_F(ReportCli, ReportOptionWritesThePageOnceTheCommandHasWritten) {
  // Bare: into the command's own folder.
  const std::string v = Validate("v", "--report");
  EXPECT_TRUE(Exists("v/report/index.html"));
  EXPECT_TRUE(Exists("v/report/lib/dygraph.min.js"));
  EXPECT_TRUE(Exists("v/validation.json"));
  // With a value: that folder.
  Validate("w", "--report " + (tmp_ / "wpage").string());
  EXPECT_TRUE(Exists("wpage/index.html"));
  EXPECT_FALSE(Exists("w/report"));
  // Refused before the command runs: nothing of the command's is written either.
  const std::string src = SMCTUNE_SOURCE_DIR;
  const std::string val =
      "validate --gains " + src + "/results/gains/rbfdospnftsm-paper-4.1.json --ensemble " + src +
      "/examples/ensembles/pendulum-robust.json --samples 4 --out " + (tmp_ / "x").string();
  ExpectBadInput(Smctune(val + " --report " + (tmp_ / "x").string(), tmp_),
                 "is the command's own --out folder");
  ExpectBadInput(Smctune(val + " --report " + (tmp_ / "wpage").string(), tmp_),
                 "exists and is not empty");
  fs::create_directories(tmp_ / "js");
  ExpectBadInput(
      Smctune(val + " --report", tmp_, "SMCTUNE_JAVASCRIPT_DIR=" + (tmp_ / "js").string() + " "),
      "libjs-dygraphs");
  EXPECT_FALSE(Exists("x"));
  EXPECT_FALSE(Exists("x.partial"));
  ExpectBadInput(
      Smctune("pareto --pick knee --from " + v + " --out " + (tmp_ / "y").string() + " --report",
              tmp_),
      "--report needs a front");
  EXPECT_FALSE(Exists("y"));
}

}  // namespace
}  // namespace smctune::cli_test
