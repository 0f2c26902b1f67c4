#pragma once
// "unknown option --budjet; did you mean --budget?": CLI11 names no near miss, so every
// subcommand's parse error goes through UnknownOptionMessage, which finds the first "--NAME"
// of the command line that the subcommand (or the program) does not register and suggests the
// registered option nearest to it by edit distance.
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace smctune {

/// Levenshtein distance (insertions, deletions and substitutions cost 1).
std::size_t EditDistance(const std::string& a, const std::string& b);
/// The name of names nearest to given ("--budget" for "--budjet"), if it is within
/// max(2, |given| / 3) edits; the first in order on a tie.
std::optional<std::string> NearestName(const std::string& given,
                                       const std::vector<std::string>& names);
/// The long option names ("--budget") sub and its parents register.
std::vector<std::string> RegisteredOptions(const CLI::App& sub);
/// For the first argument args[i] of the form --NAME[=VALUE] that is not an option of sub:
/// "unknown option --NAME; did you mean --NEAREST?" (without the question when no name is
/// near), else nullopt.
std::optional<std::string> UnknownOptionMessage(const CLI::App& sub,
                                                const std::vector<std::string>& args);

}  // namespace smctune
