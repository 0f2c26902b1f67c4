#include "results/compare_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "core/math.hpp"
#include "results/paper_table.hpp"
#include "results/run_io.hpp"

namespace smctune {

// ---------------------------------------------------------------------------------------------
// Inputs

const std::vector<std::string>& DefaultCompareVariants() {
  static const std::vector<std::string> v = {"paper-4.1", "paper-4.2:atd", "paper-4.2:fd"};
  return v;
}

namespace {

bool IsBuiltin(const std::string& name) {
  const auto& b = BuiltinScenarioNames();
  return std::find(b.begin(), b.end(), name) != b.end();
}

std::string Slug(const std::string& s) {
  std::string out;
  for (char ch : s) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                    (ch >= '0' && ch <= '9') || ch == '.' || ch == '-' || ch == '_';
    out += ok ? ch : '_';
  }
  return out.empty() ? std::string("scenario") : out;
}

std::string Lower(std::string s) {
  for (char& ch : s)
    if (ch >= 'A' && ch <= 'Z') ch = static_cast<char>(ch - 'A' + 'a');
  return s;
}

}  // namespace

CompareVariant ParseCompareVariant(const std::string& spec) {
  CompareVariant v;
  v.spec = spec;
  v.scenario_arg = spec;
  const auto pos = spec.rfind(':');
  if (pos != std::string::npos && !IsBuiltin(spec) && !std::filesystem::exists(spec)) {
    const std::string suffix = Lower(spec.substr(pos + 1));
    if (suffix != "none" && suffix != "fd" && suffix != "atd")
      throw InputError("scenario variant \"" + spec + "\": unknown reference filter \"" +
                       spec.substr(pos + 1) + "\" (valid: none, fd, atd)");
    v.scenario_arg = spec.substr(0, pos);
    v.filter = ReferenceFilterFromString(suffix);
  }
  if (v.scenario_arg.empty())
    throw InputError("scenario variant \"" + spec + "\" names no scenario");
  v.scenario = LoadScenario(v.scenario_arg);
  std::string err;
  if (!v.scenario.IsValid(&err)) throw InputError(v.scenario_arg + ": " + err);
  const std::string base = IsBuiltin(v.scenario_arg)
                               ? v.scenario_arg
                               : std::filesystem::path(v.scenario_arg).stem().string();
  v.slug = Slug(base) + (v.filter ? "_" + ToString(*v.filter) : std::string());
  v.title =
      (IsBuiltin(v.scenario_arg) ? v.scenario_arg
                                 : std::filesystem::path(v.scenario_arg).filename().string()) +
      (v.filter ? ":" + ToString(*v.filter) : std::string());
  return v;
}

ControllerConfig PaperSetFor(const ControllerConfig& first) {
  ControllerConfig c =
      PaperPreset(Lower(first.name) == "custom" ? PaperController::kRbfdospnftsm
                                                : PaperControllerFromString(first.name));
  c.reference_filter = first.reference_filter;  // both sides of a comparison: the set's own
  return c;
}

ControllerConfig ConfigFor(const CompareSet& set, const CompareVariant& v) {
  ControllerConfig c = set.config;
  if (v.filter) c.reference_filter = *v.filter;
  return c;
}

// ---------------------------------------------------------------------------------------------
// Figures

std::string CompareRunFileName(const std::string& variant_slug, const std::string& set_id) {
  return variant_slug + "__" + set_id + ".dat";
}

std::string CompareDataFileName(const CompareData& d, std::size_t v, std::size_t i) {
  return CompareRunFileName(d.variants[v].slug, d.sets[i].id);
}

std::string CompareDiffFileName(const CompareData& d, std::size_t v, std::size_t i) {
  return d.variants[v].slug + "__" + d.sets[i].id + "-minus-paper.dat";
}

std::string CompareHistoryFileName(const CompareData& d, std::size_t i) {
  return d.sets[i].id + "_convergence";
}

std::vector<std::pair<std::string, std::string>> CompareDataFiles(const CompareData& d) {
  std::vector<std::pair<std::string, std::string>> files;
  for (std::size_t v = 0; v < d.variants.size(); ++v) {
    for (std::size_t i = 0; i < d.sets.size(); ++i)
      files.emplace_back(CompareDataFileName(d, v, i),
                         PlotDataText(d.runs[v][i].trajectory, d.variants[v].scenario.units));
    for (std::size_t i = 1; i < d.sets.size(); ++i)
      files.emplace_back(CompareDiffFileName(d, v, i),
                         PlotDifferenceText(d.runs[v][i].trajectory, d.runs[v][0].trajectory,
                                            d.variants[v].scenario.units));
  }
  for (std::size_t i = 1; i < d.sets.size(); ++i)
    if (d.sets[i].history)
      files.emplace_back(CompareHistoryFileName(d, i) + ".dat",
                         ConvergenceDataText(*d.sets[i].history));
  return files;
}

