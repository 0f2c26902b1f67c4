// The report page in a real browser: small studies of every kind, `smctune report` over them,
// then headless Chromium opens index.html from file:// and the test fails on any console error,
// uncaught exception, failed resource load or request that is not a local file, and unless every
// figure drew (a non-empty SVG or canvas) in the number the studies imply. It saves a screenshot
// of the top of the page (report_browser.png in the working directory, or
// $SMCTUNE_REPORT_SCREENSHOT). Skipped, saying why, without a browser or the page's libraries.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <iostream>

#include "browser_cdp.hpp"
#include "cli_test_util.hpp"
#include "results/html_report.hpp"
#include "results/json_io.hpp"

namespace smctune {
namespace {

using browser_test::DecodeBase64;
using browser_test::FindChromium;
using browser_test::HeadlessBrowser;
using cli_test::CmdResult;
using cli_test::Smctune;
using cli_test::TempDirTest;
namespace fs = std::filesystem;

// Counts the figures whose SVG holds a mark outside its axes or whose canvas has a painted pixel.
constexpr const char* kCheckFigures = R"js(
(function () {
  var figs = document.querySelectorAll('figure.smc-figure'), drawn = 0, empty = [];
  Array.prototype.forEach.call(figs, function (f) {
    var ok = false;
    f.querySelectorAll('svg').forEach(function (svg) {
      var b = svg.getBoundingClientRect();
      var marks = Array.prototype.filter.call(svg.querySelectorAll('circle, rect, path, line'),
          function (e) {
            return !e.closest('.smc-axis') && !e.closest('clipPath') && !e.closest('.smc-brush');
          });
      if (b.width > 0 && b.height > 0 && marks.length > 0) ok = true;
    });
    f.querySelectorAll('canvas').forEach(function (c) {
      if (!c.width || !c.height) return;
      var d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      for (var i = 3; i < d.length; i += 4) if (d[i] !== 0) { ok = true; break; }
    });
    if (ok) drawn += 1; else empty.push(f.id);
  });
  return JSON.stringify({figures: figs.length, drawn: drawn, empty: empty,
                         report: window.smctuneReport || null});
})()
)js";

class ReportBrowser : public TempDirTest {
 protected:
  ReportBrowser() : TempDirTest("smctune_browser_") {}

