// The departure sweeps of a study set (studies/departure.h): one job per sweep and kick shape.
#include <vector>

#include "studies/parallel_for.h"
#include "studies/progress.h"
#include "studies/runner/study_runner.h"

namespace obsverify {

void RunDepartureSweeps(std::vector<StudyResults>& results, const RunnerOptions& options) {
  struct Job {
    std::size_t study, entry;
  };
  std::vector<Job> jobs;
  for (std::size_t s = 0; s < results.size(); ++s) {
    const Study& st = *results[s].study;
    results[s].departures.resize(st.departure_sweeps.size());
    for (std::size_t i = 0; i < st.departure_sweeps.size(); ++i) jobs.push_back({s, i});
  }
  ProgressLine progress =
      ProgressLine::OnStderr("departure sweeps", static_cast<long>(jobs.size()), options.progress);
  // One job per sweep, so that its shapes share one nominal run (DepartureSweep).
  ParallelFor(
      static_cast<long>(jobs.size()), options.threads,
      [&](long j) {
        StudyResults& s = results[jobs[j].study];
        const DepartureSweepSpec& d = s.study->departure_sweeps[jobs[j].entry];
        const StudyRun& run = *s.study->FindRun(d.run);
        DepartureOutcome& out = s.departures[jobs[j].entry];
        out.sweeps = DepartureSweep(run.config, run.options, d.shapes.All(),
                                    UniformTimes(0, run.options.T, d.points), 1);
        for (const DepartureSweepResult& sweep : out.sweeps)
          out.fits.push_back(FitChattering(sweep, d.fit_from));
      },
      progress.Callback(), options.stop);
}

}  // namespace obsverify
