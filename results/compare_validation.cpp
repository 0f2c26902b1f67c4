// The held-out section of `compare --validation DIR` (results/compare_validation.hpp).
#include "results/compare_validation.hpp"

#include <filesystem>

#include "core/math.hpp"
#include "results/compare_report.hpp"
#include "results/validation.hpp"

namespace smctune {
namespace {

namespace fs = std::filesystem;

const Json& Field(const Json& obj, const char* key) {
  static const Json null;
  return obj.is_object() && obj.contains(key) ? obj[key] : null;
}

/// path relative to compare's output folder (both made absolute against the working directory).
std::string LinkFrom(const std::string& out_dir, const fs::path& path) {
  return fs::absolute(path)
      .lexically_normal()
      .lexically_relative(fs::absolute(out_dir).lexically_normal())
      .string();
}

/// The validated set (not a paper set) with gain_set_fnv1a64 == hash, or nullptr.
const Json* FindByHash(const Json& v, const std::string& hash) {
  for (const Json& s : v["sets"])
    if (!Field(s, "paper").is_null() && s["gain_set_fnv1a64"] == hash) return &s;
  return nullptr;
}

Json Load(const std::string& dir) {
  const std::string where = "--validation " + dir;
  if (!fs::exists(dir))
    throw InputError(where + ": no such folder (a `smctune validate --out` folder)");
  if (!fs::is_directory(dir)) throw InputError(where + ": not a folder");
  const fs::path file = fs::path(dir) / "validation.json";
  if (!fs::exists(file))
    throw InputError(where + ": " + file.string() +
                     " does not exist (not a `smctune validate --out` folder)");
  const Json v = ReadJsonFile(file.string());
  if (!v.is_object() || Field(v, "report") != "smctune validate" || !v["sets"].is_array())
    throw InputError(where + ": " + file.string() + " is not a smctune validate report");
  // Every field the section reads, with its type, so that a hand-edited file fails here.
  auto need = [&](bool ok, const std::string& field, const char* rule) {
    if (!ok) throw InputError(where + ": " + file.string() + ": " + field + " must be " + rule);
  };
  const Json& e = Field(v, "ensemble");
  need(Field(e, "file").is_string(), "ensemble.file", "a string");
  need(Field(e, "seed").is_number_integer(), "ensemble.seed", "an integer");
  need(Field(e, "first").is_number_integer(), "ensemble.first", "an integer");
  need(Field(e, "samples").is_number_integer(), "ensemble.samples", "an integer");
  need(Field(v, "win_rule").is_string(), "win_rule", "a string");
  for (std::size_t i = 0; i < v["sets"].size(); ++i) {
    const Json& s = v["sets"][i];
    const std::string at = "sets." + std::to_string(i) + ".";
    if (!Field(s, "gain_set_fnv1a64").is_string())
      throw InputError(where + ": " + file.string() + ": set " + Field(s, "id").dump() +
                       " has no gain_set_fnv1a64 (written by an older smctune; re-run validate)");
    for (const char* k : {"id", "label"}) need(Field(s, k).is_string(), at + k, "a string");
    if (Field(s, "paper").is_null()) continue;
    need(Field(s, "paper").is_string(), at + "paper", "a string or null");
    for (const char* k : {"samples", "ok", "failures_where_paper_succeeds"})
      need(Field(s, k).is_number_integer(), at + k, "an integer");
    need(Field(s, "metrics").is_object(), at + "metrics", "an object");
    const Json& w = Field(Field(s, "win_rate"), "iae");
    need(w.is_object() && Field(w, "wins").is_number_integer() &&
             Field(w, "n").is_number_integer() && Field(w, "ci95").is_array() &&
             w["ci95"].size() == 2 && w["ci95"][0].is_number() && w["ci95"][1].is_number() &&
             (Field(w, "rate").is_number() || (Field(w, "rate").is_null() && w["n"] == 0)),
         at + "win_rate.iae", "{wins, n, rate, ci95: [low, high]}");
  }
  return v;
}

}  // namespace

Json CompareValidationJson(const std::string& dir, const std::vector<CompareSet>& sets,
                           const std::string& out_dir) {
  const Json v = Load(dir);
  std::string held;  // for the message: what the validation holds
  for (const Json& s : v["sets"])
    if (!Field(s, "paper").is_null())
      held += (held.empty() ? "" : ", ") + s["label"].get<std::string>() + " " +
              s["gain_set_fnv1a64"].get<std::string>();
  Json out;
  out["directory"] = dir;
  out["report"] = LinkFrom(out_dir, fs::path(dir) / "report.md");
  out["ensemble"] = Field(v, "ensemble");
  out["win_rule"] = Field(v, "win_rule");
  out["cdf_png"] = nullptr;
  for (const Json& f : Field(Field(v, "plots"), "figures"))
    if (f["name"] == "iae_cdf" && f["png"].is_string())
      out["cdf_png"] = LinkFrom(out_dir, fs::path(dir) / f["png"].get<std::string>());
  Json rows = Json::array();
  for (std::size_t i = 1; i < sets.size(); ++i) {
    const std::string hash = GainSetHash(sets[i].config);
    const Json* s = FindByHash(v, hash);
    if (s == nullptr)
      throw InputError("--validation " + dir + ": " + sets[i].label + " (gain set " + hash +
                       ") was not validated there (it holds: " + (held.empty() ? "none" : held) +
                       "); run validate with the same --gains");
    const Json& m = (*s)["metrics"];
    Json row;
    row["set"] = sets[i].id;
    row["label"] = sets[i].label;
    row["validation_set"] = (*s)["id"];
    row["validation_label"] = (*s)["label"];
    row["against"] = (*s)["paper"];
    for (const char* k : {"samples", "ok", "failures", "failures_where_paper_succeeds"})
      row[k] = Field(*s, k);
    row["iae_win_rate"] = Field(Field(*s, "win_rate"), "iae");
    // The verdict validate wrote; for a file of an older smctune, the same rule on its entry.
    std::vector<std::string> user;
    for (const Json& c : Field(v, "user_constraints"))
      if (c.is_string()) user.push_back(c.get<std::string>());
    row["verdict"] =
        Field(*s, "verdict").is_object() ? Field(*s, "verdict") : ValidationVerdictJson(*s, user);
    for (const char* k : {"iae", "effort", "tv_u"})
      row["p90_ratio_vs_paper"][k] = Field(Field(m, k), "p90_ratio_vs_paper");
    rows.push_back(std::move(row));
  }
  out["sets"] = std::move(rows);
  return out;
}

std::string CompareValidationMarkdown(const Json& b) {
  if (!b.is_object()) return "";
  const Json& e = b["ensemble"];
  const long long first = e["first"].get<long long>(), n = e["samples"].get<long long>();
  std::string md = "## Held-out validation\n\n";
  md += "From [" + MarkdownText(b["directory"].get<std::string>()) + "](" +
        b["report"].get<std::string>() + ") (smctune validate): ensemble " +
        MarkdownText(e["file"].get<std::string>()) + " (seed " + e["seed"].dump() +
        "), held-out samples " + std::to_string(first) + ".." + std::to_string(first + n - 1) +
        " (" + std::to_string(n) + " plants).\n\n";
  md +=
      "| set | validated as | against | IAE win rate [95% CI] | verdict | p90 IAE / paper | "
      "p90 effort / paper | p90 tv_u / paper | failed samples | fails where the paper "
      "succeeds |\n|---|---|---|---|---|---|---|---|---|---|\n";
  auto ratio = [](const Json& r) {
    return r.is_number() ? FormatNumber("%.4g", r.get<double>()) + "x" : std::string("n/a");
  };
  for (const Json& s : b["sets"]) {
    const Json& p90 = s["p90_ratio_vs_paper"];
    md += "| " + MarkdownText(s["label"].get<std::string>()) + " | " +
          MarkdownText(s["validation_label"].get<std::string>()) + " | " +
          MarkdownText(s["against"].get<std::string>()) + " | " + WinRateCell(s["iae_win_rate"]) +
          " | " + "**" + VerdictText(s) + "** | " + ratio(p90["iae"]) + " | " +
          ratio(p90["effort"]) + " | " + ratio(p90["tv_u"]) + " | " +
          std::to_string(s["samples"].get<long>() - s["ok"].get<long>()) + " of " +
          s["samples"].dump() + " | " + s["failures_where_paper_succeeds"].dump() + " |\n";
  }
  md += std::string("\n") + kVerdictRuleMarkdown +
        " Win rule: " + b["win_rule"].get<std::string>() + ".\n\n";
  if (b["cdf_png"].is_string())
    md += "![IAE over the held-out samples: empirical CDF per set](" +
          b["cdf_png"].get<std::string>() + ")\n\n";
  return md;
}

}  // namespace smctune
