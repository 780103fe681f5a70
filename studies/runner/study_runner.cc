#include "studies/runner/study_runner.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>

#include "replay/rig_synth.h"
#include "solvers/loop/simulate.h"
#include "solvers/metric_names.h"
#include "studies/distributed_for.h"
#include "studies/member_batches.h"
#include "studies/parallel_for.h"
#include "studies/progress.h"
#include "studies/result_codec.h"
#include "studies/runner/run_key.h"
#include "studies/spec/measure.h"
#include "studies/watched_run.h"

namespace obsverify {
namespace {

// What a job of StudySet::Run simulates for its run: the run as specified, one point of its
// kick sweep, or one member of its round-off ensemble.
enum class JobKind { kRun, kKick, kMember };

struct Job {
  std::size_t study, run;
  JobKind kind;
  int index;  // the kick sweep point or the member; 0 for the run itself
  LoopConfig config;
  SimulationOptions options;
  // Round-off members run in batches (studies/member_batches.h), a unit of work each.
  bool in_batch = false;
  long member0 = 0;  // the job index of member 0 of the run
};

struct JobResult {
  SimulationResult result;
  long saturated = 0;
  bool on_invariant = false;
};

// Only the run as specified needs the per-sample saturation count (a second recording); its
// round-off members and kicks need their metrics and path facts, which every run carries.
void Encode(ByteWriter& w, const JobResult& j) {
  Encode(w, j.result);
  w.I64(j.saturated);
  w.Bool(j.on_invariant);
}

void Decode(ByteReader& r, JobResult* j) {
  Decode(r, &j->result);
  j->saturated = static_cast<long>(r.I64());
  j->on_invariant = r.Bool();
}
static_assert(AggregateFieldCount<JobResult>() == 3, "update Encode/Decode(JobResult)");

std::optional<double> StatOf(const Spread& s, std::string_view stat) {
  if (stat == "median") return s.median;
  if (stat == "min") return s.min;
  if (stat == "max") return s.max;
  if (stat == "mean") return s.mean;
  if (stat == "stddev") return s.stddev;
  if (stat == "spread") return s.spread;
  return std::nullopt;
}

TraceOutcome RecordRun(const StudyRun& run, int shift) {
  TraceOutcome tr;
  tr.h = run.options.dt;
  LoopConfig c = run.config;
  // The start moved by +shift units of round-off, eps max(|xh2(0)|, scale) (studies/roundoff.h).
  if (shift > 0)
    c.xh2_0 += shift * std::numeric_limits<double>::epsilon() *
               std::max(std::abs(c.xh2_0), run.roundoff.scale);
  std::vector<double>&e1 = tr.signals["e1"], &u = tr.signals["u"],
  &xt2 = tr.signals["observer_error"];
  Recording rec;
  rec.every = 0;
  rec.sink = [&](const TrajectorySample& s) {
    tr.t.push_back(s.t);
    e1.push_back(s.out.e1);
    u.push_back(s.out.u);
    xt2.push_back(s.out.v - s.x[1]);
  };
  SimulationOptions full = run.options;
  full.t_from = 0;  // a trace always starts at 0
  Simulate(c, full, &rec);
  return tr;
}

TraceOutcome RecordRigRun(const RigRunSpec& spec, std::uint64_t seed) {
  RigSynthOptions o;
  o.experiment = RigExperiment::kTracking;
  o.scheme = spec.scheme;
  o.gains = spec.gains;
  o.L = spec.L;
  o.seed = seed;
  const RigLog log = SynthesiseTrackingRun(o).log;
  TraceOutcome tr;
  tr.synthesised = true;
  tr.h = log.size() >= 2 ? log.t[1] - log.t[0] : 0;
  tr.t = log.t;
  tr.signals["u"] = log.duty;
  return tr;
}

TraceOutcome RecordTrace(const Study& s, const TraceSpec& spec) {
  if (const StudyRun* run = s.FindRun(spec.run)) return RecordRun(*run, spec.roundoff_shift);
  for (const RigRunSpec& g : s.rig_runs)
    if (g.id == spec.run) return RecordRigRun(g, spec.seed.value_or(g.seeds.front()));
  return {};
}

std::vector<FrequencyBand> Bands(const SpectrumSpec& spec, double fn) {
  std::vector<FrequencyBand> out;
  for (const BandSpec& b : spec.bands)
    out.push_back({b.name, b.lo_nyquist ? b.lo * fn : b.lo, b.hi_nyquist ? b.hi * fn : b.hi});
  return out;
}

// Log-spaced narrow bands from comb_from_hz to Nyquist, for a plot of the spectrum.
std::vector<FrequencyBand> Comb(const SpectrumSpec& spec, double fn) {
  std::vector<FrequencyBand> out;
  const double f0 = spec.comb_from_hz;
  for (int k = 0; k < spec.comb; ++k) {
    const double lo = f0 * std::pow(fn / f0, static_cast<double>(k) / spec.comb);
    const double hi = f0 * std::pow(fn / f0, static_cast<double>(k + 1) / spec.comb);
    out.push_back({"", lo, hi});
  }
  return out;
}

SpectrumOutcome Analyse(const SpectrumSpec& spec, const StudyResults& s) {
  SpectrumOutcome out;
  for (const std::string& id : spec.traces) {
    const TraceOutcome* tr = s.FindTrace(id);
    std::vector<double> x;
    const auto it = tr->signals.find(spec.signal);
    for (std::size_t k = 0; it != tr->signals.end() && k < tr->t.size(); ++k)
      if (tr->t[k] >= spec.from - 1e-9) x.push_back(it->second[k]);
    out.bands.emplace_back();
    out.comb.emplace_back();
    if (x.size() < 2) continue;
    const double fn = 0.5 / tr->h;
    out.bands.back() = BandEnergies(x, tr->h, Bands(spec, fn));
    if (spec.comb > 0) out.comb.back() = BandEnergies(x, tr->h, Comb(spec, fn));
  }
  return out;
}

}  // namespace

const TraceOutcome* StudyResults::FindTrace(std::string_view id) const {
  for (std::size_t i = 0; i < study->traces.size() && i < traces.size(); ++i)
    if (study->traces[i].id == id) return &traces[i];
  return nullptr;
}

// One request for derived values (the pass at the end of Run, or one Measured call): every row
// is evaluated at most once, and what it touched is kept with its value, so that a row which
// many others refer to costs one evaluation.
struct StudySet::DerivedRequest {
  using Key = std::pair<const StudyResults*, std::size_t>;
  struct Entry {
    bool busy = false;  // being evaluated: met again, the rows refer to each other in a cycle
    std::optional<double> value;
    std::string why;
    MemberInfo touched;
  };
  int member = -1;
  bool track = false;  // collect MemberInfo
  std::map<Key, Entry> rows;
  std::vector<Key> chain;  // the rows being evaluated, outermost first
};

namespace {

void Touch(StudySet::MemberInfo* into, const StudySet::MemberInfo& from) {
  if (into == nullptr) return;
  into->ensemble |= from.ensemble;
  into->on_invariant |= from.on_invariant;
}

std::string RowName(const StudyResults& s, std::size_t i) {
  return s.study->id + "/" + s.study->derived[i].id;
}

}  // namespace

void StudySet::RunFigures(const RunnerOptions& options) {
  struct Job {
    std::size_t study, entry;
  };
  std::vector<Job> ladders, traces;
  for (std::size_t s = 0; s < results_.size(); ++s) {
    const Study& st = *results_[s].study;
    results_[s].convergence.resize(st.convergence.size());
    results_[s].traces.resize(st.traces.size());
    for (std::size_t i = 0; i < st.convergence.size(); ++i) ladders.push_back({s, i});
    for (std::size_t i = 0; i < st.traces.size(); ++i) traces.push_back({s, i});
  }
  // One pool for both, the ladders (several runs each) first: a phase of its own would leave a
  // thread idle while the last ladder runs. Each job writes its own slot.
  const long n_ladders = static_cast<long>(ladders.size());
  {
    ProgressLine progress = ProgressLine::OnStderr(
        "ladders and traces", n_ladders + static_cast<long>(traces.size()), options.progress);
    ParallelFor(
        n_ladders + static_cast<long>(traces.size()), options.threads,
        [&](long i) {
          if (i >= n_ladders) {
            const Job& t = traces[i - n_ladders];
            StudyResults& s = results_[t.study];
            s.traces[t.entry] = RecordTrace(*s.study, s.study->traces[t.entry]);
            return;
          }
          const ConvergenceSpec& c =
              results_[ladders[i].study].study->convergence[ladders[i].entry];
          ConvergenceOptions co;
          co.dts = c.dts;
          co.reference_solver = c.reference_solver;
          co.threads = 1;  // the ladders themselves run in parallel
          results_[ladders[i].study].convergence[ladders[i].entry] =
              RunConvergence(c.config, c.options, co);
        },
        progress.Callback(), options.stop);
  }
  RunMaps(options);
  RunDepartureSweeps(results_, options);
  for (StudyResults& s : results_)
    for (const SpectrumSpec& sp : s.study->spectra) s.spectra.push_back(Analyse(sp, s));
  // Last and one at a time: the sweeps time their runs (studies/work_precision.h).
  for (StudyResults& s : results_)
    for (const WorkPrecisionSpec& w : s.study->work_precision)
      s.work_precision.push_back(RunWorkPrecision(w.Options()));
}

// Each map's simulations are independent jobs (studies/map.h). Only reproduce runs the figures,
// and it is not distributed: no exchange is installed, so these are threads only.
void StudySet::RunMaps(const RunnerOptions& options) {
  for (StudyResults& s : results_) {
    s.maps.resize(s.study->maps.size());
    for (std::size_t i = 0; i < s.study->maps.size(); ++i) {
      const MapSpec& spec = s.study->maps[i];
      if (!spec.report) {
        s.maps[i].reason =
            "not in the report (report = false): run it with obsverify map " + s.study->path;
        continue;
      }
      MapOptions o = spec.options;
      o.threads = options.threads;
      const MapPlan plan = PlanMap(o);
      ProgressLine progress = ProgressLine::OnStderr(
          "map " + spec.id, static_cast<long>(plan.jobs.size()), options.progress);
      s.maps[i] = RunMap(o, plan, progress.Callback());
    }
  }
}

bool StderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

std::optional<double> RigRunOutcome::Metric(std::string_view name, std::string* why) const {
  if (const double* m = FindMetric(mean, name)) return *m;
  if (name.ends_with(".stddev"))
    if (const double* s = FindMetric(stddev, name.substr(0, name.size() - 7))) return *s;
  if (why) *why = "unknown metric '" + std::string(name) + "' of a synthesised rig run";
  return std::nullopt;
}

std::optional<double> RunOutcome::Metric(std::string_view name, std::string* why,
                                         int member) const {
  if (member >= 0 && !members.empty()) {
    if (member >= static_cast<int>(member_results.size())) {
      if (why) *why = "no round-off member " + std::to_string(member);
      return std::nullopt;
    }
    const SimulationResult& m = member_results[member];
    if (!m.ok()) {
      if (why) *why = "round-off member " + members[member].Label() + " did not complete";
      return std::nullopt;
    }
    if (const double* v = FindMetric(m.metrics, name)) return *v;
    if (why) *why = "metric '" + std::string(name) + "' has no value per round-off member";
    return std::nullopt;
  }
  if (result.status != SimulationStatus::kOk) {
    if (why)
      *why = "the run did not complete: " + std::string(StatusName(result.status)) + " (" +
             result.message + ")";
    return std::nullopt;
  }
  if (const double* m = FindMetric(result.metrics, name)) return *m;
  if (name == "saturated_samples") return static_cast<double>(saturated_samples);
  if (name == "steps") return static_cast<double>(result.stats.steps);
  // The sup and variation metrics (docs/model.md §2); eo_sup is undefined for the I&I.
  if (name == "eo_sup" || name == "e2_sup" || name == "u_tv") {
    const double v = name == "eo_sup"   ? result.path.eo_sup
                     : name == "e2_sup" ? result.path.e2_sup
                                        : result.path.u_tv;
    if (std::isnan(v)) {
      if (why) *why = "metric '" + std::string(name) + "' is not defined for this run";
      return std::nullopt;
    }
    return v;
  }
  const auto dot = name.find('.');
  if (dot != std::string_view::npos && ensemble) {
    const std::string_view base = name.substr(0, dot), stat = name.substr(dot + 1);
    if (const Spread* s = FindMetric(*ensemble, base))
      if (auto v = StatOf(*s, stat)) return v;
  }
  if (why) *why = "unknown metric '" + std::string(name) + "'";
  return std::nullopt;
}

WorkCount StudyRunsWork(const Study& s) {
  WorkCount w;
  for (const StudyRun& run : s.runs) {
    double n = 1 + static_cast<double>(run.kick_sweep.size());
    if (run.roundoff.Enabled(run.config, run.options)) {
      const RoundoffOptions ro = run.roundoff.Options();
      n += RoundoffMemberCount(run.config, run.options, ro);
    }
    w.Add(n, run.options);  // a member's options differ from the run's in the arithmetic only
  }
  for (const DepartureSweepSpec& d : s.departure_sweeps)
    if (const StudyRun* run = s.FindRun(d.run))
      w.Add(static_cast<double>(d.points) * static_cast<double>(d.shapes.All().size()),
            run->options);
  w.Add(ModelEntriesWork(s));  // the entries on other models (none in a pendulum study)
  return w;
}

namespace {

// Before anything is planned: each study's runs, each of its maps that will run, then the sum.
void CheckStudyWork(std::span<const Study> studies, const RunnerOptions& options) {
  std::string why;
  if (!options.limits.IsValid(&why)) throw WorkLimitError(why);
  WorkCount total;
  for (const Study& s : studies) {
    const WorkCount runs = StudyRunsWork(s);
    if (!WithinLimits(runs, options.limits, &why))
      throw WorkLimitError(s.path + ": the study's runs need " + why);
    total.Add(runs);
    for (const MapSpec& m : s.maps) {
      if (!options.figures || !m.report) continue;
      MapOptions o = m.options;
      o.limits = options.limits;
      const WorkCount w = MapWork(o);
      if (!WithinLimits(w, options.limits, &why))
        throw WorkLimitError(s.path + ":" + std::to_string(m.line) + ": map '" + m.id + "' needs " +
                             why);
      total.Add(w);
    }
  }
  if (!WithinLimits(total, options.limits, &why))
    throw WorkLimitError("the " + std::to_string(studies.size()) + " studies together need " + why);
}

// What a job costs, roughly, for ordering only: its grid steps, more for a solver that
// integrates the plant between the samples (its own steps are not known before it runs).
double JobCost(const SimulationOptions& o) {
  const double steps = std::max(GridStepsOf(o), o.T / 1e-3);
  return o.solver == "euler" ? steps : 8 * steps;
}

// Longest first, so that no long unit starts last and leaves the other threads idle. Which
// thread runs a unit never changes its result (each writes its own slot).
template <class Unit>
void SortLongestFirst(const std::vector<Job>& jobs, std::vector<Unit>* units) {
  std::vector<double> cost(units->size());
  for (std::size_t u = 0; u < units->size(); ++u)
    for (long j : (*units)[u].jobs) cost[u] += JobCost(jobs[j].options);
  std::vector<std::size_t> order(units->size());
  for (std::size_t u = 0; u < order.size(); ++u) order[u] = u;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  std::vector<Unit> sorted;
  sorted.reserve(units->size());
  for (std::size_t u : order) sorted.push_back(std::move((*units)[u]));
  *units = std::move(sorted);
}

// Mean and sample standard deviation of a synthesised run's metrics over its seeds.
void AverageSeeds(RigRunOutcome* g) {
  const double seeds = static_cast<double>(g->per_seed.size());
  for (const Metrics& m : g->per_seed) {
    g->mean.ise += m.ise / seeds;
    g->mean.itae += m.itae / seeds;
    g->mean.isc += m.isc / seeds;
  }
  for (const Metrics& m : g->per_seed) {
    g->stddev.ise += (m.ise - g->mean.ise) * (m.ise - g->mean.ise);
    g->stddev.itae += (m.itae - g->mean.itae) * (m.itae - g->mean.itae);
    g->stddev.isc += (m.isc - g->mean.isc) * (m.isc - g->mean.isc);
  }
  const double d = seeds > 1 ? seeds - 1 : 1;
  g->stddev = {std::sqrt(g->stddev.ise / d), std::sqrt(g->stddev.itae / d),
               std::sqrt(g->stddev.isc / d)};
}

// same_as[i] = the first job with job i's exact run (RunKey) and role, or -1. The runs as
// specified and their kicks are matched one by one (a run as specified only with another, as
// only it carries a saturation count); an ensemble's members only as a whole, with an earlier
// ensemble whose members are the same runs in the same order, so that the member batches of
// the first serve both.
void FindRepeatedJobs(const std::vector<Job>& jobs, std::vector<long>* same_as) {
  std::unordered_map<std::string, long> first_run, first_ensemble;
  for (std::size_t i = 0; i < jobs.size();) {
    if (!jobs[i].in_batch) {
      std::string key = RunKey(jobs[i].config, jobs[i].options);
      key += jobs[i].kind == JobKind::kRun ? 'w' : 'k';
      const auto [it, fresh] = first_run.try_emplace(std::move(key), static_cast<long>(i));
      if (!fresh) (*same_as)[i] = it->second;
      ++i;
      continue;
    }
    std::size_t end = i;
    std::string key;
    for (; end < jobs.size() && jobs[end].in_batch && jobs[end].member0 == jobs[i].member0; ++end)
      key += RunKey(jobs[end].config, jobs[end].options);
    const auto [it, fresh] = first_ensemble.try_emplace(std::move(key), static_cast<long>(i));
    if (!fresh)
      for (std::size_t k = i; k < end; ++k) (*same_as)[k] = it->second + static_cast<long>(k - i);
    i = end;
  }
}

}  // namespace

namespace {

// Every job of the studies, laid out run by run: the run as specified, then its kick sweep,
// then its round-off members; `pending` gets each run's members, `batches` each ensemble's
// member batches (stable once all are planned: units point into them).
struct RunPlan {
  std::vector<Job> jobs;
  std::vector<std::vector<RunOutcome>> pending;
  std::vector<std::vector<MemberBatch>> batches;
};

void PlanRun(std::size_t s, std::size_t r, const StudyRun& run, RunPlan* plan) {
  std::vector<Job>& jobs = plan->jobs;
  jobs.push_back({s, r, JobKind::kRun, 0, run.config, run.options});
  for (std::size_t k = 0; k < run.kick_sweep.size(); ++k) {
    RoundoffMember kick{Arithmetic::kPlain, run.kick_sweep_target, run.kick_sweep[k]};
    jobs.push_back(
        {s, r, JobKind::kKick, static_cast<int>(k), kick.Apply(run.config), run.options});
  }
  if (!run.roundoff.Enabled(run.config, run.options)) return;
  const RoundoffOptions ro = run.roundoff.Options();
  RunOutcome& o = plan->pending[s][r];
  o.members = RoundoffMembers(run.config, run.options, ro, &o.skipped);
  const long member0 = static_cast<long>(jobs.size());
  for (int m = 0; m < static_cast<int>(o.members.size()); ++m)
    jobs.push_back({s, r, JobKind::kMember, m, o.members[m].Apply(run.config),
                    o.members[m].Apply(run.options)});
  if (o.members.empty()) return;
  plan->batches.push_back(BatchMembers(run.config, run.options, o.members));
  for (int m = 0; m < static_cast<int>(o.members.size()); ++m) {
    jobs[member0 + m].member0 = member0;
    jobs[member0 + m].in_batch = true;
  }
}

RunPlan PlanJobs(std::span<const Study> studies) {
  RunPlan plan;
  plan.pending.resize(studies.size());
  for (std::size_t s = 0; s < studies.size(); ++s) plan.pending[s].resize(studies[s].runs.size());
  for (std::size_t s = 0; s < studies.size(); ++s)
    for (std::size_t r = 0; r < studies[s].runs.size(); ++r)
      PlanRun(s, r, studies[s].runs[r], &plan);
  return plan;
}

// The units of work (what a thread or an MPI rank runs, studies/distributed_for.h; its results
// are scattered back into the jobs' slots): the runs as specified and their kicks, batched like
// a map's runs (BatchJobs: lanes for the runs that the kernel reproduces and that share a
// scheme, a reference and their options), then the batches of each ensemble's members.
struct Unit {
  std::vector<long> jobs;
  const MemberBatch* members = nullptr;  // a batch of round-off members, or else
  const MemberBatch* runs = nullptr;     // a batch of the runs' jobs (indices into run_jobs)
};

struct UnitPlan {
  std::vector<long> run_index;  // the jobs that are not round-off members
  std::vector<SimulationJob> run_jobs;
  std::vector<bool> watched;  // the run as specified (not a kick): its saturation count is taken
  std::vector<MemberBatch> run_batches;
  std::vector<Unit> units;
};

// A job with same_as >= 0 repeats an earlier one and gets no unit.
void PlanUnits(const RunPlan& plan, const std::vector<long>& same_as, UnitPlan* u) {
  const std::vector<Job>& jobs = plan.jobs;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (jobs[i].in_batch || same_as[i] >= 0) continue;
    u->run_index.push_back(static_cast<long>(i));
    u->run_jobs.push_back({jobs[i].config, jobs[i].options});
    u->watched.push_back(jobs[i].kind == JobKind::kRun);
  }
  u->run_batches = BatchJobs(u->run_jobs);
  for (const MemberBatch& b : u->run_batches) {
    Unit unit;
    for (int k : b.members) unit.jobs.push_back(u->run_index[k]);
    unit.runs = &b;
    u->units.push_back(std::move(unit));
  }
  for (std::size_t i = 0, e = 0; i < jobs.size(); ++i) {
    if (!jobs[i].in_batch || jobs[i].index != 0) continue;
    for (const MemberBatch& b : plan.batches[e]) {
      if (same_as[jobs[i].member0] >= 0) break;  // the whole ensemble is a repeat
      Unit unit;
      for (int m : b.members) unit.jobs.push_back(jobs[i].member0 + m);
      unit.members = &b;
      u->units.push_back(std::move(unit));
    }
    ++e;
  }
  SortLongestFirst(jobs, &u->units);
}

std::vector<JobResult> RunUnit(std::span<const Study> studies, const RunPlan& plan,
                               const UnitPlan& u, const Unit& unit) {
  std::vector<JobResult> r(unit.jobs.size());
  if (unit.runs != nullptr) {
    const std::vector<WatchedRun> w = SimulateWatchedBatch(u.run_jobs, u.watched, *unit.runs);
    for (std::size_t k = 0; k < w.size(); ++k)
      r[k] = {w[k].result, w[k].saturated_samples, w[k].on_invariant};
    return r;
  }
  const Job& first = plan.jobs[unit.jobs.front()];
  const RunOutcome& o = plan.pending[first.study][first.run];
  const StudyRun& run = studies[first.study].runs[first.run];
  std::vector<SimulationResult> sims =
      RunMemberBatch(run.config, run.options, o.members, *unit.members);
  for (std::size_t k = 0; k < sims.size(); ++k) {
    r[k].result = std::move(sims[k]);
    r[k].on_invariant = r[k].result.ok() && r[k].result.path.on_invariant;
  }
  return r;
}

// Runs every unit over the threads or ranks and returns one result per job, repeats copied
// from the job they repeat; *simulated counts the jobs that ran.
std::vector<JobResult> ExecuteJobs(std::span<const Study> studies, const RunPlan& plan,
                                   const RunnerOptions& options, long* simulated) {
  // A job equal to an earlier one in every byte of its run (RunKey) takes that job's result
  // (same_as) instead of running again; an ensemble equal member by member to an earlier one
  // takes all its members' results.
  std::vector<long> same_as(plan.jobs.size(), -1);
  if (options.memo) FindRepeatedJobs(plan.jobs, &same_as);
  UnitPlan u;
  PlanUnits(plan, same_as, &u);
  std::vector<std::vector<JobResult>> unit_out;
  {
    ProgressLine progress =
        ProgressLine::OnStderr("simulations", static_cast<long>(u.units.size()), options.progress);
    DistributedFor(
        static_cast<long>(u.units.size()), options.threads, unit_out,
        [&](long i) { return RunUnit(studies, plan, u, u.units[i]); }, progress.Callback(),
        options.stop);
  }
  std::vector<JobResult> out(plan.jobs.size());
  *simulated = 0;
  for (std::size_t i = 0; i < u.units.size(); ++i) {
    for (std::size_t k = 0; k < u.units[i].jobs.size(); ++k)
      out[u.units[i].jobs[k]] = std::move(unit_out[i][k]);
    *simulated += static_cast<long>(u.units[i].jobs.size());
  }
  for (std::size_t i = 0; i < plan.jobs.size(); ++i)
    if (same_as[i] >= 0) out[i] = out[same_as[i]];  // same_as[i] < i, itself never a repeat
  return out;
}

// The jobs' results into each run's outcome: the run, its kick sweep, its members and their
// ensemble summary. Jobs are laid out run by run, the run itself first.
void CollectRuns(const std::vector<Job>& jobs, std::vector<JobResult>& out,
                 std::vector<StudyResults>* results) {
  for (std::size_t i = 0; i < jobs.size();) {
    const Job& j = jobs[i];
    RunOutcome& o = (*results)[j.study].runs[j.run];
    o.result = out[i].result;
    o.saturated_samples = out[i].saturated;
    o.on_invariant = out[i].on_invariant;
    std::size_t k = i + 1;
    for (; k < jobs.size() && jobs[k].kind == JobKind::kKick; ++k)
      o.kick_sweep.push_back(out[k].result);
    for (; k < jobs.size() && jobs[k].kind == JobKind::kMember; ++k) {
      o.member_results.push_back(out[k].result);
      o.member_on_invariant.push_back(out[k].on_invariant);
    }
    if (!o.members.empty())
      o.ensemble = SummariseEnsemble(o.result, o.member_results, o.member_on_invariant);
    i = k;
  }
}

// Synthesised hardware runs: one job per (run, seed), then each run's mean and standard
// deviation over its seeds.
void RunRigRuns(std::span<const Study> studies, const RunnerOptions& options,
                std::vector<StudyResults>* results) {
  struct RigJob {
    std::size_t study, run, seed;
  };
  std::vector<RigJob> rig_jobs;
  for (std::size_t s = 0; s < studies.size(); ++s) {
    (*results)[s].rig_runs.resize(studies[s].rig_runs.size());
    for (std::size_t r = 0; r < studies[s].rig_runs.size(); ++r) {
      (*results)[s].rig_runs[r].per_seed.resize(studies[s].rig_runs[r].seeds.size());
      for (std::size_t k = 0; k < studies[s].rig_runs[r].seeds.size(); ++k)
        rig_jobs.push_back({s, r, k});
    }
  }
  std::vector<Metrics> rig_metrics;
  DistributedFor(
      static_cast<long>(rig_jobs.size()), options.threads, rig_metrics,
      [&](long i) {
        const RigJob& j = rig_jobs[i];
        const RigRunSpec& spec = studies[j.study].rig_runs[j.run];
        RigSynthOptions o;
        o.experiment = RigExperiment::kTracking;
        o.scheme = spec.scheme;
        o.gains = spec.gains;
        o.L = spec.L;
        o.seed = spec.seeds[j.seed];
        return SynthesiseTrackingRun(o).metrics;
      },
      {}, options.stop);
  for (std::size_t i = 0; i < rig_jobs.size(); ++i) {
    const RigJob& j = rig_jobs[i];
    (*results)[j.study].rig_runs[j.run].per_seed[j.seed] = rig_metrics[i];
  }
  for (StudyResults& s : *results)
    for (RigRunOutcome& g : s.rig_runs) AverageSeeds(&g);
}

}  // namespace

