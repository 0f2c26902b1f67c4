// Suggestions for mistyped options (cli/cli_suggest.hpp).
#include "cli/cli_suggest.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <numeric>

namespace smctune {

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];  // row[i-1][j-1]
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::optional<std::string> NearestName(const std::string& given,
                                       const std::vector<std::string>& names) {
  const std::size_t limit = std::max<std::size_t>(2, given.size() / 3);
  std::optional<std::string> best;
  std::size_t best_d = limit + 1;
  for (const std::string& n : names) {
    const std::size_t d = EditDistance(given, n);
    if (d < best_d) {
      best_d = d;
      best = n;
    }
  }
  return best;
}

std::vector<std::string> RegisteredOptions(const CLI::App& sub) {
  std::vector<std::string> out;
  for (const CLI::App* a = &sub; a != nullptr; a = a->get_parent())
    for (const CLI::Option* o : a->get_options())
      for (const std::string& n : o->get_lnames()) out.push_back("--" + n);
  return out;
}

std::optional<std::string> UnknownOptionMessage(const CLI::App& sub,
                                                const std::vector<std::string>& args) {
  const std::vector<std::string> names = RegisteredOptions(sub);
  for (const std::string& arg : args) {
    if (arg.size() < 3 || arg.compare(0, 2, "--") != 0) continue;
    const std::string name = arg.substr(0, arg.find('='));
    if (std::find(names.begin(), names.end(), name) != names.end()) continue;
    const std::optional<std::string> near = NearestName(name, names);
    return "unknown option " + name + (near ? "; did you mean " + *near + "?" : std::string());
  }
  return std::nullopt;
}

}  // namespace smctune
