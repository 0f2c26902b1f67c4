#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "results/compare_report.hpp"
#include "results/compare_validation.hpp"
#include "results/sensitivity_report.hpp"

namespace smctune {

// ---------------------------------------------------------------------------------------------
// Markdown, from the JSON only

std::string FormatJsonNumber(const Json& v) {
  char b[64];
  if (v.is_number_unsigned()) {
    std::snprintf(b, sizeof b, "%llu", static_cast<unsigned long long>(v.get<std::uint64_t>()));
  } else if (v.is_number_integer()) {
    std::snprintf(b, sizeof b, "%lld", static_cast<long long>(v.get<std::int64_t>()));
  } else if (v.is_number()) {
    std::snprintf(b, sizeof b, kValueFormat, v.get<double>());
  } else {
    return "n/a";
  }
  return b;
}

std::string FormatTableNumber(const Json& v) {
  if (v.is_number_float()) return FormatNumber(kTableValueFormat, v.get<double>());
  return FormatJsonNumber(v);
}

std::string FormatPercent(double pct, bool sign) {
  if (!std::isfinite(pct)) return "n/a";
  const double a = std::abs(pct);
  char b[64];
  if (a != 0.0 && (a < 1e-9 || a >= 1e15)) {
    std::snprintf(b, sizeof b, sign ? "%+.3g%%" : "%.3g%%", sign ? pct : a);
  } else {
    // 3 significant digits: decimals = 2 - floor(log10 |x|), at least 0.
    const int decimals =
        a == 0.0 ? 0 : std::max(0, 2 - static_cast<int>(std::floor(std::log10(a))));
    std::snprintf(b, sizeof b, sign ? "%+.*f%%" : "%.*f%%", decimals, sign ? pct : a);
  }
  return b;
}

namespace {

// Whether s[i] would be read as Markdown or HTML: a table cell's "|", an escape, code, what
// opens an HTML tag, comment or declaration ("<" before a letter, "/", "!" or "?") or an entity
// ("&" before a letter or "#"), and a heading or a quote where the text starts.
bool MarkdownSpecial(const std::string& s, std::size_t i) {
  const char ch = s[i];
  const char next = i + 1 < s.size() ? s[i + 1] : '\0';
  const bool letter = std::isalpha(static_cast<unsigned char>(next)) != 0;
  if (ch == '|' || ch == '\\' || ch == '`') return true;
  if (ch == '<') return letter || next == '/' || next == '!' || next == '?';
  if (ch == '&') return letter || next == '#';
  return i == 0 && (ch == '#' || ch == '>');
}

}  // namespace

std::string MarkdownText(const std::string& s) {
  std::string out;
  char buf[8];
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char ch = s[i];
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '\n') {
      out += "\\n";
    } else if (u < 0x20 || u == 0x7f) {
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else if (MarkdownSpecial(s, i)) {
      out += '\\';
      out += ch;
    } else {
      out += ch;
    }
  }
  return out;
}

namespace {

std::string Cell(const Json& v) {
  if (v.is_null()) return "n/a";
  if (v.is_number()) return FormatJsonNumber(v);
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_string()) return MarkdownText(v.get<std::string>());
  return v.dump();
}

// Metric values and check figures: kTableValueFormat.
std::string TCell(const Json& v) { return v.is_number() ? FormatTableNumber(v) : Cell(v); }

std::string MetricCell(const std::string& metric, const Json& v) {
  if (v.is_null() && IsMetricName(metric) && MayNeverHappen(MetricByName(metric).fold))
    return "never";
  return TCell(v);
}

std::string Pct(const Json& v) { return v.is_number() ? FormatPercent(v.get<double>()) : "n/a"; }
// Deviations and tolerances are magnitudes: no sign.
std::string AbsPct(const Json& v) {
  return v.is_number() ? FormatPercent(v.get<double>(), false) : "n/a";
}

std::string PassFail(const Json& v) {
  if (!v.is_boolean()) return "n/a";
  return v.get<bool>() ? "pass" : "FAIL";
}

std::string Str(const Json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_string()) return "";
  return MarkdownText(j[key].get<std::string>());
}

std::string Row(const std::vector<std::string>& cells) {
  std::string r = "|";
  for (const std::string& c : cells) r += " " + c + " |";
  return r + "\n";
}

std::string Rule(std::size_t n) {
  std::string r = "|";
  for (std::size_t i = 0; i < n; ++i) r += "---|";
  return r + "\n";
}

