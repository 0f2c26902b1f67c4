// Option suggestions (cli/cli_suggest.hpp): the edit distance and the nearest-name rule; the
// messages of the executable are rows of test_cli_bad_inputs.cpp.
#include <gtest/gtest.h>

#include "cli/cli_suggest.hpp"

namespace smctune {
namespace {

TEST(CliSuggest, EditDistanceCountsInsertionsDeletionsAndSubstitutions) {
  EXPECT_EQ(EditDistance("", ""), 0u);
  EXPECT_EQ(EditDistance("abc", ""), 3u);
  EXPECT_EQ(EditDistance("", "ab"), 2u);
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(EditDistance("--budjet", "--budget"), 1u);
  EXPECT_EQ(EditDistance("--sampels", "--samples"), 2u);  // a swap is two edits
  EXPECT_EQ(EditDistance("flaw", "lawn"), 2u);
}

TEST(CliSuggest, NearestNameWithinAThirdOfTheLength) {
  const std::vector<std::string> names = {"--budget", "--seed", "--starts", "--scenario"};
  EXPECT_EQ(NearestName("--budjet", names), "--budget");
  EXPECT_EQ(NearestName("--sed", names), "--seed");
  EXPECT_EQ(NearestName("--scenaro", names), "--scenario");
  EXPECT_EQ(NearestName("--no-such-flag", names), std::nullopt);
  EXPECT_EQ(NearestName("--x", {}), std::nullopt);
  // A tie goes to the first in order.
  EXPECT_EQ(NearestName("--sta", {"--stb", "--stc"}), "--stb");
}

}  // namespace
}  // namespace smctune
