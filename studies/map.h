// Parameter maps: one figure of the loop over a grid of two run parameters (docs/study_format.md,
// "Maps"). Each point is the exact run and, when asked, its round-off ensemble
// (studies/roundoff.h); the map gives per point a metric, the ratio of the metric over the same
// point with other keys (another scheme, the h -> 0 limit, ...), or the round-off class of either.
// Ratios over an ensemble are formed member by member, as verify forms them.
//
// Every simulation of a map is one independent job (PlanMap), run through DistributedFor (the
// threads, and under mpirun the ranks: docs/mpi.md), each writing its own slot; the results
// therefore do not depend on the thread or rank count, and each point is bit for bit the run
// `obsverify simulate` gives for that configuration.
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "models/enum_names.h"
#include "models/loop_config.h"
#include "solvers/simulation_options.h"
#include "solvers/simulation_result.h"
#include "studies/member_batches.h"
#include "studies/roundoff.h"
#include "studies/work_limits.h"

namespace obsverify {

// The run parameters a map can sweep: dt, kp, kv, L, nu, T, from, sup_from, xh2_0, eo_0, k1,
// rtol, atol.
std::span<const std::string_view> MapParameters();
// Sets parameter `key` to `value`; false for an unknown key.
bool SetMapParameter(std::string_view key, double value, LoopConfig* c, SimulationOptions* o);

// The metrics a map can show: ise, itae, isc, eo_sup, e2_sup, u_tv, steps.
std::span<const std::string_view> MapMetrics();
// Metric `name` of a completed run; nullopt with the reason when it has none.
std::optional<double> MapMetricOf(const SimulationResult& r, std::string_view name,
                                  std::string* why);

struct MapAxis {
  std::string key;             // a MapParameters() name
  std::vector<double> values;  // in the order given (the map's columns or rows)
};

// Values lo..hi, n of them, evenly spaced (linear) or evenly spaced in log (lo, hi > 0); the
// end points are exactly lo and hi.
std::vector<double> Linspace(double lo, double hi, int n);
std::vector<double> Logspace(double lo, double hi, int n);

enum class MapPoints { kExact, kEnsemble, kBoth };
enum class MapValue { kMetric, kRatio, kClass };
inline constexpr EnumNames<MapPoints, 3> kMapPointsNames{{
    {MapPoints::kExact, "exact"},
    {MapPoints::kEnsemble, "ensemble"},
    {MapPoints::kBoth, "both"},
}};
inline constexpr EnumNames<MapValue, 3> kMapValueNames{{
    {MapValue::kMetric, "metric"},
    {MapValue::kRatio, "ratio"},
    {MapValue::kClass, "class"},
}};
static_assert(NamesAreUnique(kMapPointsNames) && NamesAreUnique(kMapValueNames));
std::optional<MapPoints> ParseMapPoints(std::string_view s);
std::optional<MapValue> ParseMapValue(std::string_view s);
std::string_view MapPointsName(MapPoints p);
std::string_view MapValueName(MapValue v);

// One side of a map: the run at every point (with x and y set), and whether it has a round-off
// ensemble when the map's points include ensembles.
struct MapSide {
  LoopConfig config;
  SimulationOptions options;
  bool ensemble = false;
};

// The round-off options of a map's ensembles: the defaults without the departure design.
inline RoundoffOptions NoDepartures() {
  RoundoffOptions o;
  o.departure_points = 0;
  return o;
}

struct MapOptions {
  MapAxis x, y;
  MapSide run;
  // The ratio's denominator (value ratio, or class of a ratio). An axis whose key the
  // denominator sets itself (over_fixes_x/y) is not applied to it: its run is then shared by a
  // whole row or column (the h -> 0 limit of every h, for instance) and computed once.
  std::optional<MapSide> over;
  bool over_fixes_x = false, over_fixes_y = false;
  std::string metric = "ise";
  MapValue value = MapValue::kMetric;
  MapPoints points = MapPoints::kExact;
  // The members of every ensemble: the t = 0 design (departures are studied per run).
  RoundoffOptions roundoff = NoDepartures();
  int threads = 0;         // ParallelFor's: 0 = hardware concurrency
  WorkLimits limits = {};  // the most simulations and steps the map may take

  bool Ensembles() const { return points != MapPoints::kExact; }
  // Every point's configuration is checked as the simulator would check it; the message names
  // the point ("point kp = 400, kv = 100: SimulationOptions::dt = 0: must be > 0").
  bool IsValid(std::string* error) const;
  // Whether MapWork(*this) is within `limits`; `error` otherwise: "the map needs 1.2e+08
  // simulations, more than the limit of 2000000 (--max-runs raises it)". PlanMap and RunMap
  // refuse a map beyond its limits before a job is built.
  bool WithinLimits(std::string* error) const;
};

// The simulations of PlanMap(o) and their steps, counted from the options alone (the steps only
// when the count is within o.limits.runs: they are summed point by point).
WorkCount MapWork(const MapOptions& o);

// The configuration of one point of one side (side 0: the run, 1: the denominator).
MapSide MapPointSide(const MapOptions& o, int side, std::size_t ix, std::size_t iy);

struct MapPoint {
  double x = 0, y = 0;
  bool ok = false;  // false: failed, `reason` says why, and no value is given
  std::string reason = "not run";
  std::optional<double> exact;  // the exact run's metric or ratio
  // Over the ensemble (points ensemble or both): the generic value (the majority mode's
  // median), the classification, and its analysis; `ensemble_reason` when it has none.
  std::optional<double> generic;
  RoundoffClass cls = RoundoffClass::kNone;
  std::optional<FigureAnalysis> analysis;
  std::string ensemble_reason;
};

struct MapResult {
  bool ran = false;
  std::string reason = "not run";
  std::vector<double> xs, ys;
  std::vector<MapPoint> points;  // row-major: index iy * xs.size() + ix
  long simulations = 0;
  int failed = 0;  // points with ok = false
  const MapPoint& At(std::size_t ix, std::size_t iy) const { return points[iy * xs.size() + ix]; }
};

// The simulations of a map: for each side and each distinct point of it, its exact run and then
// its members. Independent jobs; a distributed runner may run them anywhere.
using MapJob = SimulationJob;  // studies/member_batches.h
struct MapPlan {
  struct Cell {
    std::size_t first = 0;                // job of the exact run; the members follow it
    std::vector<RoundoffMember> members;  // empty without an ensemble
  };
  std::vector<MapJob> jobs;
  std::vector<Cell> cells[2];  // side 0: xs.size() * ys.size(); side 1: the distinct points
};
// o must be valid; a map beyond its limits gets an empty plan (RunMap then says why).
MapPlan PlanMap(const MapOptions& o);

// The map from the jobs' results (parallel to plan.jobs).
MapResult AssembleMap(const MapOptions& o, const MapPlan& plan,
                      std::span<const SimulationResult> results);

// Runs every job of `plan` through DistributedFor (on_done as ParallelFor's, for progress; a
// distributed run shows none, docs/mpi.md) and assembles. An invalid o gives a result that did not
// run, with the reason.
MapResult RunMap(const MapOptions& o, const MapPlan& plan,
                 const std::function<void(long)>& on_done = {});
MapResult RunMap(const MapOptions& o);

}  // namespace obsverify
