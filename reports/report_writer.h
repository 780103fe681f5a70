// obsverify reproduce: every table of the paper recomputed beside the published values, the
// claims with their verdicts, step-convergence ladders, time responses and the control
// spectrum, as report.md + report.html + tables/*.csv|json + plots/*.svg.
#pragma once

#include <string>
#include <vector>

namespace obsverify::cli {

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

// Writes into a fresh folder next to out_dir and moves it into place at the end, so a failed
// run leaves no half-written report. Refuses an existing out_dir that is not a report folder.
// Throws DataFileError (malformed data) or std::runtime_error (I/O).
ReproduceSummary Reproduce(const ReproduceOptions& options);

}  // namespace obsverify::cli