StudySet StudySet::Run(std::span<const Study> studies, const RunnerOptions& options) {
  CheckStudyWork(studies, options);  // before anything is planned or run
  RunPlan plan = PlanJobs(studies);
  long simulated = 0;
  std::vector<JobResult> out = ExecuteJobs(studies, plan, options, &simulated);

  StudySet set;
  set.simulations_ = simulated;
  set.results_.resize(studies.size());
  for (std::size_t s = 0; s < studies.size(); ++s) {
    set.results_[s].study = &studies[s];
    set.results_[s].runs = std::move(plan.pending[s]);
    set.results_[s].derived.resize(studies[s].derived.size());
  }
  set.IndexRows();
  CollectRuns(plan.jobs, out, &set.results_);
  RunRigRuns(studies, options, &set.results_);
  set.simulations_ += RunModelEntries(set.results_, options);
  if (options.figures) {
    set.RunFigures(options);
  } else if (options.departures) {
    RunDepartureSweeps(set.results_, options);
  }
  set.EvaluateAllDerived();
  return set;
}

// One request for every row, in file order: a row meets the rows before it evaluated.
void StudySet::EvaluateAllDerived() {
  DerivedRequest request;
  for (StudyResults& s : results_) {
    for (std::size_t d = 0; d < s.derived.size(); ++d) {
      std::string why;
      s.derived[d].value = EvaluateDerived(s, d, &why, &request, nullptr);
      if (!s.derived[d].value) s.derived[d].error = why;
    }
  }
  derived_done_ = true;
}

