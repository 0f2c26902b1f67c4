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

// "LABEL was **tuned on a different ensemble** ..." for a set whose tuned_on is another
// ensemble, else "".
std::string OtherEnsembleLine(const Json& set, const Json& ensemble) {
  const Json& on = Get(set, "tuned_on");
  if (!on.is_object() || on["same_ensemble"] != false) return "";
  const Json& here = Get(ensemble, "fnv1a64");
  return MarkdownText(set["label"].get<std::string>()) +
         " was **tuned on a different ensemble**: " + MarkdownText(on["file"].get<std::string>()) +
         " (fnv1a64 " + on["fnv1a64"].get<std::string>() + "), not this validation's " +
         MarkdownText(ensemble["file"].get<std::string>()) + " (fnv1a64 " +
         (here.is_string() ? here.get<std::string>() : std::string("n/a")) + ")";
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

// "## Every set against every other": the pairwise IAE win rates, rows ranked by their mean
// win rate against the others (the earlier set first on a tie); only for three or more sets
// (with two, the verdict table says it all).
std::string PairwiseMarkdown(const Json& v) {
  const Json& pw = v.contains("pairwise") ? v["pairwise"] : Json();
  if (!pw.is_object() || pw["sets"].size() < 3) return "";
  const std::size_t n = pw["sets"].size();
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t a = 0; a < n; ++a) {
    double sum = 0.0;
    long k = 0;
    for (const Json& w : pw["win_rate"][a])
      if (w.is_object() && w["rate"].is_number()) sum += w["rate"].get<double>(), ++k;
    order.push_back({k > 0 ? sum / static_cast<double>(k) : -1.0, a});
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& x, const auto& y) { return x.first > y.first; });
  std::string md = "## Every set against every other\n\n";
  md += "Row against column: the share of samples on which the row's set has the smaller " +
        MarkdownText(pw["metric"].get<std::string>()) +
        " (a sample where only one succeeds is the successful one's), ranked by the mean of "
        "the row.\n\n| set | mean |";
  for (std::size_t b = 0; b < n; ++b)
    md += " vs " + MarkdownText(pw["sets"][b].get<std::string>()) + " |";
  md += "\n|---|---|";
  for (std::size_t b = 0; b < n; ++b) md += "---|";
  md += "\n";
  for (const auto& [mean, a] : order) {
    md += "| " + MarkdownText(pw["sets"][a].get<std::string>()) + " | " +
          (mean >= 0.0 ? Pct(mean) : std::string("n/a")) + " |";
    for (std::size_t b = 0; b < n; ++b)
      md += " " + (a == b ? std::string("-") : WinRateCell(pw["win_rate"][a][b])) + " |";
    md += "\n";
  }
  return md + "\n";
}

}  // namespace

const char* const kVerdictRuleMarkdown =
    "A set is *better* when its win rate *wins* (the whole 95% interval lies above 50%; the "
    "win rate of the objective it was tuned for, a sample won when its cost is below the "
    "paper's, or of IAE for a set that records none) and "
    "every limit holds on the held-out p90; it *trades* when the win rate wins but a limit "
    "is exceeded (each is named with its reading), and it is *worse* when the win rate *loses* "
    "(the interval lies below 50%) or is inconclusive with a limit exceeded. The limits: the "
    "run-metric constraints the set was tuned under, those given to validate (--constraint), and "
    "iae<=1x and effort<=1x (no worse than the paper's p90) for each of the two no constraint "
    "names.";

std::string VerdictText(const Json& set) {
  const Json& v = Get(set, "verdict");
  if (v.is_object() && v.contains("text") && v["text"].is_string())
    return v["text"].get<std::string>();
  return WinVerdict(Get(Get(set, "win_rate"), "iae"));  // a validation.json of an older smctune
}

