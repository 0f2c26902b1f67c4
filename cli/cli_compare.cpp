#include "cli/cli_compare.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <filesystem>
#include <functional>
#include <ostream>
#include <set>
#include <thread>

#include "cli/cli_sensitivity.hpp"
#include "cli/parallel.hpp"
#include "cli/study_dir.hpp"
#include "core/math.hpp"
#include "objectives/checks.hpp"
#include "results/compare_validation.hpp"
#include "results/run_io.hpp"

namespace smctune {

const std::vector<std::string>& CompareValidityMetrics() {
  static const std::vector<std::string> m = {"ise", "iae", "effort", "tv_u", "u_max"};
  return m;
}

CompareData PrepareCompare(const CompareArgs& a) {
  if (a.gains_files.empty()) throw InputError("compare needs at least one --gains FILE");
  CompareData d;
  std::vector<CompareSet> given;
  for (std::size_t i = 0; i < a.gains_files.size(); ++i) {
    const std::string& path = a.gains_files[i];
    CompareSet s;
    s.id = "set" + std::to_string(i + 1);
    s.file = path;
    // The file name identifies a set unless several share it (every tune writes gains.json):
    // then the name of the folder it is in is added.
    const std::filesystem::path fp(path);
    std::string name = fp.filename().string();
    for (std::size_t k = 0; k < a.gains_files.size(); ++k)
      if (k != i && std::filesystem::path(a.gains_files[k]).filename() == fp.filename() &&
          fp.has_parent_path()) {
        name = (fp.parent_path().filename() / fp.filename()).string();
        break;
      }
    s.label = s.id + " (" + name + ")";
    s.config = LoadGainSetFile(path);
    std::string err;
    if (!s.config.IsValid(&err)) throw InputError(path + ": " + err);
    const Json j = ReadJsonFile(path);
    if (j.is_object() && j.contains(kGainSetAnnotationKey)) s.tuning = j[kGainSetAnnotationKey];
    // The tune's history.csv beside its gains.json gives the convergence figure.
    if (const std::string h = HistoryBeside(path); !h.empty()) s.history = ReadTuneHistory(h);
    given.push_back(std::move(s));
  }
  CompareSet paper;
  paper.id = "paper";
  paper.config = PaperSetFor(given[0].config);
  paper.label = "paper (" + paper.config.name + ")";
  d.sets.push_back(std::move(paper));
  for (CompareSet& s : given) d.sets.push_back(std::move(s));
  if (a.realisation) {
    std::vector<CompareSet> both;
    for (CompareSet& s : d.sets) {
      CompareSet twin;
      twin.config = s.config;
      twin.config.realisation = s.config.realisation == Realisation::kContinuous
                                    ? Realisation::kDiscrete
                                    : Realisation::kContinuous;
      const std::string other = ToString(twin.config.realisation);
      twin.id = s.id + "-" + other;
      twin.label = s.label + " as " + other;
      twin.file = s.file;
      both.push_back(std::move(s));
      both.push_back(std::move(twin));
    }
    d.sets = std::move(both);
  }

  const std::vector<std::string>& specs =
      a.scenarios.empty() ? DefaultCompareVariants() : a.scenarios;
  std::set<std::string> specs_seen, slugs;
  for (const std::string& spec : specs) {
    if (!specs_seen.insert(spec).second)
      throw InputError("scenario variant " + spec + " is given twice");
    CompareVariant v = ParseCompareVariant(spec);
    const std::string base = v.slug;
    for (int k = 2; slugs.count(v.slug); ++k) v.slug = base + "-" + std::to_string(k);
    slugs.insert(v.slug);
    d.variants.push_back(std::move(v));
  }
  // Every configuration must be simulable on every variant (e.g. a filter override).
  for (const CompareVariant& v : d.variants)
    for (const CompareSet& s : d.sets) {
      std::string err;
      if (!ConfigFor(s, v).IsValid(&err))
        throw InputError((s.file.empty() ? s.id : s.file) + " on " + v.spec + ": " + err);
    }
  return d;
}

namespace {

std::vector<CompareVariantChecks> ChecksOf(const CompareSet& s,
                                           const std::vector<CompareVariant>& variants,
                                           const SimOptions& o) {
  std::vector<CompareVariantChecks> out;
  for (const CompareVariant& v : variants) {
    const ControllerConfig cfg = ConfigFor(s, v);
    CompareVariantChecks c;
    c.variant = v.spec;
    c.stiffness =
        CheckStiffness(cfg, v.scenario.sample_time, o.integrator, kCompareStiffnessMargin);
    c.validity = CheckIntegratorValidity(cfg, {v.scenario}, o, CompareValidityMetrics(),
                                         kCompareValidityTolerance);
    c.sensitivity = SampleRateSensitivity(cfg, {v.scenario}, o, {"ise", "iae"});
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace

void RunCompareSimulations(CompareData& d) {
  const std::size_t nv = d.variants.size(), ns = d.sets.size();
  d.runs.assign(nv, std::vector<Evaluation>(ns));
  d.checks.assign(ns, {});
  // Independent pure runs: spread over a few threads; results do not depend on the order.
  // A variant's sets run together on the lanes (EvaluateRuns: the same results as one by one).
  std::vector<std::function<void()>> jobs;
  for (std::size_t v = 0; v < nv; ++v)
    jobs.push_back([&d, v, ns] {
      std::vector<LaneRun> runs;
      for (std::size_t i = 0; i < ns; ++i)
        runs.push_back({ConfigFor(d.sets[i], d.variants[v]), d.variants[v].scenario});
      d.runs[v] = EvaluateRuns(runs, d.options, LaneWidth(), nullptr, /*record=*/true);
    });
  for (std::size_t i = 0; i < ns; ++i)
    jobs.push_back([&d, i] { d.checks[i] = ChecksOf(d.sets[i], d.variants, d.options); });
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  ParallelFor(jobs.size(), std::min(hw, 4u), [&jobs](std::size_t k) { jobs[k](); });
}

Json CompareSensitivityJson(const CompareData& d) {
  const CompareVariant& v = d.variants.front();
  Json sets = Json::array();
  for (const CompareSet& s : d.sets) {
    SensitivityArgs sa;
    if (s.file.empty())
      sa.controller = s.config.name;
    else
      sa.gains_file = s.file;
    sa.scenarios = {v.scenario_arg};
    sa.reference_filter = ToString(ConfigFor(s, v).reference_filter);
    sa.no_morris = true;
    try {
      sets.push_back({{"set", s.label}, {"sensitivity", RunSensitivityJson(sa)}});
    } catch (const InputError& e) {  // e.g. the set fails on the variant: say so, go on
      sets.push_back({{"set", s.label}, {"error", e.what()}});
    }
  }
  return {{"variant", v.spec}, {"sets", sets}};
}

int RunCompareCommand(const CompareArgs& a, std::ostream& out, std::ostream& err) {
  CompareData d = PrepareCompare(a);
  const Json validation = a.validation_dir.empty()
                              ? Json(nullptr)
                              : CompareValidationJson(a.validation_dir, d.sets, a.out_dir);
  OutputRun dir(a.out_dir, a.force);  // every input is valid: only now is DIR.partial created
  const std::string plots_dir = dir.work() + "/plots";
  EnsureOutputDir(plots_dir);
  err << "[compare] " << d.sets.size() - 1 << " set(s) and the paper's " << d.sets[0].config.name
      << " on " << d.variants.size() << " variant(s)\n";
  RunCompareSimulations(d);
  const Json sensitivity = a.sensitivity ? CompareSensitivityJson(d) : Json();
  const PlotOutput plots = WritePlots(plots_dir, CompareDataFiles(d), CompareFigures(d), err);
  Json j = ComparisonJson(d, plots);
  if (!validation.is_null()) j["validation"] = validation;
  if (a.sensitivity) j["sensitivity"] = sensitivity;
  WriteFileAtomic(dir.work() + "/comparison.json", j.dump(2) + "\n");
  WriteFileAtomic(dir.work() + "/report.md", CompareReportMarkdown(j));
  dir.Commit();
  for (const std::string& f : plots.failures) err << "[compare] " << f << "\n";
  out << "wrote " << dir.final() << "/report.md, " << dir.final() << "/comparison.json and "
      << plots.scripts.size() << " figure script(s) in " << dir.final() << "/plots";
  if (plots.gnuplot_found) out << " (" << plots.pngs.size() << " PNG rendered)";
  out << "\n";
  return plots.failures.empty() ? 0 : 1;
}

}  // namespace smctune