const StudyResults* StudySet::Find(std::string_view study_id) const {
  for (const StudyResults& s : results_)
    if (s.study->id == study_id) return &s;
  return nullptr;
}

void StudySet::IndexRows() {
  derived_index_.assign(results_.size(), {});
  run_index_.assign(results_.size(), {});
  for (std::size_t s = 0; s < results_.size(); ++s) {
    const Study& st = *results_[s].study;
    for (std::size_t d = 0; d < st.derived.size(); ++d)
      derived_index_[s].emplace(st.derived[d].id, d);
    for (std::size_t r = 0; r < st.runs.size(); ++r) run_index_[s].emplace(st.runs[r].id, r);
  }
}

std::optional<std::size_t> StudySet::DerivedIndex(const StudyResults& s,
                                                  std::string_view id) const {
  const auto& index = derived_index_[static_cast<std::size_t>(&s - results_.data())];
  const auto it = index.find(id);
  if (it == index.end()) return std::nullopt;
  return it->second;
}

std::optional<double> StudySet::EvaluateDerived(const StudyResults& s, std::size_t i,
                                                std::string* why, DerivedRequest* request,
                                                MemberInfo* touched) const {
  const DerivedRequest::Key key{&s, i};
  const auto [it, fresh] = request->rows.try_emplace(key);
  DerivedRequest::Entry& e = it->second;  // std::map: stays valid while rows are added
  if (!fresh && e.busy) {
    std::string names;
    for (auto k = std::find(request->chain.begin(), request->chain.end(), key);
         k != request->chain.end(); ++k)
      names += "'" + RowName(*k->first, k->second) + "' -> ";
    if (why)
      *why = "derived rows refer to each other in a cycle: " + names + "'" + RowName(s, i) + "'";
    return std::nullopt;
  }
  if (!fresh) {
    Touch(touched, e.touched);
    if (!e.value && why) *why = e.why;
    return e.value;
  }
  if (request->chain.size() >= static_cast<std::size_t>(kMaxDerivedDepth)) {
    request->rows.erase(it);
    if (why)
      *why = "a chain of derived rows waits on more than " + std::to_string(kMaxDerivedDepth) +
             " rows at once (kMaxDerivedDepth), at '" + RowName(s, i) +
             "': refer to rows written before, or break the chain";
    return std::nullopt;
  }
  e.busy = true;
  request->chain.push_back(key);
  ++*evaluations_;
  MemberInfo mine;
  const ReferenceResolver resolve = [&](const ExpressionReference& ref,
                                        std::string* w) -> std::optional<double> {
    if (ref.kind == ExpressionReference::Kind::kPublished) return Published(ref.name, w);
    if (const auto parts = ParseStudyReference(ref.name))
      if (const StudyResults* t = Find(parts->study))
        if (const auto d = DerivedIndex(*t, parts->row))
          return EvaluateDerived(*t, *d, w, request, &mine);
    return Measured(ref.name, w, request->member, request->track ? &mine : nullptr);
  };
  std::string w;
  e.value = EvaluateMeasure(s.study->derived[i].measure, resolve, &w);
  request->chain.pop_back();
  e.busy = false;
  e.why = w;
  e.touched = mine;
  Touch(touched, mine);
  if (!e.value && why) *why = w;
  return e.value;
}

