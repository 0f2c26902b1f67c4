// Shared fixture and helpers of the `smctune compare` tests (test_compare*.cpp).
#pragma once

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "cli/cli_compare.hpp"
#include "core/math.hpp"
#include "results/checks_json.hpp"
#include "results/compare_report.hpp"
#include "results/json_io.hpp"
#include "results/plots.hpp"
#include "results/run_io.hpp"
#include "temp_dir.hpp"

namespace smctune {
namespace compare_test {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

inline std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void WriteText(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

inline std::string Fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// A temporary directory with two short scenarios (0.5 s; one with the noisy paper-4.2
// reference) and a modified gain set carrying a "tuning" annotation.
struct Fixture {
  test_util::TempDir tmp;
  fs::path dir;
  std::string s41, s42, gains;
  CompareArgs args;

  explicit Fixture(const std::string& tag) : tmp("smctune_compare_" + tag + "_"), dir(tmp.path()) {
    s41 = (dir / "short41.json").string();
    s42 = (dir / "short42.json").string();
    gains = (dir / "tuned.json").string();
    WriteText(s41, R"({"name": "short41", "duration": 0.5})");
    WriteText(s42, R"({"name": "short42", "duration": 0.5, "reference": {"type": "paper-eq58"},
                      "noise": {"eta": 1e-4, "seed": 3}})");
    Json g = GainSetToJson(PaperPreset(PaperController::kRbfdospnftsm));
    g["gains"]["k3"] = 150.0;
    g["gains"]["alpha2"] = 0.03;
    g["tuning"] = {
        {"checks", {{"all_passed", true}}},
        {"provenance", {{"pipeline", "GN_TEST_PIPE"}, {"evaluations", 4242}, {"seed", 77}}}};
    WriteText(gains, g.dump(2));
    args.gains_files = {gains};
    args.scenarios = {s41, s42 + ":atd", s42 + ":fd"};
    args.out_dir = (dir / "out").string();
  }
};

// Every string the report may print for a JSON number under j.
inline void CollectFormatted(const Json& j, std::set<std::string>& out) {
  if (j.is_object() || j.is_array()) {
    for (const Json& x : j) CollectFormatted(x, out);
    return;
  }
  if (!j.is_number()) return;
  out.insert(FormatJsonNumber(j));
  out.insert(FormatTableNumber(j));
  if (j.is_number_float()) {
    out.insert(FormatPercent(j.get<double>()));
    out.insert(FormatPercent(j.get<double>(), false));
  }
}

inline std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string c;
  std::getline(ss, c, '|');  // before the first bar
  while (std::getline(ss, c, '|')) {
    const auto b = c.find_first_not_of(' ');
    const auto e = c.find_last_not_of(' ');
    cells.push_back(b == std::string::npos ? "" : c.substr(b, e - b + 1));
  }
  return cells;
}

inline bool IsNumberCell(std::string c) {
  if (c.size() > 4 && c.substr(0, 2) == "**" && c.substr(c.size() - 2) == "**")
    c = c.substr(2, c.size() - 4);
  if (!c.empty() && c.back() == '%') c.pop_back();
  if (c.empty()) return false;
  char* end = nullptr;
  std::strtod(c.c_str(), &end);
  return *end == '\0';
}

inline std::string StripBold(std::string c) {
  if (c.size() > 4 && c.substr(0, 2) == "**") c = c.substr(2, c.size() - 4);
  return c;
}

inline std::vector<std::string> Lines(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string l;
  while (std::getline(ss, l)) out.push_back(l);
  return out;
}

// The comparison of the fixture computed in-process (no files).
inline Json ComputeComparison(const CompareArgs& a, std::string* md) {
  CompareData d = PrepareCompare(a);
  RunCompareSimulations(d);
  const Json j = ComparisonJson(d, PlotOutput{});
  *md = CompareReportMarkdown(j);
  return j;
}

}  // namespace compare_test
using namespace compare_test;  // NOLINT: shared test helpers
}  // namespace smctune
