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

std::string Failures(const Json& f) {
  std::string s;
  for (const auto& item : f.items())
    s += (s.empty() ? "" : ", ") + MarkdownText(item.key()) + " " +
         std::to_string(item.value().get<long>());
  return s.empty() ? "none" : s;
}

const Json& Get(const Json& obj, const std::string& key) {
  static const Json null;
  return obj.is_object() && obj.contains(key) ? obj[key] : null;
}

std::string Rho(const Json& v) {
  return v.is_number() ? FormatNumber("%+.3f", v.get<double>()) : "n/a";
}

// "## Influence of the uncertain parameters": rho per parameter (rows) and set (columns), with
// rho of |x| beside it for a parameter drawn with both signs.
std::string InfluenceMarkdown(const Json& v) {
  std::vector<const Json*> sets;
  for (const Json& s : v["sets"])
    if (s.contains("influence")) sets.push_back(&s);
  if (sets.empty()) return "";
  std::string md =
      "## Influence of the uncertain parameters\n\nSpearman's rank correlation rho between each "
      "drawn value x (and abs(x) where x takes both signs) and ln(IAE of the set / IAE of its "
      "paper "
      "set); rule: " +
      v["influence_rule"].get<std::string>() + ".\n\n| parameter |";
  for (const Json* s : sets) {  // appended piece by piece: GCC 12's -Wrestrict false positive
    md += ' ';
    md += MarkdownText((*s)["label"].get<std::string>());
    md += " |";
  }
  md += "\n|---|";
  for (std::size_t i = 0; i < sets.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& item : (*sets[0])["influence"]["spearman"].items()) {
    md += "| " + MarkdownText(item.key()) + " |";
    for (const Json* s : sets) {
      const Json& in = (*s)["influence"];
      const Json& abs = Get(Get(in, "spearman_abs"), item.key());
      md += ' ';
      md += Rho(Get(in["spearman"], item.key()));
      if (abs.is_number()) {
        md += " (abs: ";
        md += Rho(abs);
        md += ')';
      }
      md += " |";
    }
    md += "\n";
  }
  md += "| **most influential** (paired samples) |";
  for (const Json* s : sets) {
    const Json& in = (*s)["influence"];
    std::string cell = "none";
    if (in["most_influential"].is_string()) {
      const std::string path = MarkdownText(in["most_influential"].get<std::string>());
      cell = "**" + (in["most_influential_of"] == "abs" ? "abs(" + path + ")" : path) + "** " +
             Rho(in["most_influential_spearman"]);
    }
    md += " " + cell + " (" + in["n"].dump() + ") |";
  }
  return md + "\n\n";
}

// "## Plots": how they were rendered, the list with links, and the figures inline.
std::string PlotsMarkdown(const Json& p) {
  if (!p.is_object()) return "";
  std::string md = "## Plots\n\nData files and one gnuplot script per figure in " +
                   p["directory"].get<std::string>() + "/. CDF: " + p["cdf"].get<std::string>() +
                   ". Box plots: " + p["whiskers"].get<std::string>() + ". ";
  if (p["rendered"].get<bool>())
    md += "Rendered with gnuplot (PNG " + p["png_size"][0].dump() + "x" + p["png_size"][1].dump() +
          " and SVG).\n\n";
  else if (p["gnuplot"] == "not found")
    md += "Not rendered: gnuplot was not found; run `gnuplot NAME.gp` inside " +
          p["directory"].get<std::string>() + "/ to render (package gnuplot-nox).\n\n";
  else
    md += "Some figures failed to render (validation.json plots.failures).\n\n";
  md += "| figure | title | files |\n|---|---|---|\n";
  for (const Json& f : p["figures"]) {
    std::string files = "[gp](" + f["script"].get<std::string>() + ")";
    if (f["png"].is_string())
      files +=
          " [png](" + f["png"].get<std::string>() + ") [svg](" + f["svg"].get<std::string>() + ")";
    md += "| " + MarkdownText(f["name"].get<std::string>()) + " | " +
          MarkdownText(f["title"].get<std::string>()) + " | " + files + " |\n";
  }
  md += "\n";
  for (const Json& f : p["figures"])
    if (f["png"].is_string())
      md += "![" + MarkdownText(f["title"].get<std::string>()) + "](" +
            f["png"].get<std::string>() + ")\n\n";
  return md;
}

}  // namespace