std::optional<double> StudySet::EvaluateRequest(const StudyResults& s, std::size_t i,
                                                std::string* why, int member,
                                                MemberInfo* info) const {
  DerivedRequest request;
  request.member = member;
  request.track = info != nullptr;
  return EvaluateDerived(s, i, why, &request, info);
}

std::optional<double> StudySet::Measured(std::string_view ref, std::string* why, int member,
                                         MemberInfo* info) const {
  const std::optional<StudyReference> parts = ParseStudyReference(ref);
  if (!parts) {
    if (why) *why = "reference '" + std::string(ref) + "' is not 'study/run.metric'";
    return std::nullopt;
  }
  const std::string_view study_id = parts->study, rest = parts->row, run_id = parts->run;
  const StudyResults* s = Find(study_id);
  if (s == nullptr) {
    if (why) *why = "no study '" + std::string(study_id) + "' (in '" + std::string(ref) + "')";
    return std::nullopt;
  }
  if (const auto d = DerivedIndex(*s, rest)) {
    // After Run every row has its value in the exact runs; other requests evaluate afresh.
    if (member < 0 && info == nullptr && derived_done_) {
      if (!s->derived[*d].value && why) *why = s->derived[*d].error;
      return s->derived[*d].value;
    }
    return EvaluateRequest(*s, *d, why, member, info);
  }
  const auto& runs = run_index_[static_cast<std::size_t>(s - results_.data())];
  if (const auto found = runs.find(run_id); found != runs.end()) {
    const std::size_t r = found->second;
    if (parts->metric.empty()) {
      if (why) *why = "reference '" + std::string(ref) + "' names a run but no metric";
      return std::nullopt;
    }
    std::string w;
    const RunOutcome& run = s->runs[r];
    if (info != nullptr && !run.members.empty()) {
      info->ensemble = true;
      if (member >= 0 && member < static_cast<int>(run.member_on_invariant.size()))
        info->on_invariant |= run.member_on_invariant[member] != 0;
      if (member >= 0 && member < static_cast<int>(run.members.size()) &&
          run.members[member].kick.active())
        info->kick_t = run.members[member].kick.t;
    }
    const auto v = run.Metric(parts->metric, &w, member);
    if (!v && why) *why = std::string(ref) + ": " + w;
    return v;
  }
  bool found = false;
  const auto model_value = MeasuredModel(*s, *parts, ref, why, member, info, &found);
  if (found) return model_value;
  for (std::size_t r = 0; r < s->study->rig_runs.size(); ++r) {
    if (s->study->rig_runs[r].id != run_id || parts->metric.empty()) continue;
    std::string w;
    const auto v = s->rig_runs[r].Metric(parts->metric, &w);
    if (!v && why) *why = std::string(ref) + ": " + w;
    return v;
  }
  if (why) *why = "study '" + std::string(study_id) + "' has no row '" + std::string(run_id) + "'";
  return std::nullopt;
}