std::string LimitsMarkdown(const Json& validation) {
  std::string md;
  for (const Json& s : validation["sets"]) {
    const Json& v = Get(s, "verdict");
    if (!v.is_object()) continue;
    std::string l;
    for (const Json& x : v["limits"])
      l += (l.empty() ? "" : ", ") + MarkdownText(x["constraint"].get<std::string>()) + " (" +
           x["source"].get<std::string>() + ")";
    const Json& ow = Get(s, "objective_win_rate");
    const std::string primary =
        ow.is_object() ? "objective " + ow["objective"].get<std::string>() + " win rate " +
                             WinRateCell(ow) + " (" + WinVerdict(ow) + ")"
                       : "IAE win rate (" + WinVerdict(Get(Get(s, "win_rate"), "iae")) + ")";
    md += "- " + MarkdownText(s["label"].get<std::string>()) + ": " + primary +
          "; limits: " + (l.empty() ? "none" : l) + "\n";
  }
  return md.empty() ? md : "What each verdict judged:\n\n" + md + "\n";
}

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

namespace {

// A set's own section: its training range and its metrics' summaries (beside a paper set, each
// p90's ratio to the paper's and the win rate).
std::string SetSection(const Json& s, const Json& e) {
  std::string md;
  md += "\n## " + MarkdownText(s["label"].get<std::string>()) + "\n\n";
  if (const std::string other = OtherEnsembleLine(s, e); !other.empty())
    md += other + "; its training range is not a range of these samples.\n\n";
  else if (!s["train"].is_null()) {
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
  return md;
}

}  // namespace

std::string ValidationReportMarkdown(const Json& v) {
  const Json& e = v["ensemble"];
  const long long first = e["first"].get<long long>(), n = e["samples"].get<long long>();
  std::string md = "# Held-out validation\n\n";
  md += "Ensemble " + MarkdownText(e["file"].get<std::string>()) + " (seed " +
        Get(e, "seed").dump() + "), samples " + std::to_string(first) + ".." +
        std::to_string(first + n - 1) + " (" + std::to_string(n) + " samples).\n\n";
  std::string filters;  // the filters of the sets, in order, each once
  for (const Json& s : v["sets"]) {
    const std::string f = s.value("reference_filter", std::string());
    if (!f.empty() && (", " + filters + ",").find(", " + f + ",") == std::string::npos)
      filters += (filters.empty() ? "" : ", ") + f;
  }
  if (!filters.empty())
    md += "Reference filter: " + filters +
          " (every set and its paper set run with the set's own filter).\n\n";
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
          MarkdownText(s["paper"].get<std::string>()) + " | " + WinRateCell(w) + " | **" +
          VerdictText(s) + "** | " + ratio("iae") + " | " + ratio("effort") + " | " +
          ratio("tv_u") + " | " + std::to_string(s["failures_where_paper_succeeds"].get<long>()) +
          " |\n";
  }
  std::string others;
  for (const Json& s : v["sets"])
    if (const std::string l = OtherEnsembleLine(s, e); !l.empty()) others += "- " + l + ".\n";
  if (!others.empty()) md += "\n" + others;
  md += "\n" + LimitsMarkdown(v) + kVerdictRuleMarkdown +
        " Win rule: " + v["win_rule"].get<std::string>() +
        ". Ratios compare each set's p90 with its paper set's "
        "p90, each over its own successful samples.\n";

  md += "\n" + PairwiseMarkdown(v) + InfluenceMarkdown(v) + PlotsMarkdown(Get(v, "plots"));
  md +=
      "## Outcomes\n\n| set | controller | reference filter | realisation | samples | ok | "
      "failures |\n|---|---|---|---|---|---|---|\n";
  for (const Json& s : v["sets"])
    md += "| " + MarkdownText(s["label"].get<std::string>()) + " | " +
          MarkdownText(s["controller"].get<std::string>()) + " | " +
          s.value("reference_filter", std::string("n/a")) + " | " +
          MarkdownText(s.value("realisation", std::string("continuous"))) + " | " +
          std::to_string(s["samples"].get<long>()) + " | " + std::to_string(s["ok"].get<long>()) +
          " | " + Failures(s["failures"]) + " |\n";

  for (const Json& s : v["sets"]) md += SetSection(s, e);
  return md;
}

}  // namespace smctune
