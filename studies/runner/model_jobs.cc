// The jobs of the studies' entries on other models: every simulation (a run, a member of its
// ensemble, a step of a ladder, a point of a map) is one job of DistributedFor, each into its
// own slot, so results do not depend on the thread or rank count.
#include <cmath>

#include "studies/distributed_for.h"
#include "studies/model_codec.h"
#include "studies/progress.h"
#include "studies/runner/study_runner.h"

namespace obsverify {
namespace {

enum class ModelJobKind { kRun, kMember, kLadderStep, kMapPoint };

struct ModelJob {
  std::size_t study = 0;
  ModelJobKind kind = ModelJobKind::kRun;
  std::size_t entry = 0;  // index into the study's model_runs, model_ladders or model_maps
  std::size_t sub = 0;    // member, step or point
};

ModelRunResult RunJob(const Study& s, const ModelJob& j, const ModelRunOutcome* outcome) {
  switch (j.kind) {
    case ModelJobKind::kRun: {
      const ModelRunSpec& run = s.model_runs[j.entry];
      return run.config->Simulate(run.options);
    }
    case ModelJobKind::kMember: {
      const ModelRunSpec& run = s.model_runs[j.entry];
      const auto c = outcome->members[j.sub].Apply(*run.config, run.roundoff_options.scale);
      return c->Simulate(run.options);
    }
    case ModelJobKind::kLadderStep: {
      const ModelLadderSpec& l = s.model_ladders[j.entry];
      SimulationOptions o = l.options;
      o.dt = l.dts[j.sub];
      return l.config->Simulate(o);
    }
    case ModelJobKind::kMapPoint:
      break;
  }
  const ModelMapOptions& m = s.model_maps[j.entry].options;
  const ModelMapRun p = ModelMapPoint(m, j.sub % m.x.values.size(), j.sub / m.x.values.size());
  return p.config->Simulate(p.options);
}

// The jobs in a fixed order: study by study, the runs (each followed by its members), the
// ladders' steps, the maps' points.
std::vector<ModelJob> PlanJobs(std::vector<StudyResults>& results) {
  std::vector<ModelJob> jobs;
  for (std::size_t si = 0; si < results.size(); ++si) {
    const Study& s = *results[si].study;
    StudyResults& out = results[si];
    out.model_runs.resize(s.model_runs.size());
    out.model_ladders.resize(s.model_ladders.size());
    out.model_maps.resize(s.model_maps.size());
    for (std::size_t r = 0; r < s.model_runs.size(); ++r) {
      jobs.push_back({si, ModelJobKind::kRun, r, 0});
      if (!s.model_runs[r].roundoff) continue;
      ModelRunOutcome& o = out.model_runs[r];
      o.members = ModelRoundoffMembers(s.model_runs[r].config->model(),
                                       s.model_runs[r].roundoff_options, &o.ensemble_note);
      for (std::size_t m = 0; m < o.members.size(); ++m)
        jobs.push_back({si, ModelJobKind::kMember, r, m});
    }
    for (std::size_t l = 0; l < s.model_ladders.size(); ++l)
      for (std::size_t k = 0; k < s.model_ladders[l].dts.size(); ++k)
        jobs.push_back({si, ModelJobKind::kLadderStep, l, k});
    for (std::size_t m = 0; m < s.model_maps.size(); ++m) {
      const ModelMapOptions& o = s.model_maps[m].options;
      for (std::size_t p = 0; p < o.x.values.size() * o.y.values.size(); ++p)
        jobs.push_back({si, ModelJobKind::kMapPoint, m, p});
    }
  }
  return jobs;
}

}  // namespace

long RunModelEntries(std::vector<StudyResults>& results, const RunnerOptions& options) {
  const std::vector<ModelJob> jobs = PlanJobs(results);
  if (jobs.empty()) return 0;
  std::vector<ModelRunResult> out;
  {
    ProgressLine progress = ProgressLine::OnStderr(
        "model simulations", static_cast<long>(jobs.size()), options.progress);
    DistributedFor(
        static_cast<long>(jobs.size()), options.threads, out,
        [&](long i) {
          const ModelJob& j = jobs[i];
          const StudyResults& r = results[j.study];
          return RunJob(*r.study, j,
                        j.kind == ModelJobKind::kMember ? &r.model_runs[j.entry] : nullptr);
        },
        progress.Callback(), options.stop);
  }
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const ModelJob& j = jobs[i];
    StudyResults& r = results[j.study];
    switch (j.kind) {
      case ModelJobKind::kRun:
        r.model_runs[j.entry].result = std::move(out[i]);
        break;
      case ModelJobKind::kMember:
        r.model_runs[j.entry].member_results.push_back(std::move(out[i]));
        break;
      case ModelJobKind::kLadderStep:
        r.model_ladders[j.entry].runs.push_back(std::move(out[i]));
        break;
      case ModelJobKind::kMapPoint: {
        const ModelMapOptions& o = r.study->model_maps[j.entry].options;
        MapResult& m = r.model_maps[j.entry];
        if (m.xs.empty()) {
          m.xs = o.x.values;
          m.ys = o.y.values;
          m.ran = true;
          m.reason.clear();
        }
        m.points.push_back(
            ModelMapValue(o, j.sub % o.x.values.size(), j.sub / o.x.values.size(), out[i]));
        m.failed += !m.points.back().ok;
        ++m.simulations;
        break;
      }
    }
  }
  for (StudyResults& r : results)
    for (std::size_t k = 0; k < r.model_runs.size(); ++k) {
      ModelRunOutcome& o = r.model_runs[k];
      if (!o.members.empty())
        o.ensemble = SummariseModelEnsemble(r.study->model_runs[k].config->model(), o.result,
                                            o.member_results);
    }
  return static_cast<long>(jobs.size());
}

}  // namespace obsverify