std::optional<double> StudySet::MeasuredModel(const StudyResults& s, const StudyReference& parts,
                                              std::string_view ref, std::string* why, int member,
                                              MemberInfo* info, bool* found) const {
  const Study& st = *s.study;
  std::string w;
  std::optional<double> v;
  *found = true;
  if (const ModelRunSpec* run = st.FindModelRun(parts.run)) {
    const ModelRunOutcome& o = s.model_runs[static_cast<std::size_t>(run - st.model_runs.data())];
    if (info != nullptr && !o.members.empty()) {
      info->ensemble = true;
      if (member >= 0 && member < static_cast<int>(o.member_results.size()))
        info->on_invariant |= o.member_results[member].ok() && run->config->model().invariant &&
                              o.member_results[member].on_invariant;
    }
    v = o.Metric(run->config->model(), parts.metric, &w, o.members.empty() ? -1 : member);
  } else if (const ModelLadderSpec* l = st.FindModelLadder(parts.run)) {
    v = s.model_ladders[static_cast<std::size_t>(l - st.model_ladders.data())].Metric(
        *l, parts.metric, &w);
  } else if (const ModelMapSpec* m = st.FindModelMap(parts.run)) {
    v = ModelMapStat(s.model_maps[static_cast<std::size_t>(m - st.model_maps.data())], parts.metric,
                     &w);
  } else {
    *found = false;
    return std::nullopt;
  }
  if (!v && why) *why = std::string(ref) + ": " + w;
  return v;
}

