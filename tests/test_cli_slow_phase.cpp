// cli/slow_phase.hpp: a long phase is announced after its first delay and then at every
// interval; a phase that ends sooner prints nothing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <thread>

#include "cli/slow_phase.hpp"

namespace smctune {
namespace {

using namespace std::chrono_literals;

TEST(SlowPhaseNotice, APhaseThatEndsSoonerPrintsNothing) {
  std::ostringstream out;
  { const SlowPhaseNotice notice(&out, "[tune] set-up", 10s, 10s); }
  EXPECT_EQ(out.str(), "");
  {
    const SlowPhaseNotice quiet(nullptr, "[tune] set-up", 1ms, 1ms);
    std::this_thread::sleep_for(20ms);
  }
}

TEST(SlowPhaseNotice, ALongPhaseIsAnnouncedAndThenRepeated) {
  std::ostringstream out;
  {
    const SlowPhaseNotice notice(&out, "[tune] set-up", 10ms, 20ms);
    std::this_thread::sleep_for(200ms);  // at least the first notice and a repeat
  }
  const std::string s = out.str();
  EXPECT_GE(std::count(s.begin(), s.end(), '\n'), 2) << s;
  EXPECT_EQ(s.rfind("[tune] set-up (0 s)\n", 0), 0u) << s;  // whole lines, the time in seconds
  // Nothing after the phase ended.
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(out.str(), s);
}

}  // namespace
}  // namespace smctune
