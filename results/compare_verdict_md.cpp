// The verdict lines that open report.md, rendered from comparison.json "verdict" alone
// (compare_verdict.cpp writes it). Read cold, the first lines say per set whether it is better,
// by how much, at what effort and chattering, what got worse, and where it FAILED.
#include "results/compare_report.hpp"

namespace smctune {

namespace {

std::string S(const Json& j, const char* key) {
  return j.contains(key) && j[key].is_string() ? MarkdownText(j[key].get<std::string>()) : "";
}

std::string Pct(const Json& v, bool sign = true) {
  return v.is_number() ? FormatPercent(v.get<double>(), sign) : "n/a";
}

std::string Num(const Json& v) { return v.is_number() ? FormatTableNumber(v) : "n/a"; }

std::string Join(const std::vector<std::string>& items, const std::string& sep = ", ") {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

std::string Headline(const Json& set, const std::string& paper) {
  std::vector<std::string> by[6];
  const char* kinds[] = {"better", "worse", "equal", "failed", "paper_failed", "trades"};
  for (const Json& v : set["variants"])
    for (std::size_t k = 0; k < 6; ++k)
      if (v["status"] == kinds[k]) by[k].push_back(S(v, "title"));
  const std::size_t n = set["variants"].size();
  auto part = [&](std::size_t k, const std::string& word) {
    return word + " on " + std::to_string(by[k].size()) +
           (by[k].empty() ? std::string() : " (" + Join(by[k]) + ")");
  };
  std::string h = "**" + S(set, "label") + " against the paper's " + paper + " gains, on " +
                  std::to_string(n) + " scenario(s): " + part(0, "better") + ", " +
                  part(5, "trades") + ", " + part(1, "worse") + ", " + part(3, "FAILED");
  if (!by[2].empty()) h += ", " + part(2, "equal");
  if (!by[4].empty()) h += ", " + part(4, "better where the paper's gains FAILED");
  std::vector<std::string> violated;  // an ensemble constraint is not judged on one scenario
  for (const Json& v : set["variants"])
    for (const Json& c : v["constraints"])
      if (c["satisfied"].is_boolean() && !c["satisfied"].get<bool>() && c["scope"] != "ensemble") {
        violated.push_back(S(v, "title"));
        break;
      }
  if (!violated.empty())
    h += "; constraints VIOLATED on " + std::to_string(violated.size()) + " (" + Join(violated) +
         ")";
  return h + ".**";
}

}  // namespace

std::string TunedLineMarkdown(const Json& t) {
  if (!t["annotated"].get<bool>())
    return "- Tuned: the file has no tuning annotation; the cost below assumes the objective " +
           S(t, "objective") + " (tune's default) and no constraints.";
  std::vector<std::string> free;
  for (const Json& f : t["free"]) free.push_back(MarkdownText(f.get<std::string>()));
  std::vector<std::string> cons;
  for (const Json& c : t["constraints"]) cons.push_back(MarkdownText(c.get<std::string>()));
  std::string l = "- Tuned: " + std::to_string(free.size()) + " free gains (" + Join(free) +
                  "); objective " + S(t, "objective") + "; constraints " +
                  (cons.empty() ? std::string("none") : Join(cons)) + "; ";
  l += (t["pipeline"].is_string() ? S(t, "pipeline") : std::string("pipeline n/a")) + ", " +
       FormatJsonNumber(t["evaluations"]) + " evaluations (budget " +
       FormatJsonNumber(t["budget"]) + "), " + FormatJsonNumber(t["starts"]) + " start(s), seed " +
       FormatJsonNumber(t["seed"]);
  if (t["trained_on"].is_string()) l += "; tuned on " + S(t, "trained_on");
  if (t["fragile"].is_boolean())
    l += std::string("; robustness check: ") + (t["fragile"].get<bool>() ? "fragile" : "robust");
  return l + ".";
}

namespace {

std::string ConstraintText(const Json& c) {
  const std::string name = S(c, "constraint");
  if (!c["evaluated"].get<bool>() || !c["g"].is_number()) return name + " " + S(c, "note");
  const double g = c["g"].get<double>();
  if (c["scope"] == "ensemble")  // tuned over the training samples: a reading, not a verdict
    return name + " (an ensemble constraint) on this scenario alone: " +
           (c["satisfied"].get<bool>() ? "within the limit by " + FormatPercent(-100.0 * g, false)
                                       : FormatPercent(100.0 * g, false) + " past the limit");
  if (c["satisfied"].get<bool>())
    return name + " met (margin " + FormatPercent(-100.0 * g, false) + ")";
  std::string t = name + " VIOLATED (" + FormatPercent(100.0 * g, false) + " past the limit";
  // A limit the paper's gains break as well is not the set's doing alone: say so.
  if (c["g_paper"].is_number() && c["g_paper"].get<double>() > 0.0)
    t += "; the paper's gains " + FormatPercent(100.0 * c["g_paper"].get<double>(), false) +
         " past it";
  return t + ")";
}

std::string VariantLines(const Json& v) {
  const std::string name = S(v, "title");
  const std::string st = S(v, "status");
  if (st == "failed")
    return "- " + name + ": **FAILED** (" + S(v, "outcome") + " at t = " + Num(v["t_end"]) +
           " s: " + S(v, "message") + "); the paper's gains: " + S(v, "paper_outcome") + "\n";
  if (st == "paper_failed")
    return "- " + name + ": ran to the end (ok) where the paper's gains **FAILED** (" +
           S(v, "paper_outcome") + "): no change is computed\n";
  std::string up = st;
  for (char& ch : up) ch = static_cast<char>(ch - 'a' + 'A');
  std::string l = "- " + name + ": **" + up + "**";
  // The limits the verdict found exceeded (results/verdict_rule.hpp), after the word.
  const std::string text = v.contains("verdict") ? S(v["verdict"], "text") : std::string();
  if (text.size() > st.size() + 2) l += " (" + text.substr(st.size() + 2) + ")";
  if (v["cost"].is_number()) {
    l += ", cost " + Num(v["cost"]) + " vs " + Num(v["paper_cost"]) + " (" +
         Pct(v["cost_rel_pct"]) + ")";
    std::vector<std::string> obj;
    for (const Json& o : v["objectives"])
      obj.push_back(S(o, "metric") + " " + Num(o["value"]) + " vs " + Num(o["paper"]) + " (" +
                    Pct(o["rel_change_pct"]) + ")");
    l += ": " + Join(obj);
  } else {
    l += ", " + S(v, "cost_note");
  }
  l += "; effort " + Pct(v["effort_rel_pct"]) + ", tv_u " + Pct(v["tv_u_rel_pct"]);
  std::vector<std::string> cons;
  for (const Json& c : v["constraints"]) cons.push_back(ConstraintText(c));
  if (!cons.empty()) l += "; " + Join(cons);
  l += "\n";
  std::vector<std::string> worse;
  for (const Json& w : v["worse"])
    worse.push_back(S(w, "metric") + " " +
                    (w["rel_change_pct"].is_number()
                         ? Pct(w["rel_change_pct"])
                         : "never settles (paper " + Num(w["paper"]) + " s)"));
  l += "  - worse: " + (worse.empty() ? std::string("none") : Join(worse)) + "\n";
  return l;
}

}  // namespace

std::string VerdictMarkdown(const Json& c) {
  std::string md;
  const std::string paper = S(c, "paper_controller");
  for (const Json& set : c["verdict"]["sets"]) {
    md += Headline(set, paper) + "\n\n";
    md += TunedLineMarkdown(set["tuning"]) + "\n";
    for (const Json& v : set["variants"]) md += VariantLines(v);
    md += "\n";
  }
  md +=
      "Cost: the set's objective on the scenario, each metric over the paper's value (the "
      "paper's gains cost the weight sum). BETTER: a lower cost with every limit held: the "
      "set's constraints (not an ensemble-tuned set's) and iae<=1x, effort<=1x where no "
      "constraint names them; TRADES: a lower cost with a limit exceeded (named); WORSE: a "
      "higher cost, or an equal one with a limit exceeded. Change = (set - paper) / |paper|. "
      "Worse: every "
      "metric more than " +
      FormatPercent(c["verdict"]["worse_threshold_pct"].get<double>(), false) +
      " above the paper's (all are better lower). A constraint's margin is its slack in "
      "percent of its limit; the constraints of a set tuned on an ensemble held over its "
      "training samples, so on one scenario they are read, not judged (the held-out "
      "validation judges them). FAILED: the run stopped early; no change is computed against "
      "it.\n\n";
  return md;
}

}  // namespace smctune
