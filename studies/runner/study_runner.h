// Runs studies: every simulation of every run (and of its round-off ensemble) is one job;
// the jobs of all studies are spread over the threads (and the ranks of an MPI run) together
// (studies/distributed_for.h), each writes its own slot, so results do not depend on the
// thread or rank count. Derived rows are then evaluated from the results.
#pragma once

#include <atomic>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "solvers/simulation_result.h"
#include "studies/convergence.h"
#include "studies/departure.h"
#include "studies/map.h"
#include "studies/roundoff.h"
#include "studies/runner/model_results.h"
#include "studies/spec/study.h"
#include "studies/spec/toml_reader.h"
#include "studies/spectrum.h"
#include "studies/work_limits.h"
#include "studies/work_precision.h"

namespace obsverify {

struct RunOutcome {
  SimulationResult result;  // the run as specified: the exact run
  // Grid samples t_k at which the law saturated (|u| > u_max before clipping); the paper
  // says "four to six samples in all runs".
  long saturated_samples = 0;
  // STA: the exact run kept eo = xh1 - x1 exactly zero at every grid point (docs/model.md
  // §1.4): it sits on the non-generic invariant, and the STA collapsed onto the nominal loop.
  bool on_invariant = false;
  // The round-off ensemble (studies/roundoff.h), when the run has one.
  std::vector<RoundoffMember> members;
  std::vector<SimulationResult> member_results;  // parallel to members
  std::vector<char> member_on_invariant;         // parallel to members: stayed on eo = 0
  std::vector<std::string> skipped;              // realisations this machine cannot run
  std::optional<EnsembleSummary> ensemble;
  // The run with its kick_sweep target moved by each size of the study's kick_sweep.
  std::vector<SimulationResult> kick_sweep;

  // "ise", "itae", "isc", "saturated_samples", "steps", or "<metric>.<stat>" of the ensemble;
  // of member `member` (0-based) instead of the exact run when member >= 0.
  std::optional<double> Metric(std::string_view name, std::string* why, int member = -1) const;
};

// A synthesised hardware run over its seeds (replay/rig_synth.h).
struct RigRunOutcome {
  std::vector<Metrics> per_seed;
  Metrics mean, stddev;  // sample standard deviation over the seeds
  std::optional<double> Metric(std::string_view name, std::string* why) const;
};

struct DerivedOutcome {
  std::optional<double> value;
  std::string error;
};

// A recorded time response: every grid sample from t = 0 (a rig trace: every logged sample).
struct TraceOutcome {
  double h = 0;  // sample spacing
  std::vector<double> t;
  // "e1", "u", "observer_error" (xh2 - x2) of a simulation; "u" (the duty) of a rig trace.
  std::map<std::string, std::vector<double>, std::less<>> signals;
  bool synthesised = false;  // from a [[rig_run]]
};

struct SpectrumOutcome {
  // Parallel to the spectrum's traces; empty when the trace has fewer than two samples from
  // `from`.
  std::vector<std::optional<SpectrumBands>> bands, comb;
};

// A departure sweep (DepartureSweepSpec): one sweep per kick shape, and its chattering fit.
struct DepartureOutcome {
  std::vector<DepartureSweepResult> sweeps;  // parallel to spec.shapes.All()
  std::vector<ChatteringFit> fits;           // parallel to sweeps
};

struct StudyResults {
  const Study* study = nullptr;
  std::vector<RunOutcome> runs;         // parallel to study->runs
  std::vector<DerivedOutcome> derived;  // parallel to study->derived
  std::vector<RigRunOutcome> rig_runs;  // parallel to study->rig_runs
  // Run only with RunnerOptions::figures, each parallel to its spec list.
  std::vector<ConvergenceReport> convergence;
  std::vector<TraceOutcome> traces;
  std::vector<SpectrumOutcome> spectra;
  std::vector<WorkPrecisionResult> work_precision;
  // The [[map]] entries with report = true (the others stay "not run").
  std::vector<MapResult> maps;
  std::vector<DepartureOutcome> departures;  // parallel to study->departure_sweeps
  // The entries on other models (studies/runner/model_results.h), each parallel to its spec
  // list: always run, since claims measure them.
  std::vector<ModelRunOutcome> model_runs;
  std::vector<ModelLadderOutcome> model_ladders;
  std::vector<MapResult> model_maps;