// The per-variant check tables of one set (results/checks_json.hpp forms). The settings shared
// by the variants (margin, refined integrators, tolerance) are read from the first variant.
std::string SetChecksMarkdown(const Json& ch) {
  const Json& vars = ch["variants"];
  std::string md = "### Checks of " + Str(ch, "set") + "\n\n";
  if (vars.empty()) return md;
  const Json& st0 = vars[0]["stiffness"];
  const Json& iv0 = vars[0]["integrator_validity"];
  md += "Stiffness (margin " + Cell(st0["margin"]) + " of the RK4 limit " +
        TCell(st0["rk4_limit"]) + "):\n\n";
  md += Row({"variant", "RK4 step h (s)", "observer max abs(lambda h)",
             "differentiator max abs(lambda h)", "limit", "result"}) +
        Rule(6);
  for (const Json& v : vars) {
    const Json& s = v["stiffness"];
    md += Row({Str(v, "variant"), TCell(s["rk4_step"]), TCell(s["observer_max_abs_lambda_h"]),
               TCell(s["differentiator_max_abs_lambda_h"]), TCell(s["limit"]),
               s["applies"].get<bool>() ? PassFail(s["pass"]) : std::string("n/a (adaptive)")});
  }
  std::string metrics;
  for (const Json& m : iv0["metrics"])
    metrics += (metrics.empty() ? "" : ", ") + m.get<std::string>();
  const std::string refined = "RK4 with " + Cell(iv0["rk4_substeps_factor"]) +
                              "x the steps and dopri5 (rtol " + Cell(iv0["dopri5_rtol"]) +
                              ", atol " + Cell(iv0["dopri5_atol"]) + ")";
  md += "\nIntegrator validity (metrics " + metrics + " against " + refined + ", tolerance " +
        AbsPct(iv0["tolerance_pct"]) + "):\n\n";
  md += Row({"variant", "max deviation", "result", "failure"}) + Rule(4);
  for (const Json& v : vars) {
    const Json& iv = v["integrator_validity"];
    md += Row({Str(v, "variant"), AbsPct(iv["max_rel_dev_pct"]), PassFail(iv["pass"]),
               Str(iv, "failure")});
  }
  md += "\nSample-rate sensitivity:\n\n";
  md += Row({"variant", "metric", "at Ts", "at Ts/2", "change"}) + Rule(5);
  for (const Json& v : vars)
    for (const Json& s : v["sample_rate_sensitivity"])
      md += Row({Str(v, "variant"), Str(s, "metric"), TCell(s["value"]), TCell(s["value_half_ts"]),
                 Pct(s["rel_change_pct"])});
  return md + "\n";
}

// "## Scenario V": outcome and metric table, and Table 3 for the built-in paper-4.1.
std::string VariantMarkdown(const Json& v, const std::vector<std::string>& ids) {
  std::string md;
  md += "## Scenario " + Str(v, "variant") + "\n\n";
  md += "Scenario " + Str(v, "scenario") + ", Ts = " + Cell(v["sample_time"]) +
        " s, T = " + Cell(v["duration"]) + " s; reference filter: " +
        (v["filter"].is_null() ? "each set's own (the paper's gains: the first set's, " +
                                     Str(v["runs"][0], "reference_filter") + ")"
                               : Str(v, "filter") + " for every set") +
        ". Change = (set - paper) / |paper|.\n\n";
  std::vector<std::string> head = {"metric", "paper"};
  for (std::size_t i = 1; i < ids.size(); ++i) {
    head.push_back(ids[i]);
    head.push_back(ids[i] + " vs paper");
  }
  md += Row(head) + Rule(head.size());
  {
    std::vector<std::string> r = {"outcome"};
    for (std::size_t i = 0; i < v["runs"].size(); ++i) {
      r.push_back(Str(v["runs"][i], "outcome"));
      if (i > 0) r.push_back("");
    }
    md += Row(r);
    r = {"reference filter"};
    for (std::size_t i = 0; i < v["runs"].size(); ++i) {
      r.push_back(Str(v["runs"][i], "reference_filter"));
      if (i > 0) r.push_back("");
    }
    md += Row(r);
  }
  // A run that did not end ok shows FAILED and its outcome, never a value or a change.
  auto failed = [&](std::size_t i) { return Str(v["runs"][i], "outcome") != "ok"; };
  for (const Json& row : v["metrics_table"]) {
    const std::string m = Str(row, "metric");
    std::vector<std::string> r = {m, failed(0) ? "FAILED" : MetricCell(m, row["paper"])};
    for (std::size_t i = 0; i < row["sets"].size(); ++i) {
      const Json& cell = row["sets"][i];
      if (failed(i + 1)) {
        r.push_back("FAILED");
        r.push_back(Str(v["runs"][i + 1], "outcome"));
      } else {
        r.push_back(MetricCell(m, cell["value"]));
        r.push_back(failed(0) ? std::string("paper FAILED") : Pct(cell["rel_change_pct"]));
      }
    }
    md += Row(r);
  }
  md += "\n";
  for (const Json& run : v["runs"])
    if (!Str(run, "message").empty())
      md +=
          "- " + Str(run, "set") + ": " + Str(run, "outcome") + " (" + Str(run, "message") + ")\n";
  if (v.contains("paper_table3")) {
    const Json& t3 = v["paper_table3"];
    md += "\n### " + Str(v, "variant") + ": the paper's Table 3 beside the regenerated values\n\n";
    std::vector<std::string> h = {"metric", "Table 3 (" + Str(t3, "controller") + ")",
                                  "paper gains, regenerated", "vs Table 3"};
    for (std::size_t i = 1; i < ids.size(); ++i) {
      h.push_back(ids[i]);
      h.push_back(ids[i] + " vs Table 3");
    }
    md += Row(h) + Rule(h.size());
    for (const Json& row : t3["rows"]) {
      std::vector<std::string> r = {Str(row, "metric"), Cell(row["table3"]),
                                    failed(0) ? "FAILED" : TCell(row["paper_gains"]),
                                    Pct(row["diff_pct"])};
      for (std::size_t i = 0; i < row["sets"].size(); ++i) {
        const Json& cell = row["sets"][i];
        r.push_back(failed(i + 1) ? "FAILED" : TCell(cell["value"]));
        r.push_back(failed(i + 1) ? Str(v["runs"][i + 1], "outcome") : Pct(cell["diff_pct"]));
      }
      md += Row(r);
    }
  }
  md += "\n";
  return md;
}

