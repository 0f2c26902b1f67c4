#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <functional>

#include "core/math.hpp"
#include "results/sensitivity_report.hpp"

namespace smctune {

namespace {

std::string Fmt(const char* f, const Json& v) {
  if (!v.is_number()) return "n/a";
  return FormatNumber(f, v.get<double>());
}
std::string Str(const Json& v) { return v.is_string() ? v.get<std::string>() : ""; }

// The entry of (parameter, output) in a parameter-major entries array.
const Json& Entry(const Json& s, const char* block, std::size_t p, std::size_t o) {
  return s[block]["entries"][p * s["outputs"].size() + o];
}

std::string Header(const Json& s, const std::string& first) {
  std::string h = "| " + first + " |", rule = "|---|";
  for (const Json& o : s["outputs"]) {
    h += " " + Str(o["label"]) + " |";
    rule += "---|";
  }
  return h + "\n" + rule + "\n";
}

std::string LocalCell(const Json& e) {
  if (Str(e["outcome"]) != "ok") return Str(e["outcome"]) + " (" + Str(e["failure"]) + ")";
  return Fmt("%+.3g", e["value"]) + " ± " + Fmt("%.1g", e["error"]);
}

std::string MorrisCell(const Json& e) {
  if (!e["mu_star_log"].is_number())
    return "n/a (" + std::to_string(e["effects_log"].get<long>()) + " effects)";
  return Fmt("%.3g", e["mu_star_log"]) + " (σ " + Fmt("%.2g", e["sigma_log"]) + ", " +
         std::to_string(e["effects_log"].get<long>()) + ")";
}

std::string TopList(const Json& names, const std::function<std::string(const std::string&)>& v,
                    std::size_t n = 3) {
  std::string out;
  for (std::size_t i = 0; i < std::min(n, names.size()); ++i)
    out += (i ? ", " : "") + Str(names[i]) + " (" + v(Str(names[i])) + ")";
  return out.empty() ? "none" : out;
}

std::size_t ParamIndex(const Json& s, const std::string& name) {
  for (std::size_t i = 0; i < s["parameters"].size(); ++i)
    if (Str(s["parameters"][i]["name"]) == name) return i;
  return 0;
}

}  // namespace

std::string SensitivityLocalTableMarkdown(const Json& s) {
  std::string md = Header(s, "parameter (theta)");
  bool semi = false, onesided = false, offset = false;
  for (std::size_t p = 0; p < s["parameters"].size(); ++p) {
    const Json& par = s["parameters"][p];
    std::string name = Str(par["name"]);
    if (par["offset"].get<bool>()) {
      name += " (as " + name + " - q_over_p)";
      offset = true;
    }
    if (Str(par["kind"]) == "semi_elasticity") {
      name += " [semi]";
      semi = true;
    }
    if (Str(par["stencil"]) != "central") {
      name += " [" + Str(par["stencil"]) + "]";
      onesided = true;
    }
    md += "| " + name + " = " + Fmt("%.6g", par["theta"]) + " |";
    for (std::size_t o = 0; o < s["outputs"].size(); ++o)
      md += " " + LocalCell(Entry(s, "local", p, o)) + " |";
    md += "\n";
  }
  md += "\nd ln m / d ln theta at step h/2 = " + Fmt("%g", s["local"]["half_step"]) +
        " in ln theta, ± |S(h) - S(h/2)| with h = " + Fmt("%g", s["local"]["step"]) +
        " (central differences).";
  if (semi) md += " [semi]: theta <= 0, d ln m / d (theta / (hi - lo)) instead.";
  if (onesided) md += " [forward]/[backward]: one-sided second-order stencil at a domain edge.";
  if (offset) md += " gamma is perturbed as gamma - q_over_p (the tuner's coordinate).";
  return md + "\n";
}

std::vector<std::string> MorrisThinWarnings(const Json& s) {
  std::vector<std::string> out;
  if (!s.contains("morris") || !s["morris"].is_object()) return out;
  const Json& m = s["morris"];
  const long r = m["trajectories"].get<long>();
  std::vector<std::pair<std::string, long>> fewest;  // per parameter, in order
  for (const Json& e : m["entries"]) {
    const std::string p = e["parameter"].get<std::string>();
    const long n = e["effects_log"].get<long>();
    auto it =
        std::find_if(fewest.begin(), fewest.end(), [&](const auto& x) { return x.first == p; });
    if (it == fewest.end())
      fewest.push_back({p, n});
    else
      it->second = std::min(it->second, n);
  }
  for (const auto& [p, n] : fewest)
    if (2 * n < r)
      out.push_back("the Morris ranking of " + p + " rests on " + std::to_string(n) + " of " +
                    std::to_string(r) +
                    " elementary effects (fewer than half: failed points drop the effects they "
                    "end or start)");
  return out;
}

std::string SensitivityReportMarkdown(const Json& s) {
  const bool morris = !s["morris"].is_null();
  std::string md = "# Sensitivity of " + Str(s["controller"]) + "\n\n## Verdict\n\n";
  md += "The gains that matter most, per metric (local: |d ln m / d ln theta| at the gain set; ";
  md += morris ? "Morris: mu* of ln m over the tuning bounds):\n\n"
               : "Morris screening not run):\n\n";
  for (std::size_t o = 0; o < s["outputs"].size(); ++o) {
    const Json& r = s["ranking"][o];
    md += "- **" + Str(r["output"]) + "** (" + Fmt("%.6g", s["outputs"][o]["base"]) + "): local " +
          TopList(r["local"], [&](const std::string& n) {
            return Fmt("%+.3g", Entry(s, "local", ParamIndex(s, n), o)["value"]);
          });
    if (morris)
      md += "; Morris " + TopList(r["morris"], [&](const std::string& n) {
              return "mu* " + Fmt("%.3g", Entry(s, "morris", ParamIndex(s, n), o)["mu_star_log"]);
            });
    md += "\n";
  }
  for (const std::string& w : MorrisThinWarnings(s)) md += "\n**Warning**: " + w + ".\n";
  md += "\n" + std::to_string(s["simulations"].get<long>()) + " evaluations (" +
        std::to_string(s["scenario_runs"].get<long>()) + " simulations).\n";
  md += "\n## Local sensitivities\n\n" + SensitivityLocalTableMarkdown(s);
  if (morris) {
    const Json& m = s["morris"];
    md += "\n## Morris screening\n\n";
    md += "r = " + std::to_string(m["trajectories"].get<int>()) +
          " trajectories, p = " + std::to_string(m["levels"].get<int>()) +
          " levels, Delta = " + Fmt("%.6g", m["delta"]) +
          " in the unit cube of the tuning bounds, seed " +
          std::to_string(m["seed"].get<unsigned long long>()) + "; " +
          std::to_string(m["points"].get<long>()) + " points, " +
          std::to_string(m["failed_points"].get<long>()) + " failed";
    std::string f;
    for (std::size_t i = 0; i < m["failures"].size(); ++i)
      f += (f.empty() ? "" : ", ") + Str(m["failures"][i]) + " " +
           std::to_string(m["failure_counts"][i].get<long>());
    md += (f.empty() ? "" : " (" + f + ")") +
          ". Cells: mu* of ln m (σ of ln m, elementary effects that exist: a failed point drops "
          "the two effects it ends or starts). An effect is the change of ln m per unit of the "
          "parameter's tuning coordinate (0 at lo, 1 at hi); mu* and σ of m itself, and "
          "relative to the set's value, are in sensitivity.json.\n\n";
    md += Header(s, "parameter [lo, hi] scale");
    for (std::size_t p = 0; p < s["parameters"].size(); ++p) {
      const Json& par = s["parameters"][p];
      md += "| " + Str(par["name"]) + " [" + Fmt("%g", par["lo"]) + ", " + Fmt("%g", par["hi"]) +
            "] " + Str(par["scale"]) + " |";
      for (std::size_t o = 0; o < s["outputs"].size(); ++o)
        md += " " + MorrisCell(Entry(s, "morris", p, o)) + " |";
      md += "\n";
    }
    md +=
        "\nmu* large, σ small: a strong, nearly linear effect; σ comparable to mu*: "
        "non-linear or interacting; mu* near 0: the gain barely matters in these bounds.\n";
  }
  md += "\n## Figures\n\n";
  for (const PlotFigure& f : SensitivityFigures(s))
    md += "- `plots/" + f.name + ".png`: " + f.title + "\n";
  return md;
}

std::string SensitivitySlug(const std::string& label) {
  std::string s = label;
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-')) c = '_';
  return s;
}

namespace {

// Parameter indices of output o with a value, ascending by key (the largest ends on top).
std::vector<std::pair<double, std::size_t>> Sorted(const Json& s, const char* block,
                                                   const char* key, std::size_t o) {
  std::vector<std::pair<double, std::size_t>> v;
  for (std::size_t p = 0; p < s["parameters"].size(); ++p) {
    const Json& e = Entry(s, block, p, o);
    if (e[key].is_number()) v.push_back({e[key].get<double>(), p});
  }
  std::stable_sort(v.begin(), v.end(),
                   [](auto& a, auto& b) { return std::abs(a.first) < std::abs(b.first); });
  return v;
}

std::string Row(std::size_t rank, const std::vector<double>& vals, const std::string& name) {
  std::string r = std::to_string(rank);
  for (double v : vals) r += " " + FormatNumber("%.9g", v);
  return r + " \"" + name + "\"\n";
}

}  // namespace

std::vector<std::pair<std::string, std::string>> SensitivityDataFiles(const Json& s) {
  std::vector<std::pair<std::string, std::string>> files;
  for (std::size_t o = 0; o < s["outputs"].size(); ++o) {
    const std::string slug = SensitivitySlug(Str(s["outputs"][o]["label"]));
    std::string t = "# rank value name\n";
    std::size_t k = 0;
    for (const auto& [v, p] : Sorted(s, "local", "value", o))
      t += Row(k++, {v}, Str(s["parameters"][p]["name"]));
    files.emplace_back("local_" + slug + ".dat", t);
    if (s["morris"].is_null()) continue;
    t = "# rank mu_star_log sigma_log name\n";
    k = 0;
    for (const auto& [v, p] : Sorted(s, "morris", "mu_star_log", o)) {
      const Json& sig = Entry(s, "morris", p, o)["sigma_log"];
      t +=
          Row(k++, {v, sig.is_number() ? sig.get<double>() : 0.0}, Str(s["parameters"][p]["name"]));
    }
    files.emplace_back("morris_" + slug + ".dat", t);
  }
  return files;
}

std::vector<PlotFigure> SensitivityFigures(const Json& s) {
  std::vector<PlotFigure> figs;
  const std::string who = Str(s["controller"]);
  for (std::size_t o = 0; o < s["outputs"].size(); ++o) {
    const std::string label = Str(s["outputs"][o]["label"]);
    const std::string slug = SensitivitySlug(label);
    // Horizontal bars from 0 to the value (boxxyerror: x y xlow xhigh ylow yhigh), names as
    // y tics; largest magnitude on top.
    PlotCurve local{"local_" + slug + ".dat",
                    "(0)",
                    "1:(($2<0)?$2:0):(($2>0)?$2:0):($1-0.35):($1+0.35):ytic(3)",
                    "d ln " + label + " / d ln theta (h/2)",
                    PlotColor(0),
                    1.0,
                    1,
                    "boxxyerror fs solid 0.7"};
    figs.push_back({"local_" + slug,
                    who + ": local sensitivity of " + label,
                    {{"d ln m / d ln theta", "parameter", {local}}}});
    if (s["morris"].is_null()) continue;
    const std::string f = "morris_" + slug + ".dat";
    PlotCurve mu{f,
                 "(0)",
                 "1:(0):2:($1+0.02):($1+0.38):ytic(4)",
                 "mu* of ln " + label,
                 PlotColor(0),
                 1.0,
                 1,
                 "boxxyerror fs solid 0.7"};
    PlotCurve sg{f,   "(0)", "1:(0):3:($1-0.38):($1-0.02)", "sigma of ln " + label, PlotColor(1),
                 1.0, 1,     "boxxyerror fs solid 0.7"};
    figs.push_back({"morris_" + slug,
                    who + ": Morris screening of " + label,
                    {{"elementary effect on ln m per unit range", "parameter", {mu, sg}}}});
  }
  return figs;
}

std::string CompareSensitivityMarkdown(const Json& sets, const std::string& variant) {
  std::string md = "## Local sensitivities on " + variant + "\n\n";
  for (const Json& x : sets)
    md += "### " + Str(x["set"]) + "\n\n" +
          (x.contains("error") ? "not computed: " + Str(x["error"]) + "\n"
                               : SensitivityLocalTableMarkdown(x["sensitivity"])) +
          "\n";
  return md;
}

}  // namespace smctune