std::string WinVerdict(const Json& w) {
  if (!w.is_object() || w["n"].get<long>() == 0) return "no data";
  const double lo = w["ci95"][0].get<double>(), hi = w["ci95"][1].get<double>();
  return lo > 0.5 ? "wins" : hi < 0.5 ? "loses" : "inconclusive";
}

std::string WinRateCell(const Json& w) {
  if (!w.is_object() || w["n"].get<long>() == 0) return "n/a";
  return Pct(w["rate"].get<double>()) + " [" + Pct(w["ci95"][0].get<double>()) + ", " +
         Pct(w["ci95"][1].get<double>()) + "] (" + std::to_string(w["wins"].get<long>()) + "/" +
         std::to_string(w["n"].get<long>()) + ")";
}

std::string ValidationReportMarkdown(const Json& v) {
  const Json& e = v["ensemble"];
  const long long first = e["first"].get<long long>(), n = e["samples"].get<long long>();
  std::string md = "# Held-out validation\n\n";
  md += "Ensemble " + MarkdownText(e["file"].get<std::string>()) + " (seed " +
        Get(e, "seed").dump() + "), samples " + std::to_string(first) + ".." +
        std::to_string(first + n - 1) + " (" + std::to_string(n) + " samples).\n\n";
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
    md += "| " + MarkdownText(s["label"].get<std::string>()) + " | " +
          MarkdownText(s["paper"].get<std::string>()) + " | " + WinRateCell(w) + " | " +
          WinVerdict(w) + " | " + ratio("iae") + " | " + ratio("effort") + " | " + ratio("tv_u") +
          " | " + std::to_string(s["failures_where_paper_succeeds"].get<long>()) + " |\n";
  }
  md +=
      "\nA set *wins* when the whole 95% interval of its IAE win rate lies above 50%, *loses* "
      "when it lies below. Win rule: " +
      v["win_rule"].get<std::string>() +
      ". Ratios compare each set's p90 with its paper set's "
      "p90, each over its own successful samples.\n";

  md += "\n" + InfluenceMarkdown(v) + PlotsMarkdown(Get(v, "plots"));
  md +=
      "## Outcomes\n\n| set | controller | realisation | samples | ok | failures |\n"
      "|---|---|---|---|---|---|\n";
  for (const Json& s : v["sets"])
    md += "| " + MarkdownText(s["label"].get<std::string>()) + " | " +
          MarkdownText(s["controller"].get<std::string>()) + " | " +
          MarkdownText(s.value("realisation", std::string("continuous"))) + " | " +
          std::to_string(s["samples"].get<long>()) + " | " + std::to_string(s["ok"].get<long>()) +
          " | " + Failures(s["failures"]) + " |\n";

  for (const Json& s : v["sets"]) {
    md += "\n## " + MarkdownText(s["label"].get<std::string>()) + "\n\n";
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
      md += "| " + MarkdownText(item.key()) + " | " + m["n"].dump() + " | " + Value(m["mean"]) +
            " | " + Value(m["p50"]) + " | " + Value(m["p90"]) + " | " + Value(m["p99"]) + " | " +
            Value(m["max"]) + " |";
      if (vs) {
        md += ' ';
        md += Ratio(m["p90_ratio_vs_paper"]) + " | " + WinRateCell(Get(s["win_rate"], item.key())) +
              " |";
      }
      md += "\n";
    }
  }
  return md;
}

}  // namespace smctune