  // The browser and the report's libraries, or why the test cannot run here.
  static std::string FindBrowser(std::string* chromium) {
    const std::optional<std::string> found = FindChromium();
    if (!found) return "no chromium on PATH (Debian: apt-get install chromium)";
    *chromium = *found;
    try {
      CheckReportLibraries();
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  }
  // A blank page of b, attached: its session id.
  static std::string NewPage(HeadlessBrowser& b) {
    const std::string target =
        b.Call("Target.createTarget", {{"url", "about:blank"}})["targetId"].get<std::string>();
    return b.Call("Target.attachToTarget", {{"targetId", target}, {"flatten", true}})["sessionId"]
        .get<std::string>();
  }

  void Run(const std::string& args) {
    const CmdResult r = Smctune(args, tmp_);
    ASSERT_EQ(r.code, 0) << "smctune " << args << "\n" << r.err;
  }
};

TEST_F(ReportBrowser, PageOpensOfflineAndDrawsEveryFigure) {
  std::string chromium;
  if (const std::string why = FindBrowser(&chromium); !why.empty()) GTEST_SKIP() << why;
  const std::string t = tmp_.string(), src = SMCTUNE_SOURCE_DIR;
  // One small study of each kind (a few seconds each).
  const std::string study[] = {
      // BOBYQA leaves the paper's gains within this budget (COBYLA's first 40 points do not, and
      // a tune that finds nothing better returns the paper's set: no influence figure then).
      "tune --scenario paper-4.1 --algorithm LN_BOBYQA --budget 150 --starts 2 --threads 2 "
      "--out " +
          t + "/tune",
      "validate --gains " + t + "/tune/gains.json --ensemble " + src +
          "/examples/ensembles/pendulum-robust.json --first 1000 --samples 24 --out " + t +
          "/validate",
      "compare --gains " + t + "/tune/gains.json --scenario paper-4.1 --scenario paper-4.2:atd " +
          "--out " + t + "/compare",
      "pareto --scenario paper-4.1 --budget 48 --out " + t + "/pareto",
      "sensitivity --gains " + t + "/tune/gains.json --morris-trajectories 2 --out " + t +
          "/sensitivity",
      "report " + t + "/tune " + t + "/validate " + t + "/compare " + t + "/pareto " + t +
          "/sensitivity --out " + t + "/page"};
  for (const std::string& args : study) ASSERT_NO_FATAL_FAILURE(Run(args));
  const Json tuned = ReadJsonFile((tmp_ / "tune" / "gains.json").string());
  ASSERT_LT(tuned["tuning"]["cost"]["tuned"].get<double>(),
            tuned["tuning"]["cost"]["paper"].get<double>())
      << "the tune must leave the paper's gains for the influence figure to have a spread";
  // tune: convergence, bounds, parallel; compare: angle, error, input, sliding, observer per
  // variant (RBFDOSPNFTSM has an observer); validate: CDF, paired and influence of the one set,
  // box plots; pareto: front, gains; sensitivity: local, Morris.
  const int expected = 3 + 2 * 5 + 4 + 2 + 2;
  const std::string html = cli_test::Slurp(tmp_ / "page" / "index.html");
  std::size_t in_html = 0;
  for (std::size_t p = html.find("<figure class=\"smc-figure\""); p != std::string::npos;
       p = html.find("<figure class=\"smc-figure\"", p + 1))
    ++in_html;
  EXPECT_EQ(in_html, static_cast<std::size_t>(expected));

  Json state;
  std::vector<Json> events;
  {
    HeadlessBrowser b(chromium, tmp_ / "profile", tmp_ / "chromium.log");
    const std::string s = NewPage(b);
    for (const char* domain : {"Runtime.enable", "Log.enable", "Network.enable", "Page.enable"})
      b.Call(domain, Json::object(), s);
    b.Call("Emulation.setDeviceMetricsOverride",
           {{"width", 1280}, {"height", 1600}, {"deviceScaleFactor", 1}, {"mobile", false}}, s);
    const std::string url = "file://" + fs::absolute(tmp_ / "page" / "index.html").string();
    b.Call("Page.navigate", {{"url", url}}, s);
    // The page's script sets window.smctuneReport once every figure is drawn.
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < end) {
      const Json r =
          b.Call("Runtime.evaluate", {{"expression", kCheckFigures}, {"returnByValue", true}}, s);
      state = Json::parse(r["result"].value("value", std::string("{}")));
      if (state.contains("report") && !state["report"].is_null()) break;
      ::usleep(200000);
    }
    const Json shot = b.Call("Page.captureScreenshot", {{"format", "png"}}, s);
    const char* env = std::getenv("SMCTUNE_REPORT_SCREENSHOT");
    const fs::path png =
        env != nullptr && *env != '\0' ? fs::path(env) : fs::path("report_browser.png");
    std::ofstream(png, std::ios::binary) << DecodeBase64(shot["data"].get<std::string>());
    std::cout << "screenshot: " << fs::absolute(png).string() << "\n";
    EXPECT_GT(fs::file_size(png), 20000u) << "a screenshot of a drawn page";
    events = b.events();
  }
  ASSERT_TRUE(state.contains("report") && !state["report"].is_null())
      << "the page's script did not finish: " << state.dump();
  EXPECT_EQ(state["figures"].get<int>(), expected);
  EXPECT_EQ(state["drawn"].get<int>(), expected) << "not drawn: " << state["empty"].dump();
  EXPECT_EQ(state["report"]["rendered"].get<int>(), expected) << state["report"].dump();
  EXPECT_TRUE(state["report"]["failed"].empty()) << state["report"].dump();
  // Every console error, exception, failed load or non-local request is a failure.
  int requests = 0;
  for (const Json& e : events) {
    const std::string m = e.value("method", std::string());
    const Json& p = e.contains("params") ? e["params"] : Json();
    if (m == "Runtime.exceptionThrown") ADD_FAILURE() << "exception: " << p.dump();
    if (m == "Runtime.consoleAPICalled" &&
        (p.value("type", std::string()) == "error" || p.value("type", std::string()) == "assert"))
      ADD_FAILURE() << "console error: " << p.dump();
    if (m == "Log.entryAdded" && p["entry"].value("level", std::string()) == "error")
      ADD_FAILURE() << "log error: " << p.dump();
    if (m == "Network.loadingFailed") ADD_FAILURE() << "failed load: " << p.dump();
    if (m == "Network.requestWillBeSent") {
      ++requests;
      const std::string u = p["request"].value("url", std::string());
      if (u.rfind("file://", 0) != 0 && u.rfind("data:", 0) != 0)
        ADD_FAILURE() << "a request that is not a local file: " << u;
    }
  }
  // index.html, the page's script and style, the two libraries and dygraphs' style.
  EXPECT_GE(requests, 6);
}

// Names and unit labels are text on the page, never markup: a gains file and scenario units
// carrying elements with handlers and a script-closing tag are drawn without one of them ever
// entering the DOM or running (dygraphs puts axis labels in as HTML; the page escapes them).
TEST_F(ReportBrowser, HostileLabelsStayText) {
  std::string chromium;
  if (const std::string why = FindBrowser(&chromium); !why.empty()) GTEST_SKIP() << why;
  const std::string hostile = "<img src=x onerror=window.__pwned=1><b class=pwn>b</b>";
  const std::string gains = "<img src=x onerror=window.__pwned=3><b class=pwn>g.json";  // no '/'

  std::ofstream(tmp_ / gains) << R"({"controller": "SPNFTSM", "gains": {"k3": 80}})";
  std::ofstream(tmp_ / "sc.json") << R"({"name": "x<\/script><b class=pwn>s</b>", "duration": 0.2,
      "units": {"x1": ")" << hostile
                                  << R"(", "u": "<svg onload=window.__pwned=2>"}})";
  const std::string t = tmp_.string();
  ASSERT_NO_FATAL_FAILURE(Run("compare --gains '" + t + "/" + gains + "' --scenario " + t +
                              "/sc.json --out " + t + "/compare"));
  ASSERT_NO_FATAL_FAILURE(Run("report " + t + "/compare --out " + t + "/page"));
  Json state;
  {
    HeadlessBrowser b(chromium, tmp_ / "profile", tmp_ / "chromium.log");
    const std::string s = NewPage(b);
    b.Call("Runtime.enable", Json::object(), s);
    b.Call("Page.navigate",
           {{"url", "file://" + fs::absolute(tmp_ / "page" / "index.html").string()}}, s);
    const char* check = R"js(JSON.stringify({done: !!window.smctuneReport,
        pwned: window.__pwned || 0, elements: document.querySelectorAll('img, .pwn').length,
        text: document.body.textContent.indexOf('onerror=window.__pwned=1') >= 0}))js";
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < end) {
      const Json r =
          b.Call("Runtime.evaluate", {{"expression", check}, {"returnByValue", true}}, s);
      state = Json::parse(r["result"].value("value", std::string("{}")));
      if (state.value("done", false)) break;
      ::usleep(200000);
    }
    // Hover over a dygraph so that its legend draws the series names.
    b.Call("Input.dispatchMouseEvent", {{"type", "mouseMoved"}, {"x", 300}, {"y", 300}}, s);
    ::usleep(300000);
    state = Json::parse(
        b.Call("Runtime.evaluate", {{"expression", check}, {"returnByValue", true}}, s)["result"]
            .value("value", std::string("{}")));
  }
  EXPECT_TRUE(state.value("done", false)) << state.dump();
  EXPECT_EQ(state.value("pwned", -1), 0) << state.dump();
  EXPECT_EQ(state.value("elements", -1), 0) << state.dump();
  EXPECT_TRUE(state.value("text", false)) << "the names are shown as text: " << state.dump();
}

}  // namespace
}  // namespace smctune