std::optional<double> StudySet::Published(std::string_view ref, std::string* why) const {
  const std::optional<StudyReference> parts = ParseStudyReference(ref);
  const StudyResults* s = parts ? Find(parts->study) : nullptr;
  if (s == nullptr) {
    if (why) *why = "no published value '" + std::string(ref) + "'";
    return std::nullopt;
  }
  if (const auto d = DerivedIndex(*s, parts->row); d && s->study->derived[*d].published)
    return s->study->derived[*d].published->value;
  const auto& runs = run_index_[static_cast<std::size_t>(s - results_.data())];
  if (const auto r = runs.find(parts->run); r != runs.end() && !parts->metric.empty()) {
    const StudyRun& run = s->study->runs[r->second];
    const auto it = run.published.find(std::string(parts->metric));
    if (it != run.published.end()) return it->second.value;
  }
  if (const ModelRunSpec* run = s->study->FindModelRun(parts->run)) {
    const auto it = run->published.find(std::string(parts->metric));
    if (it != run->published.end()) return it->second.value;
  }
  if (why) *why = "no published value '" + std::string(ref) + "'";
  return std::nullopt;
}

ReferenceResolver StudySet::Resolver(int member, MemberInfo* info) const {
  return [this, member, info](const ExpressionReference& ref,
                              std::string* why) -> std::optional<double> {
    return ref.kind == ExpressionReference::Kind::kPublished
               ? Published(ref.name, why)
               : Measured(ref.name, why, member, info);
  };
}

int StudySet::MaxMembers() const {
  std::size_t n = 0;
  for (const StudyResults& s : results_)
    for (const RunOutcome& r : s.runs) n = std::max(n, r.members.size());
  for (const StudyResults& s : results_)
    for (const ModelRunOutcome& r : s.model_runs) n = std::max(n, r.members.size());
  return static_cast<int>(n);
}

}  // namespace obsverify
