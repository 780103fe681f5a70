// A study: the configurations of one table (or one section) of the paper, each with the values
// the paper prints for it, and derived rows computed from those runs or by formula. Studies are
// data (data/studies/*.toml, docs/study_format.md); this is their in-memory form.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "models/loop_config.h"
#include "solvers/simulation_options.h"
#include "studies/spec/measure.h"
#include "studies/spec/published_value.h"

namespace obsverify {

// Round-off ensemble of one run (studies/roundoff.h). By default every STA run under the
// paper's Euler scheme gets the default ensemble, since its figures can sit on the exact
// invariant eo = 0; `roundoff = false` turns it off, `roundoff = true` turns it on elsewhere.
struct RoundoffSpec {
  std::optional<bool> enabled;  // unset: the default above
  double scale = 1.0;           // the unit of a one-ulp kick, eps max(|value|, scale)
  bool Enabled(const LoopConfig& c, const SimulationOptions& o) const {
    return enabled.value_or(IsSta(c.scheme) && o.solver == "euler");
  }
};

struct StudyRun {
  std::string id;
  std::string label;
  LoopConfig config;
  SimulationOptions options;
  RoundoffSpec roundoff;
  // Metric name ("ise", "isc.median", ...) -> the value the paper prints for this run.
  std::map<std::string, PublishedValue> published;
  std::string note;
};

struct DerivedRow {
  std::string id;
  std::string label;
  Measure measure;
  std::optional<PublishedValue> published;
  std::string note;
};

// A step-convergence ladder of one configuration (studies/convergence.h), run by `reproduce`
// for the convergence plots and tables.
struct ConvergenceSpec {
  std::string id;
  std::string label;
  LoopConfig config;
  SimulationOptions options;  // dt unused
  std::vector<double> dts;
  std::string reference_solver = "cvode-bdf";
  std::string note;
};

// A synthesised hardware run (replay/rig_synth.h): the paper's tracking protocol on the
// non-ideal rig plant, repeated over seeds. It stands in for the rig where no log is
// published; it is never the authors' hardware, and the report labels it so.
struct RigRunSpec {
  std::string id;
  std::string label;
  Scheme scheme = Scheme::kStaSign;
  ControlGains gains{400, 40};
  double L = 40;
  std::vector<std::uint64_t> seeds{1};
  std::map<std::string, PublishedValue> published;  // "ise", "itae", "isc": the paper's mean
  std::string note;
};

struct Study {
  std::string id;
  std::string title;
  std::string where;  // "Table 2", "Section 3"
  std::string description;
  std::string path;  // file it came from
  std::vector<StudyRun> runs;
  std::vector<DerivedRow> derived;
  std::vector<ConvergenceSpec> convergence;
  std::vector<RigRunSpec> rig_runs;

  const StudyRun* FindRun(std::string_view id) const;
  const DerivedRow* FindDerived(std::string_view id) const;
};

// Metric names a run can be asked for: the simulation metrics, the saturation count, and for
// runs with a round-off ensemble the ensemble statistics of each simulation metric.
bool IsRunMetric(std::string_view name, bool has_ensemble);

}  // namespace obsverify
