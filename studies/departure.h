// The departure time as an axis of the round-off analysis (docs/model.md §4, "When round-off
// strikes").
//
// A loop that starts on its exact invariant (the STA started exactly: xh = x, eo = 0) stays
// there until round-off moves it off; from then on its figures follow the perturbed run. The
// moment t_d it leaves decides which figures it ends with, so a published figure of such a run
// is explained by the departure times that reproduce it. Here a departure is a kick of one
// state component at t_d (TimedKick, models/loop_config.h); members of one run share the run up
// to their kick (solvers/realisations/departure_runs.h).
//
//   - DepartureSweep: every figure at a grid of t_d, for a set of kick shapes;
//   - ChatteringFit: the ISC accumulated per second off the invariant, the slope of ISC against
//     t_d after the transient (a property of the method and of h, not of when round-off struck);
//   - ExplainByDeparture: the inverse problem. Given published figures of runs that share the
//     nominal prefix, the t_d windows where one departure reproduces every figure to its printed
//     digits jointly, found on a coarse grid refined by repeated eight-way splitting (bisection
//     in eight) down to one grid step.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "models/loop_config.h"
#include "solvers/simulation_options.h"
#include "solvers/simulation_result.h"
#include "studies/printed_digits.h"

namespace obsverify {

// Whether c starts on the exact invariant and stays there in exact arithmetic: an STA run with
// xh(0) = x(0) (eo(0) = 0, xh2(0) = x2(0)), the exact prior and no kick during the run.
bool StartsOnInvariant(const LoopConfig& c);

// One kick shape: which state component, how large (0: one unit of round-off of its value at
// t_d), which sign. The departure time is the other coordinate.
struct KickShape {
  int state = 3;  // closed-loop state index; STA: 0 x1, 1 x2, 2 xh1 (eo), 3 xh2
  double size = 1e-15;
  double sign = 1;
  TimedKick At(double t) const;
  std::string Label() const;  // "xh2+1e-15", "eo-1ulp"
};

// "x1", "x2", "eo" (xh1), "xh1", "xh2" -> state index; nullopt otherwise.
std::optional<int> ParseKickState(std::string_view name);
std::string_view KickStateName(int state);

// The kick shapes of a search: every state x size x sign, in that order.
struct KickShapes {
  std::vector<int> states{3};
  std::vector<double> sizes{0, 1e-15};  // 0: one unit of round-off
  std::vector<double> signs{1, -1};
  std::vector<KickShape> All() const;
  bool IsValid(std::string* error) const;
};

// The figures of one run at a set of departure times.
struct DepartureSweepResult {
  KickShape shape;
  std::vector<double> t;               // the grid point each kick landed on, k h
  std::vector<SimulationResult> runs;  // parallel to t
};

// Runs base with a kick of each shape at each time in `times` (seconds, in [0, T)). Runs share
// the nominal prefix; the result for (shape, t) is Simulate(base with that kick) bit for bit.
// threads: 0 for the hardware concurrency; the results do not depend on it.
std::vector<DepartureSweepResult> DepartureSweep(const LoopConfig& base,
                                                 const SimulationOptions& options,
                                                 const std::vector<KickShape>& shapes,
                                                 const std::vector<double>& times, int threads = 0);

// n departure times uniform over [t0, t1): t0 + j (t1 - t0) / n, j = 0 .. n-1.
std::vector<double> UniformTimes(double t0, double t1, int n);

// ISC(t_d) = a - p t_d fitted by least squares over the sweep points with t_d >= from (the
// transient excluded): p is the chattering power, the ISC accumulated per second off the
// invariant; residual is the root-mean-square misfit relative to the mean ISC.
struct ChatteringFit {
  double power = std::numeric_limits<double>::quiet_NaN();  // ISC per second off eo = 0
  double intercept = std::numeric_limits<double>::quiet_NaN();
  double residual = std::numeric_limits<double>::quiet_NaN();
  int points = 0;
};
ChatteringFit FitChattering(const DepartureSweepResult& sweep, double from);

// One published figure of one run: a metric name (ise, itae, isc) and its printed value.
struct ExplainFigure {
  std::string id;      // the claim's id, for the report
  std::string metric;  // ise | itae | isc
  double printed = 0;  // the printed value
  double unit = 0;     // one unit in its last printed digit (1e-5 for "0.02985")
};

struct ExplainRun {
  std::string id;  // the study run, "table6/A_sign"
  LoopConfig config;
  SimulationOptions options;
  std::vector<ExplainFigure> figures;
};

// Options of the search (Ceres style: each says its meaning, default and when to change it).
struct ExplainOptions {
  // The kick shapes searched. Default: xh2 by one ulp and by 1e-15, both signs.
  KickShapes shapes;
  // The coarse grid of t_d, in seconds. Default 0.1 s: fine enough that a figure's crossing of
  // its printed interval shows between neighbours; raise it to cut cost on long horizons.
  double coarse_step = 0.1;
  // The t_d range, [t_begin, t_end); NaN t_end: the runs' horizon T.
  double t_begin = 0;
  double t_end = std::numeric_limits<double>::quiet_NaN();
  // The most member runs the refinement of one kick shape may add beyond the coarse grid. At
  // the limit the search stops refining; windows are then exact only to the resolution it
  // reached (ShapeExplanation::resolution). Default 1000; raise it for wide windows.
  long max_members = 1000;
  int threads = 0;  // 0: hardware concurrency; results do not depend on it
  bool IsValid(std::string* error) const;
};

// A coarse cell stays a candidate for a figure that comes within this many units of its last
// printed digit at one of its ends (docs/model.md §4).
inline constexpr double kCandidateMargin = 2;

// An interval of departure times [lo, hi] (seconds, grid points, both ends reproduce).
struct Window {
  double lo = 0, hi = 0;
};

// How well one member (a kick shape at one t_d) reproduces each figure.
struct FigureMatch {
  std::string id;
  double published = 0;
  double value = std::numeric_limits<double>::quiet_NaN();
  int printed = 0, agreeing = 0;  // significant digits printed, and agreeing
  double miss = 0;                // |value - published| in units of the last printed digit
};

struct ShapeExplanation {
  KickShape shape;
  // Where every figure agrees to every printed digit: each bound is a computed step that
  // agrees; steps inside a window are all computed and agree when `resolution` is one step h,
  // otherwise cells up to `resolution` wide inside it agree at their ends only.
  std::vector<Window> windows;
  double resolution = 0;
  // The member that comes closest (the smallest worst miss over the figures), and its matches.
  double best_t = std::numeric_limits<double>::quiet_NaN();
  std::vector<FigureMatch> best;
  double best_miss = std::numeric_limits<double>::infinity();
};

struct Explanation {
  std::vector<ShapeExplanation> shapes;
  std::vector<std::string> run_ids;
  long members = 0;       // member runs computed
  double resolution = 0;  // the coarsest window resolution of any shape (h when all are exact)
  bool Explained() const;
  // The shape with the best worst-figure miss (the first on ties); nullptr if none.
  const ShapeExplanation* Best() const;
  // "explained by one departure at t_d in [3.394, 3.397] s (xh2+1e-15)" or "no single
  // departure explains them; closest ...".
  std::string Describe() const;
};

// The inverse problem over runs that share the nominal prefix (same plant, reference, gains,
// start and h: any L, either STA variant). Every run must have the same step and horizon.
// Throws std::invalid_argument (with the reason) on runs that do not qualify.
Explanation ExplainByDeparture(const std::vector<ExplainRun>& runs, const ExplainOptions& options);

// The joint match at one member: each figure's agreement (the runs' results at the member, in
// run order). Exposed for tests and for the verifier's notes.
std::vector<FigureMatch> MatchFigures(const std::vector<ExplainRun>& runs,
                                      const std::vector<SimulationResult>& results);

}  // namespace obsverify
