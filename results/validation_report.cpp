// report.md of `smctune validate`, rendered from validation.json alone (results/validation.hpp).
// Formats: values kValueFormat (%.6g), ratios %.4g, rates and intervals in percent with one
// decimal, counts as integers, null as "n/a".
#include <string>

#include "core/math.hpp"
#include "results/compare_report.hpp"
#include "results/validation.hpp"

namespace smctune {
namespace {

std::string Value(const Json& v) {
  return v.is_number() ? FormatNumber(kValueFormat, v.get<double>()) : "n/a";
}
std::string Ratio(const Json& v) {
  return v.is_number() ? FormatNumber("%.4g", v.get<double>()) + "x" : "n/a";
}
std::string Pct(double v) { return FormatNumber("%.1f%%", 100.0 * v); }

/// "wins" when the whole 95% interval is above one half, "loses" when it is below.
std::string Verdict(const Json& w) {
  if (!w.is_object() || w["n"].get<long>() == 0) return "no data";
  const double lo = w["ci95"][0].get<double>(), hi = w["ci95"][1].get<double>();
  return lo > 0.5 ? "wins" : hi < 0.5 ? "loses" : "inconclusive";
}

std::string WinCell(const Json& w) {
  if (!w.is_object() || w["n"].get<long>() == 0) return "n/a";
  return Pct(w["rate"].get<double>()) + " [" + Pct(w["ci95"][0].get<double>()) + ", " +
         Pct(w["ci95"][1].get<double>()) + "] (" + std::to_string(w["wins"].get<long>()) + "/" +
         std::to_string(w["n"].get<long>()) + ")";
}

std::string Failures(const Json& f) {
  std::string s;
  for (const auto& item : f.items())
    s += (s.empty() ? "" : ", ") + item.key() + " " + std::to_string(item.value().get<long>());
  return s.empty() ? "none" : s;
}

const Json& Get(const Json& obj, const std::string& key) {
  static const Json null;
  return obj.is_object() && obj.contains(key) ? obj[key] : null;
}

}  // namespace

std::string ValidationReportMarkdown(const Json& v) {
  const Json& e = v["ensemble"];
  const long long first = e["first"].get<long long>(), n = e["samples"].get<long long>();
  std::string md = "# Held-out validation\n\n";
  md += "Ensemble `" + e["file"].get<std::string>() + "` (seed " + Get(e, "seed").dump() +
        "), samples " + std::to_string(first) + ".." + std::to_string(first + n - 1) + " (" +
        std::to_string(n) + " samples).\n\n";
  md += "## Verdict\n\n";
  md +=
      "| set | against | IAE win rate [95% CI] | verdict | p90 IAE / paper | p90 effort / paper "
      "| p90 tv_u / paper | failures where the paper succeeds |\n";
  md += "|---|---|---|---|---|---|---|---|\n";
  for (const Json& s : v["sets"]) {
    if (s["paper"].is_null()) continue;
    const Json& w = Get(s["win_rate"], "iae");
    auto ratio = [&](const char* m) {
      return Ratio(Get(Get(s["metrics"], m), "p90_ratio_vs_paper"));
    };
    md += "| " + s["label"].get<std::string>() + " | " + s["paper"].get<std::string>() + " | " +
          WinCell(w) + " | " + Verdict(w) + " | " + ratio("iae") + " | " + ratio("effort") + " | " +
          ratio("tv_u") + " | " + std::to_string(s["failures_where_paper_succeeds"].get<long>()) +
          " |\n";
  }
  md +=
      "\nA set *wins* when the whole 95% interval of its IAE win rate lies above 50%, *loses* "
      "when it lies below. Win rule: " +
      v["win_rule"].get<std::string>() +
      ". Ratios compare each set's p90 with its paper set's "
      "p90, each over its own successful samples.\n";

  md += "\n## Outcomes\n\n| set | controller | samples | ok | failures |\n|---|---|---|---|---|\n";
  for (const Json& s : v["sets"])
    md += "| " + s["label"].get<std::string>() + " | " + s["controller"].get<std::string>() +
          " | " + std::to_string(s["samples"].get<long>()) + " | " +
          std::to_string(s["ok"].get<long>()) + " | " + Failures(s["failures"]) + " |\n";

  for (const Json& s : v["sets"]) {
    md += "\n## " + s["label"].get<std::string>() + "\n\n";
    if (!s["train"].is_null()) {
      const long long tf = s["train"]["first"].get<long long>();
      md += "Tuned on samples " + std::to_string(tf) + ".." +
            std::to_string(tf + s["train"]["samples"].get<long long>() - 1) + ".\n\n";
    }
    const bool vs = !s["paper"].is_null();
    md += "| metric | n | mean | p50 | p90 | p99 | max |";
    md += vs ? " p90 / paper | win rate [95% CI] |\n|---|---|---|---|---|---|---|---|---|\n"
             : "\n|---|---|---|---|---|---|---|\n";
    for (const auto& item : s["metrics"].items()) {
      const Json& m = item.value();
      md += "| " + item.key() + " | " + m["n"].dump() + " | " + Value(m["mean"]) + " | " +
            Value(m["p50"]) + " | " + Value(m["p90"]) + " | " + Value(m["p99"]) + " | " +
            Value(m["max"]) + " |";
      if (vs) {
        md += ' ';
        md +=
            Ratio(m["p90_ratio_vs_paper"]) + " | " + WinCell(Get(s["win_rate"], item.key())) + " |";
      }
      md += "\n";
    }
  }
  return md;
}

}  // namespace smctune