// "## Plots": the data files, how they were rendered, the figure list and the main figures.
std::string PlotsMarkdown(const Json& p) {
  std::string md;
  md += "## Plots\n\n";
  std::string cols;
  for (const Json& x : p["columns"]) cols += (cols.empty() ? "" : " ") + x.get<std::string>();
  std::string dcols;
  for (const Json& x : p["difference_columns"])
    dcols += (dcols.empty() ? "" : " ") + x.get<std::string>();
  md += "Data files in " + Str(p, "directory") + "/ (one per run; columns NAME[UNIT]: " + cols +
        "; one per set minus the paper's gains: " + dcols + "; every one of the first " +
        Cell(p["decimation"]["dense_head"]) + " control instants, then per bin of " +
        Cell(p["decimation"]["bin"]) +
        " instants the samples of the minimum and the maximum of every column, and the last: "
        "no extreme is dropped), one gnuplot script per figure. ";
  if (p["rendered"].get<bool>())
    md += "Rendered with gnuplot (PNG " + Cell(p["png_size"][0]) + "x" + Cell(p["png_size"][1]) +
          " and SVG).\n\n";
  else if (Str(p, "gnuplot") == "not found")
    md += "Not rendered: gnuplot was not found; run `gnuplot NAME.gp` inside " +
          Str(p, "directory") + "/ to render.\n\n";
  else
    md += "Some figures failed to render (see comparison.json plots.failures).\n\n";
  md += Row({"figure", "variant", "title", "files"}) + Rule(4);
  for (const Json& f : p["figures"]) {
    std::string files = "[gp](" + Str(f, "script") + ")";
    if (f["png"].is_string()) files += " [png](" + Str(f, "png") + ") [svg](" + Str(f, "svg") + ")";
    md += Row({Str(f, "name"), Str(f, "variant"), Str(f, "title"), files});
  }
  md += "\n";
  for (const Json& f : p["figures"]) {
    const std::string n = Str(f, "name");
    auto ends = [&](const std::string& suffix) {
      return n.size() >= suffix.size() && n.substr(n.size() - suffix.size()) == suffix;
    };
    const bool show = ends("_angle") || ends("_abs_e") || ends("_transient") || ends("_diff") ||
                      ends("_convergence") || n.find("_tracking_") != std::string::npos;
    if (show && f["png"].is_string()) md += "![" + Str(f, "title") + "](" + Str(f, "png") + ")\n\n";
  }
  return md;
}

