// The results of a study's entries on another registered model (studies/spec/model_study.h):
// its runs with their round-off ensembles, its step ladders and its maps. Run by
// studies/runner/model_jobs.cc beside the pendulum's jobs, through the same distribution over
// threads and ranks, each job into its own slot.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "solvers/systems/model_registry.h"
#include "studies/map.h"
#include "studies/model_roundoff.h"
#include "studies/spec/study.h"
#include "studies/work_limits.h"

namespace obsverify {

struct ModelRunOutcome {
  ModelRunResult result;  // the run as specified
  std::vector<ModelRoundoffMember> members;
  std::vector<ModelRunResult> member_results;  // parallel to members
  std::string ensemble_note;                   // what the ensemble leaves out for this model
  std::optional<ModelEnsembleSummary> ensemble;

  // A metric of the model by name ("x_pp"), or with an ensemble "<metric>.<stat>" (min,
  // median, max, spread); of member `member` (0-based) instead of the exact run when >= 0.
  std::optional<double> Metric(const Model& model, std::string_view name, std::string* why,
                               int member = -1) const;
};

struct ModelLadderOutcome {
  std::vector<ModelRunResult> runs;  // parallel to the ladder's dts
  // The observed order of metric m between steps i and i + 1, log(m_i / m_{i+1}) / log(h_i /
  // h_{i+1}); nullopt when either value is not positive.
  std::optional<double> Order(const ModelLadderSpec& spec, int metric, std::size_t i) const;
  // "<metric>.order" (the last pair), "<metric>.ratio" (m at the second finest step over m at
  // the finest), "<metric>.finest", and from the three finest steps "<metric>.observed_order"
  // (the order of the changes, as `obsverify converge` reports it) and "<metric>.richardson".
  std::optional<double> Metric(const ModelLadderSpec& spec, std::string_view name,
                               std::string* why) const;
  std::optional<double> ThreeGrid(const ModelLadderSpec& spec, int metric, bool richardson,
                                  std::string* why) const;
};

// "<id>.min", "<id>.max" of a map: the least and largest value over its points; nullopt when
// a point failed.
std::optional<double> ModelMapStat(const MapResult& map, std::string_view stat, std::string* why);

// The simulations and steps of a study's model entries.
WorkCount ModelEntriesWork(const Study& s);

}  // namespace obsverify
