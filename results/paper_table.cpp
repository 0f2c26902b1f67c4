#include "results/paper_table.hpp"

#include <cstdio>

#include "core/math.hpp"
#include "results/run_io.hpp"

namespace smctune {

const std::vector<PaperTable3Entry>& PaperTable3() {
  // Table 3 of the paper, as printed.
  static const std::vector<PaperTable3Entry> t = {
      {PaperController::kNtsm, 2.0317e-04, 0.0229},
      {PaperController::kNftsm, 1.6484e-04, 0.0211},
      {PaperController::kSpnftsm, 2.0334e-04, 0.0154},
      {PaperController::kRbfspnftsm, 1.5577e-04, 0.0062},
      {PaperController::kRbfdospnftsm, 1.5375e-04, 0.0050}};
  return t;
}

namespace {
// The row of c on sc given its continuous run: the same set simulated in the discrete realisation.
RealisationRow BothRealisations(ControllerConfig c, const Scenario& sc, const SimOptions& o,
                                const Evaluation& continuous) {
  RealisationRow row{
      c.name, sc.name, c.reference_filter, continuous.sim.outcome, Outcome::kOk, continuous.metrics,
      {}};
  c.realisation = Realisation::kDiscrete;
  const Evaluation d = Evaluate(c, sc, o);
  row.discrete_outcome = d.sim.outcome;
  row.discrete = d.metrics;
  return row;
}
}  // namespace

PaperReport RunPaperReport(const SimOptions& options) {
  PaperReport rep;
  rep.options = options;
  const Scenario s41 = BuiltinScenario("paper-4.1");
  Scenario s41_half = s41;
  s41_half.sample_time = s41.sample_time / 2.0;
  for (const PaperTable3Entry& e : PaperTable3()) {
    const ControllerConfig c = PaperPreset(e.controller);
    const Evaluation ev = Evaluate(c, s41, options);
    const Evaluation half = Evaluate(c, s41_half, options);
    rep.table3.push_back({e.controller, ev.sim.outcome, ev.metrics[MetricId::kIse],
                          ev.metrics[MetricId::kIae], e.ise, e.iae, half.metrics[MetricId::kIse],
                          half.metrics[MetricId::kIae]});
    rep.realisations.push_back(BothRealisations(c, s41, options, ev));
  }
  const Scenario s42 = BuiltinScenario("paper-4.2");
  for (ReferenceFilter f : {ReferenceFilter::kNone, ReferenceFilter::kFd, ReferenceFilter::kAtd}) {
    ControllerConfig c = PaperPreset(PaperController::kRbfdospnftsm);
    c.reference_filter = f;
    const Evaluation ev = Evaluate(c, s42, options);
    rep.tracking.push_back({f, ev.sim.outcome, ev.metrics});
    rep.realisations.push_back(BothRealisations(c, s42, options, ev));
  }
  return rep;
}

namespace {
double Rel(double a, double b) { return (a - b) / b; }
std::string Pct(double r) { return FormatNumber("%+.2f%%", 100.0 * r); }

std::string FilterLabel(ReferenceFilter f) {
  switch (f) {
    case ReferenceFilter::kNone:
      return "none (oracle derivatives)";
    case ReferenceFilter::kFd:
      return "fd (finite differences)";
    case ReferenceFilter::kAtd:
      return "atd (tracking differentiator)";
  }
  return "?";
}
}  // namespace

namespace {
std::string RealisationMarkdown(const PaperReport& r) {
  std::string md =
      "\n## Continuous and discrete realisation (Table 2 gains)\n\n"
      "The continuous realisation integrates the controller's states with the plant; the "
      "discrete one advances them once per period from the sampled data (what `smctune export` "
      "writes in C; docs/export.md). Each metric in both, and the discrete one's change.\n\n"
      "| controller | scenario | filter | ISE cont. | ISE disc. | diff | IAE cont. | IAE disc. | "
      "diff | tv_u cont. | tv_u disc. | diff | outcomes |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const RealisationRow& w : r.realisations) {
    const Metrics &c = w.continuous, &d = w.discrete;
    md += "| " + w.controller + " | " + w.scenario + " | " + ToString(w.filter) + " | ";
    for (const auto& [id, format] :
         {std::pair{MetricId::kIse, "%.6e"}, {MetricId::kIae, "%.6e"}, {MetricId::kTvU, "%.6g"}})
      md += FormatNumber(format, c[id]) + " | " + FormatNumber(format, d[id]) + " | " +
            FormatNumber("%+.2e", Rel(d[id], c[id])) + " | ";
    md += ToString(w.continuous_outcome) + ", " + ToString(w.discrete_outcome) + " |\n";
  }
  return md;
}
}  // namespace

