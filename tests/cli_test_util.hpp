#pragma once
// Shared by the tests that run the smctune executable (test_cli.cpp, test_cli_ensemble.cpp,
// test_cli_bad_inputs.cpp): run it with captured stdout and stderr, and check the bad-input
// contract (exit code 2, one line on stderr naming what is wrong).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "results/json_io.hpp"
#include "temp_dir.hpp"

#ifndef SMCTUNE_EXE
#error "SMCTUNE_EXE must name the smctune executable"
#endif

namespace smctune::cli_test {

namespace fs = std::filesystem;

struct CmdResult {
  int code = -1;  ///< exit status; -1 if the child was killed by a signal
  std::string out, err;
};

inline std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs smctune with args (a shell-quoted string), capturing stdout and stderr into files in
/// `tmp` (stdout.txt, stderr.txt). env: "NAME=value " assignments put before the command;
/// cwd: when not empty, the command runs there (so relative default outputs land inside it).
inline CmdResult Smctune(const std::string& args, const fs::path& tmp, const std::string& env = "",
                         const fs::path& cwd = {}) {
  const fs::path o = tmp / "stdout.txt", e = tmp / "stderr.txt";
  std::string cmd = env + std::string(SMCTUNE_EXE) + " " + args + " >" + o.string() + " 2>" +
                    e.string() + " </dev/null";
  if (!cwd.empty()) cmd = "cd '" + cwd.string() + "' && " + cmd;
  const int st = std::system(cmd.c_str());
  CmdResult r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.out = Slurp(o);
  r.err = Slurp(e);
  return r;
}

/// gains.json without its provenance block (wall times, thread count, resumed evaluations).
inline std::string WithoutProvenance(const fs::path& p) {
  Json j = ReadJsonFile(p.string());
  j["tuning"].erase("provenance");
  return j.dump();
}

/// Exit code 2 and one line on stderr that contains needle.
inline void ExpectBadInput(const CmdResult& r, const std::string& needle) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, ::testing::HasSubstr(needle));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;  // one line
}

/// A fresh temporary folder named after the running test, removed at the end.
using test_util::TempDirTest;

}  // namespace smctune::cli_test