double TransientEnd(const CompareData& d, std::size_t v) {
  double latest = 0.0;
  bool any = false;
  for (const Evaluation& ev : d.runs[v]) {
    const std::optional<double> arrival = ev.metrics.Value(MetricId::kArrivalTime);
    if (ev.sim.ok() && arrival) {
      latest = std::max(latest, *arrival);
      any = true;
    }
  }
  const double end = any ? std::clamp(1.5 * latest, 0.1, 1.0) : 1.0;
  return std::min(end, d.variants[v].scenario.duration);
}

namespace {

PlotRun RunFor(const CompareData& d, std::size_t v, std::size_t i, const std::string& suffix,
               std::string color) {
  const Evaluation& ev = d.runs[v][i];
  std::string label = d.sets[i].label + suffix;
  if (!ev.sim.ok()) label += " (" + ToString(ev.sim.outcome) + ")";
  return PlotRun{label, CompareDataFileName(d, v, i),
                 ConfigFor(d.sets[i], d.variants[v]).use_observer, std::move(color),
                 d.variants[v].scenario.units};
}

}  // namespace

std::vector<CompareFigure> CompareVariantFigures(const CompareData& d) {
  std::vector<CompareFigure> out;
  std::set<std::string> used;
  auto unique = [&](std::string name) {
    std::string n = name;
    for (int k = 2; used.count(n); ++k) n = name + "-" + std::to_string(k);
    used.insert(n);
    return n;
  };
  for (std::size_t v = 0; v < d.variants.size(); ++v) {
    std::vector<PlotRun> runs;
    for (std::size_t i = 0; i < d.sets.size(); ++i) runs.push_back(RunFor(d, v, i, "", ""));
    const std::string& slug = d.variants[v].slug;
    const std::string& title = d.variants[v].title;
    std::vector<PlotFigure> figs = StandardFigures(slug, title, runs);
    figs.push_back(
        AbsErrorFigure(slug + "_abs_e", title + ": tracking error |x1 - r|, log scale", runs));
    figs.push_back(TransientFigure(slug + "_transient", title + ": the transient, e = x1 - r and u",
                                   runs, TransientEnd(d, v)));
    if (d.sets.size() > 1) {
      std::vector<PlotRun> diffs;
      for (std::size_t i = 1; i < d.sets.size(); ++i) {
        PlotRun r = RunFor(d, v, i, " minus paper", PlotColor(i));
        r.data_file = CompareDiffFileName(d, v, i);
        diffs.push_back(r);
      }
      figs.push_back(
          DifferenceFigure(slug + "_diff", title + ": each set minus the paper's gains", diffs));
    }
    for (PlotFigure& f : figs) {
      f.name = unique(f.name);
      out.push_back({d.variants[v].spec, f});
    }
  }
  // Tracking with and without the differentiator, per scenario with both variants.
  std::set<std::string> done;
  for (std::size_t a = 0; a < d.variants.size(); ++a) {
    const CompareVariant& va = d.variants[a];
    if (va.filter != ReferenceFilter::kAtd || done.count(va.scenario_arg)) continue;
    for (std::size_t b = 0; b < d.variants.size(); ++b) {
      const CompareVariant& vb = d.variants[b];
      if (vb.filter != ReferenceFilter::kFd || vb.scenario_arg != va.scenario_arg) continue;
      done.insert(va.scenario_arg);
      std::vector<PlotRun> runs;
      for (std::size_t i = 0; i < d.sets.size(); ++i) {
        runs.push_back(RunFor(d, a, i, ", atd", PlotColor(2 * i)));
        runs.push_back(RunFor(d, b, i, ", fd", PlotColor(2 * i + 1)));
      }
      std::string base = va.slug;
      if (base.size() > 4 && base.substr(base.size() - 4) == "_atd")
        base = base.substr(0, base.size() - 4);
      PlotFigure f = TrackingFigure(unique(base + "_tracking_atd_vs_fd"),
                                    va.title.substr(0, va.title.size() - 4) +
                                        ": tracking with (atd) and without (fd) the differentiator",
                                    runs);
      out.push_back({va.spec + " vs " + vb.spec, f});
      break;
    }
  }
  for (std::size_t i = 1; i < d.sets.size(); ++i) {
    if (!d.sets[i].history) continue;
    const Json hj = HistoryJson(d.sets[i].id, *d.sets[i].history, d.sets[i].tuning, "", "");
    const Json paper = hj["paper_cost"];
    const std::string name = CompareHistoryFileName(d, i);
    const double paper_cost = paper.is_number() ? paper.get<double>() : std::nan("");
    out.push_back({"tuning of " + d.sets[i].id,
                   ConvergenceFigure(unique(name), d.sets[i].label + ": convergence of the tune",
                                     name + ".dat", hj, paper_cost,
                                     ConvergenceAxis(*d.sets[i].history, paper_cost))});
  }
  return out;
}

std::vector<PlotFigure> CompareFigures(const CompareData& d) {
  std::vector<PlotFigure> out;
  for (const CompareFigure& f : CompareVariantFigures(d)) out.push_back(f.figure);
  return out;
}

}  // namespace smctune