std::string PaperReportMarkdown(const PaperReport& r) {
  std::string md;
  md += "## Table 3 regenerated (paper-4.1, Table 2 gains)\n\n";
  md +=
      "| controller | ISE | paper ISE | diff | IAE | paper IAE | diff | ISE at Ts/2 | IAE at Ts/2 "
      "| outcome |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Table3Row& row : r.table3) {
    md += "| " + ToString(row.controller) + " | " + FormatNumber("%.4e", row.ise) + " | " +
          FormatNumber("%.4e", row.paper_ise) + " | " + Pct(Rel(row.ise, row.paper_ise)) + " | " +
          FormatNumber("%.4f", row.iae) + " | " + FormatNumber("%.4f", row.paper_iae) + " | " +
          Pct(Rel(row.iae, row.paper_iae)) + " | " + Pct(Rel(row.ise_half_ts, row.ise)) + " | " +
          Pct(Rel(row.iae_half_ts, row.iae)) + " | " + ToString(row.outcome) + " |\n";
  }
  md +=
      "\n\"at Ts/2\" is the change when the controller samples twice as fast: a different "
      "controller (its sample-rate sensitivity), not a numerical error.\n\n";
  md += "## Tracking with noise (paper-4.2, RBFDOSPNFTSM, Table 2 gains)\n\n";
  md +=
      "| reference filter | ISE vs clean | IAE vs clean | ISE vs given | IAE vs given | max abs u "
      "| "
      "tv_u | outcome |\n";
  md += "|---|---|---|---|---|---|---|---|\n";
  for (const TrackingRow& t : r.tracking) {
    md += "| " + FilterLabel(t.filter) + " | ";
    for (const auto& [id, format] : {std::pair{MetricId::kIse, "%.4e"},
                                     {MetricId::kIae, "%.4e"},
                                     {MetricId::kIseGiven, "%.4e"},
                                     {MetricId::kIaeGiven, "%.4e"},
                                     {MetricId::kUMax, "%.4g"},
                                     {MetricId::kTvU, "%.4g"}})
      md += FormatNumber(format, t.metrics[id]) + " | ";
    md += ToString(t.outcome) + " |\n";
  }
  md +=
      "\n\"vs clean\" is against eq. 58 without noise (what the user wants tracked); \"vs given\" "
      "is against the reference the controller used (the filter output for atd).\n";
  md += RealisationMarkdown(r);
  return md;
}

Json PaperReportJson(const PaperReport& r) {
  Json j;
  j["smctune"] = ProvenanceJson();
  j["simulation"] = SimOptionsToJson(r.options);
  Json rows = Json::array();
  for (const Table3Row& row : r.table3) {
    Json o;
    o["controller"] = ToString(row.controller);
    o["ise"] = row.ise;
    o["iae"] = row.iae;
    o["paper_ise"] = row.paper_ise;
    o["paper_iae"] = row.paper_iae;
    o["rel_diff_ise"] = Rel(row.ise, row.paper_ise);
    o["rel_diff_iae"] = Rel(row.iae, row.paper_iae);
    o["ise_half_ts"] = row.ise_half_ts;
    o["iae_half_ts"] = row.iae_half_ts;
    o["outcome"] = ToString(row.outcome);
    rows.push_back(o);
  }
  j["rows"] = rows;
  Json tr = Json::array();
  for (const TrackingRow& t : r.tracking) {
    Json o;
    o["controller"] = "RBFDOSPNFTSM";
    o["scenario"] = "paper-4.2";
    o["reference_filter"] = ToString(t.filter);
    o["outcome"] = ToString(t.outcome);
    o["metrics"] = MetricsToJson(t.metrics);
    tr.push_back(o);
  }
  j["tracking"] = tr;
  Json re = Json::array();
  for (const RealisationRow& w : r.realisations)
    re.push_back(
        {{"controller", w.controller},
         {"scenario", w.scenario},
         {"reference_filter", ToString(w.filter)},
         {"continuous",
          {{"outcome", ToString(w.continuous_outcome)}, {"metrics", MetricsToJson(w.continuous)}}},
         {"discrete",
          {{"outcome", ToString(w.discrete_outcome)}, {"metrics", MetricsToJson(w.discrete)}}}});
  j["realisations"] = re;
  return j;
}

}  // namespace smctune