// "## Convergence of the tunes": per set with a history.csv, per start and stage.
std::string ConvergenceMarkdown(const Json& conv) {
  std::string md = "## Convergence of the tunes\n\n";
  md +=
      "From each tune's history.csv: the best feasible cost so far (outcome ok, feasible, not "
      "an integrator artefact) per start and stage; the paper's gains cost the weight sum.\n\n";
  md += Row({"set", "history", "start", "stage", "algorithm", "evaluations",
             "best cost at its end"}) +
        Rule(7);
  for (const Json& h : conv)
    for (const Json& s : h["starts"])
      for (const Json& g : s["stages"])
        md += Row({Str(h, "set"), Str(h, "file"), Cell(s["start"]), Cell(g["stage"]),
                   g["algorithm"].is_string() ? Str(g, "algorithm") : "n/a",
                   Cell(g["first_index"]) + ".." + Cell(g["last_index"]), TCell(g["best_cost"])});
  md += "\n";
  for (const Json& h : conv) {
    md += "- " + Str(h, "set") + ": " + Cell(h["counted"]) + " of " + Cell(h["evaluations"]) +
          " evaluations feasible; best cost " + TCell(h["best_cost"]) + " (start " +
          Cell(h["best_start"]) + ", index " + Cell(h["best_index"]) +
          "); the annotation "
          "records " +
          TCell(h["annotation_cost"]) + ", the paper's gains " + TCell(h["paper_cost"]) + "\n";
  }
  return md + "\n";
}

}  // namespace

std::string CompareReportMarkdown(const Json& c) {
  std::string md;
  const Json& sets = c["sets"];
  std::vector<std::string> ids;
  for (const Json& s : sets) ids.push_back(Str(s, "id"));
  const Json& sim = c["simulation"];

  md += "# Tuned gains vs the paper's gains\n\n";
  md += VerdictMarkdown(c);
  md += "## How this was computed\n\n";
  md += "smctune " + Str(c["provenance"], "version") + " (commit " +
        Str(c["provenance"], "git_commit") + "). Every run re-simulated here with " +
        Str(sim, "integrator");
  if (sim.contains("substeps")) md += ", " + Cell(sim["substeps"]) + " step(s) per control period";
  md += ". Paper gains: " + Str(c, "paper_controller") +
        " with the Table 2 values. All numbers are in comparison.json.\n\n";

  if (c.contains("validation")) md += CompareValidationMarkdown(c["validation"]);

  md += "## Gain sets\n\n";
  md += Row({"id", "label", "file", "controller", "own reference filter", "realisation"}) + Rule(6);
  for (const Json& s : sets)
    md += Row({Str(s, "id"), Str(s, "label"), s["file"].is_null() ? "(Table 2)" : Str(s, "file"),
               Str(s, "controller"), Str(s, "reference_filter"), Str(s, "realisation")});
  md += "\n";

  for (const Json& v : c["variants"]) md += VariantMarkdown(v, ids);

  md += "## Gains side by side\n\n";
  md +=
      "GainSetToJson of each set, flattened; values that differ from the paper's are in "
      "bold.\n\n";
  {
    std::vector<std::string> h = {"key", "paper"};
    for (std::size_t i = 1; i < ids.size(); ++i) h.push_back(ids[i]);
    md += Row(h) + Rule(h.size());
    for (const Json& row : c["gains"]["rows"]) {
      std::vector<std::string> r = {Str(row, "key"), Cell(row["paper"])};
      for (const Json& cell : row["sets"]) {
        const std::string x = Cell(cell["value"]);
        r.push_back(cell["changed"].get<bool>() ? "**" + x + "**" : x);
      }
      md += Row(r);
    }
  }
  md += "\n";

  md += "## Checks (computed here)\n\n";
  md +=
      "A-priori stiffness: linearised observer/differentiator poles, abs(lambda h) against "
      "the margin times RK4's real-axis stability limit. Integrator validity: the metrics "
      "re-simulated with refined integrators. Sample-rate sensitivity: the same set sampled at "
      "Ts/2 (a different controller; reported, not enforced). \"recorded\" is the tuning "
      "annotation of the file, if any.\n\n";
  md += Row({"set", "stiffness", "integrator validity", "max deviation", "all passed here",
             "recorded all_passed", "pipeline", "evaluations", "seed"}) +
        Rule(9);
  for (const Json& ch : c["checks"]) {
    const Json& t = ch["tuning"];
    auto rec = [&](const char* k) { return t.is_object() ? Cell(t[k]) : std::string("-"); };
    md += Row({Str(ch, "set"), PassFail(ch["stiffness_pass"]), PassFail(ch["validity_pass"]),
               AbsPct(ch["validity_max_rel_dev_pct"]), PassFail(ch["all_passed"]),
               rec("all_passed"), rec("pipeline"), rec("evaluations"), rec("seed")});
  }
  md += "\n";
  for (const Json& ch : c["checks"]) md += SetChecksMarkdown(ch);

  if (c.contains("convergence") && !c["convergence"].empty())
    md += ConvergenceMarkdown(c["convergence"]);
  md += PlotsMarkdown(c["plots"]);
  if (c.contains("sensitivity"))  // compare --sensitivity (results/sensitivity_report.hpp)
    md += CompareSensitivityMarkdown(c["sensitivity"]["sets"], Str(c["sensitivity"], "variant"));
  return md;
}

}  // namespace smctune