  const TraceOutcome* FindTrace(std::string_view id) const;
};

struct RunnerOptions {
  int threads = 0;  // 0: std::thread::hardware_concurrency()
  // A progress line on stderr (studies/progress.h); callers pass isatty(stderr) unless the
  // user asked for none.
  bool progress = false;
  // Also run the ladders, traces, spectra, maps and work-precision sweeps (what the report
  // shows beside the tables; no claim measures them).
  bool figures = false;
  // Also run the [[departure_sweep]] entries (the `study` command; `figures` includes them).
  bool departures = false;
  // Set by a caller that may cancel the run (the Python module, on Ctrl-C): read between jobs;
  // once true, Run throws Cancelled (studies/parallel_for.h). Null: never cancelled.
  const std::atomic<bool>* stop = nullptr;
  // The most simulations and steps the set may take (studies/work_limits.h): the runs, their
  // kicks and members, and with `figures` the maps that reproduce shows.
  WorkLimits limits = {};
  // Run a simulation repeated across the set (the same configuration and options, bit for bit)
  // once and share its result; off only to check that sharing changes no result.
  bool memo = true;
};

// The longest chain of derived rows evaluated at once, each row waiting for the value of the
// next (docs/study_format.md). Every row is evaluated once per request, in file order, so a
// chain in which each row refers to earlier ones never waits more than one level; a longer
// wait is an error naming the limit, so that no file can exhaust the stack.
inline constexpr int kMaxDerivedDepth = 64;

// A study set beyond its limits: "path: the study's runs need ...", "path:line: map 'id' needs
// ...", or "the N studies together need ...". A data-file error, so every front end reports it
// as bad input.
class WorkLimitError : public DataFileError {
 public:
  using DataFileError::DataFileError;
};

// The simulations and steps of a study's runs, their kicks and round-off members, and of its
// entries on other models (their runs, members, ladder steps and map points).
WorkCount StudyRunsWork(const Study& s);

// The results of a set of studies and the resolution of references into them.
class StudySet {
 public:
  // `studies` must outlive the set. Throws WorkLimitError, before anything runs, when the work
  // counted (StudyRunsWork, MapWork) is beyond options.limits.
  static StudySet Run(std::span<const Study> studies, const RunnerOptions& options);

  const std::vector<StudyResults>& results() const { return results_; }
  const StudyResults* Find(std::string_view study_id) const;

  // What an evaluation touched: a run with an ensemble; (member >= 0) a run whose member
  // stayed on the exact invariant.
  struct MemberInfo {
    bool ensemble = false;
    bool on_invariant = false;
    // The member was kicked during the run (the departure design) at this time; NaN otherwise.
    double kick_t = std::numeric_limits<double>::quiet_NaN();
  };
  // Measured: "study/run.metric" or "study/derived_id"; with member >= 0, the value in round-off
  // member `member` of every run that has an ensemble (runs without one give their exact
  // value), so that ratios and differences are formed member by member.
  std::optional<double> Measured(std::string_view ref, std::string* why, int member = -1,
                                 MemberInfo* info = nullptr) const;
  // Published: the same references, the paper's value for that cell.
  std::optional<double> Published(std::string_view ref, std::string* why) const;
  // Resolver for expressions over this set ([measured] and {published} references), in the
  // exact runs (member -1) or in round-off member `member`.
  ReferenceResolver Resolver(int member = -1, MemberInfo* info = nullptr) const;
  // The largest ensemble of any run (the members a figure is evaluated over).
  int MaxMembers() const;
  // How many times a derived row's measure has been evaluated: once per row and request
  // (the rows are memoised), however often other rows refer to it.
  long DerivedEvaluations() const { return *evaluations_; }
  // How many simulations of runs, kicks and members Run performed (repeats shared, RunnerOptions
  // memo, are not counted again).
  long Simulations() const { return simulations_; }

 private:
  struct DerivedRequest;
  void RunFigures(const RunnerOptions& options);
  // Every derived row's value, in file order (Run's last step).
  void EvaluateAllDerived();
  void RunMaps(const RunnerOptions& options);
  void IndexRows();
  std::optional<std::size_t> DerivedIndex(const StudyResults& s, std::string_view id) const;
  std::optional<double> EvaluateDerived(const StudyResults& s, std::size_t i, std::string* why,
                                        DerivedRequest* request, MemberInfo* touched) const;
  std::optional<double> MeasuredModel(const StudyResults& s, const StudyReference& parts,
                                      std::string_view ref, std::string* why, int member,
                                      MemberInfo* info, bool* found) const;
  std::optional<double> EvaluateRequest(const StudyResults& s, std::size_t i, std::string* why,
                                        int member, MemberInfo* info) const;
  std::vector<StudyResults> results_;
  // Parallel to results_: each study's derived and run ids, to their index.
  std::vector<std::unordered_map<std::string_view, std::size_t>> derived_index_, run_index_;
  bool derived_done_ = false;  // results_[].derived hold every row's value
  long simulations_ = 0;
  std::shared_ptr<std::atomic<long>> evaluations_ = std::make_shared<std::atomic<long>>(0);
};

// Runs every study's departure sweeps (with RunnerOptions::figures), in parallel over the
// sweeps; results do not depend on the thread count (studies/runner/departure_figures.cc).
void RunDepartureSweeps(std::vector<StudyResults>& results, const RunnerOptions& options);

// Runs every study's entries on other models (studies/runner/model_jobs.cc); returns the
// simulations it took.
long RunModelEntries(std::vector<StudyResults>& results, const RunnerOptions& options);

// True when stderr is a terminal (progress is shown only then).
bool StderrIsTerminal();

}  // namespace obsverify
