#pragma once
// Regeneration of the paper's Table 3 (scenario paper-4.1, Table 2 gains) and of the
// paper-4.2 tracking comparison of RBFDOSPNFTSM with reference filters none / fd / atd.

#include <string>
#include <vector>

#include "core/controller.hpp"
#include "objectives/evaluate.hpp"
#include "results/json_io.hpp"

namespace smctune {

/// Table 3 of the paper (J. Control Sci. Eng. 2019, 8146901), ISE and IAE of e1 on paper-4.1.
struct PaperTable3Entry {
  PaperController controller;
  double ise;
  double iae;
};
const std::vector<PaperTable3Entry>& PaperTable3();

struct Table3Row {
  PaperController controller;
  Outcome outcome;
  double ise, iae;                  ///< regenerated
  double paper_ise, paper_iae;      ///< Table 3
  double ise_half_ts, iae_half_ts;  ///< the same controller sampled at Ts/2
};

struct TrackingRow {
  ReferenceFilter filter;
  Outcome outcome;
  Metrics metrics;
};

/// One paper case in both realisations (core/discrete_realisation.hpp).
struct RealisationRow {
  std::string controller, scenario;
  ReferenceFilter filter = ReferenceFilter::kFd;
  Outcome continuous_outcome = Outcome::kOk, discrete_outcome = Outcome::kOk;
  Metrics continuous, discrete;
};

struct PaperReport {
  std::vector<Table3Row> table3;
  std::vector<TrackingRow> tracking;  ///< RBFDOSPNFTSM on paper-4.2
  /// Table 3's controllers on paper-4.1, then RBFDOSPNFTSM on paper-4.2 with each filter.
  std::vector<RealisationRow> realisations;
  SimOptions options;
};

/// Runs every Table 3 controller on paper-4.1 (and at Ts/2), and RBFDOSPNFTSM on paper-4.2 with
/// each reference filter; each of these runs again in the discrete realisation.
PaperReport RunPaperReport(const SimOptions& options);

std::string PaperReportMarkdown(const PaperReport& r);
/// {"rows": [{controller, ise, iae, paper_ise, paper_iae, rel_diff_ise, rel_diff_iae,
///            ise_half_ts, iae_half_ts, outcome}], "tracking": [...], "provenance": ...}
Json PaperReportJson(const PaperReport& r);

}  // namespace smctune
