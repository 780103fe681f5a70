// The departure sweeps of a study set (studies/departure.h): one job per sweep and kick shape.
#include <vector>

#include "studies/parallel_for.h"
#include "studies/progress.h"
#include "studies/runner/study_runner.h"

namespace obsverify {

void RunDepartureSweeps(std::vector<StudyResults>& results, const RunnerOptions& options) {
  struct Job {
    std::size_t study, entry, shape;
  };
  std::vector<Job> jobs;
  for (std::size_t s = 0; s < results.size(); ++s) {
    const Study& st = *results[s].study;
    results[s].departures.resize(st.departure_sweeps.size());
    for (std::size_t i = 0; i < st.departure_sweeps.size(); ++i) {
      const std::size_t n = st.departure_sweeps[i].shapes.All().size();
      results[s].departures[i].sweeps.resize(n);
      results[s].departures[i].fits.resize(n);
      for (std::size_t k = 0; k < n; ++k) jobs.push_back({s, i, k});
    }
  }
  ProgressLine progress =
      ProgressLine::OnStderr("departure sweeps", static_cast<long>(jobs.size()), options.progress);
  ParallelFor(
      static_cast<long>(jobs.size()), options.threads,
      [&](long j) {
        StudyResults& s = results[jobs[j].study];
        const DepartureSweepSpec& d = s.study->departure_sweeps[jobs[j].entry];
        const StudyRun& run = *s.study->FindRun(d.run);
        const KickShape shape = d.shapes.All()[jobs[j].shape];
        DepartureOutcome& out = s.departures[jobs[j].entry];
        out.sweeps[jobs[j].shape] = DepartureSweep(run.config, run.options, {shape},
                                                   UniformTimes(0, run.options.T, d.points), 1)
                                        .front();
        out.fits[jobs[j].shape] = FitChattering(out.sweeps[jobs[j].shape], d.fit_from);
      },
      progress.Callback(), options.stop);
}

}  // namespace obsverify
