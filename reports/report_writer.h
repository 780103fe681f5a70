// obsverify reproduce: every table of the paper recomputed beside the published values, the
// claims with their verdicts, step-convergence ladders, time responses and the control
// spectrum, as report.md + report.html + tables/*.csv|json + plots/*.svg. What the report shows
// beside the tables is data too (docs/study_format.md); this file only lays it out.
#pragma once

#include <string>
#include <vector>

#include "reports/report_folder.h"

namespace obsverify::reports {

struct ReproduceOptions {
  std::string data_dir;
  std::string out_dir = "reports/out";
  int threads = 0;
  bool progress = false;
};

struct ReproduceSummary {
  std::string out_dir;
  int tables = 0, figures = 0, plots_failed = 0;
  int claims = 0, reproduced = 0, differs = 0, not_checkable = 0;
  double seconds = 0;
};

// Writes into a staging folder next to out_dir and moves it into place at the end, so a failed
// run leaves no half-written report; an existing out_dir is replaced only under the rules of
// reports/report_folder.h. Throws DataFileError (malformed data) or OutputError (out_dir may not
// be replaced, or a file cannot be written).
ReproduceSummary Reproduce(const ReproduceOptions& options);

}  // namespace obsverify::reports
