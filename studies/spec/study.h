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
#include "solvers/solver_registry.h"
#include "studies/roundoff.h"
#include "studies/spec/map_spec.h"
#include "studies/spec/measure.h"
#include "studies/spec/model_study.h"
#include "studies/spec/published_value.h"
#include "studies/work_precision.h"

namespace obsverify {

// Round-off ensemble of one run (studies/roundoff.h). By default every STA run under the
// paper's Euler scheme gets the default ensemble, since its figures can sit on the exact
// invariant eo = 0; `roundoff = false` turns it off, `roundoff = true` turns it on elsewhere.
struct RoundoffSpec {
  std::optional<bool> enabled;  // unset: the default above
  double scale = 1.0;           // the unit of a one-ulp kick, eps max(|value|, scale)
  // Points of the departure design (RoundoffOptions::departure_points); `roundoff_departures`.
  int departure_points = RoundoffOptions{}.departure_points;
  RoundoffOptions Options() const {
    RoundoffOptions o;
    o.scale = scale;
    o.departure_points = departure_points;
    return o;
  }
  bool Enabled(const LoopConfig& c, const SimulationOptions& o) const {
    return enabled.value_or(IsSta(c.scheme) && ParseSolver(o.solver) == SolverId::kEuler);
  }
};

struct StudyRun {
  std::string id;
  std::string label;
  LoopConfig config;
  SimulationOptions options;
  RoundoffSpec roundoff;
  // The round-off figures of the report (docs/study_format.md): the run repeated with one
  // initial value kicked by each size of kick_sweep (the singular point against the generic
  // plateau), and a strip plot of the run's ensemble.
  std::vector<double> kick_sweep;
  KickTarget kick_sweep_target = KickTarget::kEo;
  bool roundoff_plot = false;
  // Metric name ("ise", "isc.median", ...) -> the value the paper prints for this run.
  std::map<std::string, PublishedValue> published;
  std::string note;
};

// A departure sweep (studies/departure.h, docs/study_format.md): a run of the study kicked at
// each departure time t_d = j T / points, j = 0 .. points - 1, with every kick shape. The report
// plots each figure against t_d beside the paper's value; the chattering power is fitted from
// fit_from on (the transient left out).
struct DepartureSweepSpec {
  std::string id;
  std::string label;
  std::string run;  // a [[run]] of the same study
  int points = 60;
  KickShapes shapes{{3}, {1e-15}, {1, -1}};
  double fit_from = 10;  // s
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

// A recorded time response (docs/study_format.md, "Traces"): a [[run]] of the study simulated
// from t = 0 with every grid sample kept, or one seed of a [[rig_run]] (its logged duty).
struct TraceSpec {
  std::string id;
  std::string label;
  std::string run;                    // id of a [[run]] or a [[rig_run]] of the same study
  int roundoff_shift = 0;             // [[run]] only: start as round-off member k (0: as specified)
  std::optional<std::uint64_t> seed;  // [[rig_run]] only; default its first seed
};

// One frequency band; an edge is in Hz, or a fraction of the Nyquist frequency of the trace.
struct BandSpec {
  std::string name;
  double lo = 0, hi = 0;
  bool lo_nyquist = false, hi_nyquist = false;
};

// Energy of one signal of some traces by frequency band (studies/spectrum.h), from `from` s.
struct SpectrumSpec {
  std::string id;
  std::vector<std::string> traces;  // [[trace]] ids of the same study
  std::string signal = "u";
  double from = 0;
  std::vector<BandSpec> bands;
  int comb = 0;  // > 0: also that many log-spaced bands from comb_from_hz to Nyquist (plot)
  double comb_from_hz = 0.05;
  // trace id -> band name -> id of the claim (claims.toml) that quotes the paper's figure.
  std::map<std::string, std::map<std::string, std::string>> claims;
  // Presentation: section heading, paragraph, table caption, plot title and caption.
  std::string section, description, caption, title, plot_caption;
  std::string plot;  // plots/<plot>.svg; default spectrum_<id>
  int decimals = 2;  // of the percentages in the table
};

// A plot of one signal of some traces against t (reports/ renders it).
struct FigureSpec {
  std::string id;  // plots/<id>.svg
  std::vector<std::string> traces;
  std::vector<std::string> labels;  // parallel to traces; default the traces' labels
  std::string signal;
  double until = 0;  // s; 0: the whole trace
  std::string section, title, ylabel, caption;
};

// A metric of some runs against one of their parameters (plots/<id>.svg): each series is a list
// of run ids, plotted at (parameter of the run, metric of the run); `reference`, when set, is a
// run whose metric is drawn as a horizontal line (an h -> 0 limit, for instance).
struct SweepPlotSpec {
  std::string id;
  std::string x;  // dt, kp, kv, L, nu
  std::string y;  // a run metric (ise, itae, isc, eo_sup, e2_sup, u_tv, ...)
  std::vector<std::vector<std::string>> series;
  std::vector<std::string> labels;  // parallel to series
  std::string reference;            // a run id, or empty
  bool logx = true, logy = true;
  std::string section, description, title, xlabel, ylabel, caption;
};

// A matrix of relative errors against a reference run (reports/matrix_section.h): one row per
// distinct (scheme, solver) of `runs`, one column per (metric, step h), each cell
// run.metric / reference.metric - 1.
struct MatrixSpec {
  std::string id;  // the table's id and its CSV, tables/<id>.csv
  std::string section, title;
  std::string reference;          // a [[run]] of the study, not among `runs`
  std::vector<std::string> runs;  // [[run]] ids of the study, each with a fixed step
  std::vector<std::string> metrics;
};

// A work-precision sweep of one configuration (studies/work_precision.h).
struct WorkPrecisionSpec {
  std::string id;
  std::string label;
  LoopConfig config;
  double T = 60;
  std::vector<std::string> solvers;
  std::vector<double> dts, rtols;  // empty: WorkPrecisionOptions' own
  int repeats = 3;
  // The sweep this entry asks for: what the loader validates and the runner runs.
  WorkPrecisionOptions Options() const;
};

struct Study {
  std::string id;
  std::string title;
  std::string where;  // "Table 2", "Section 3"
  std::string description;
  std::string path;          // file it came from
  std::optional<int> order;  // position in the report; none: after those with one
  std::vector<StudyRun> runs;
  std::vector<DerivedRow> derived;
  std::vector<ConvergenceSpec> convergence;
  std::vector<RigRunSpec> rig_runs;
  std::vector<TraceSpec> traces;
  std::vector<SpectrumSpec> spectra;
  std::vector<FigureSpec> figures;
  std::vector<SweepPlotSpec> sweep_plots;
  std::vector<MatrixSpec> matrices;
  std::vector<MapSpec> maps;
  std::vector<WorkPrecisionSpec> work_precision;
  std::vector<DepartureSweepSpec> departure_sweeps;
  // Entries on another registered model (studies/spec/model_study.h).
  std::vector<ModelRunSpec> model_runs;
  std::vector<ModelLadderSpec> model_ladders;
  std::vector<ModelMapSpec> model_maps;

  const StudyRun* FindRun(std::string_view id) const;
  const DerivedRow* FindDerived(std::string_view id) const;
  const TraceSpec* FindTrace(std::string_view id) const;
  const ModelRunSpec* FindModelRun(std::string_view id) const;
  const ModelLadderSpec* FindModelLadder(std::string_view id) const;
  const ModelMapSpec* FindModelMap(std::string_view id) const;
};

// Metric names a run can be asked for: the simulation metrics, the saturation count, and for
// runs with a round-off ensemble the ensemble statistics of each simulation metric.
bool IsRunMetric(std::string_view name, bool has_ensemble);

}  // namespace obsverify
