// Round-off ensembles and the classification of a figure (docs/model.md §4).
//
// Some published figures depend on round-off. The sign STA started exactly on its sliding
// surface (exact prior, xh(0) = x(0)) keeps eo = 0 for ever in exact arithmetic and, because
// sign(0) = 0, in our pinned discrete loop too: the exact run sits on a non-generic invariant.
// An implementation that rounds differently leaves that set after a few steps. To tell a
// property of the method from a numerical accident, every figure is also computed over an
// ensemble of members, each an equally valid realisation of the same run:
//   - a kick of one initial value, eo(0), x2(0) or xh2(0), by delta = +-m, with m from one
//     unit of round-off (eps max(|value|, scale)) to 1e-12;
//   - an arithmetic realisation (solvers/realisations/arithmetic.h): plain, fused (FMA), or another
//     operation order of the observer's model, unkicked and kicked.
// The member list is a fixed function of the options, so results are deterministic and do not
// depend on the thread count. The figure is then classified from the members' modes.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "models/enum_names.h"
#include "models/loop_config.h"
#include "solvers/realisations/arithmetic.h"
#include "solvers/simulation_options.h"
#include "solvers/simulation_result.h"
#include "studies/departure.h"

namespace obsverify {

enum class KickTarget { kNone, kEo, kX2, kXh2 };
// kNone is left out: it is no kick_sweep_target and reads back as "none".
inline constexpr EnumNames<KickTarget, 3> kKickTargetNames{{
    {KickTarget::kEo, "eo"},
    {KickTarget::kX2, "x2"},
    {KickTarget::kXh2, "xh2"},
}};
static_assert(NamesAreUnique(kKickTargetNames));
std::optional<KickTarget> ParseKickTarget(std::string_view name);
std::string_view KickTargetName(KickTarget t);

struct RoundoffOptions {
  std::vector<Arithmetic> realisations{Arithmetic::kPlain, Arithmetic::kFused,
                                       Arithmetic::kObserverOrderB, Arithmetic::kObserverOrderC};
  std::vector<KickTarget> targets{KickTarget::kEo, KickTarget::kX2, KickTarget::kXh2};
  // Kick sizes; 0 stands for one unit of round-off, eps max(|value|, scale).
  std::vector<double> magnitudes{0, 1e-15, 1e-14, 1e-13, 1e-12};
  double scale = 1.0;  // rad, rad/s
  // The departure-time design (docs/model.md §4): plain members kicked during the run, at
  // t_d = j T / departure_points (j = 0 .. departure_points - 1) with every shape of
  // departure_shapes, for a run that starts on the exact invariant (STA, xh(0) = x(0)) only.
  // 0 points: none. kick_times, when not empty, replaces the uniform grid (seconds in [0, T)).
  // Default: 10 points (every 6 s of the paper's 60 s), xh2 kicked by +-1e-15: 20 members that
  // share the run up to their kick. Raise the points to resolve the departure windows finer.
  int departure_points = 10;
  KickShapes departure_shapes{{3}, {1e-15}, {1, -1}};
  std::vector<double> kick_times;

  // The departure times of the design for a horizon T.
  std::vector<double> DepartureTimes(double T) const;

  bool IsValid(std::string* error) const;
};

struct RoundoffMember {
  RoundoffMember() = default;
  RoundoffMember(Arithmetic a, KickTarget t, double d, TimedKick k = {})
      : arithmetic(a), target(t), delta(d), kick(k) {}
  Arithmetic arithmetic = Arithmetic::kPlain;
  KickTarget target = KickTarget::kNone;
  double delta = 0;
  TimedKick kick;  // a kick during the run (target kNone), or inactive
  std::string Label()
      const;  // "fused", "plain eo+1ulp", "order-b xh2-1e-13", "plain xh2+1e-15 @ 3 s"
  LoopConfig Apply(const LoopConfig& base) const;
  SimulationOptions Apply(const SimulationOptions& base) const;
};

// The members, in a fixed order. For each available realisation r: r unkicked (except plain,
// whose unkicked run is the exact run itself: it takes the mirror of the first kick instead),
// then every (target, magnitude) kick, the sign alternating +, -, +, ... along that list; after
// the plain members, the departure design (RoundoffOptions::departure_points), time by time and
// shape by shape, when the base run starts on the invariant.
// Realisations that the solver or this machine cannot run (ArithmeticIsValid: the non-plain ones
// are Euler's, fused needs a CPU with FMA) are left out; `skipped` receives the reasons.
std::vector<RoundoffMember> RoundoffMembers(const LoopConfig& base,
                                            const SimulationOptions& base_options,
                                            const RoundoffOptions& o,
                                            std::vector<std::string>* skipped = nullptr);

// RoundoffMembers(base, base_options, o).size(), counted without building the list (the bound on
// an ensemble's size is checked before anything is allocated: studies/work_limits.h).
double RoundoffMemberCount(const LoopConfig& base, const SimulationOptions& base_options,
                           const RoundoffOptions& o);

// One mode of a figure's ensemble: a cluster of member values.
struct Mode {
  double lo = 0, hi = 0, median = 0;
  int count = 0;
  double fraction = 0;  // count / members that completed
  bool Contains(double v, double slack) const { return lo - slack <= v && v <= hi + slack; }
};

enum class RoundoffClass { kNone, kRobust, kSingular, kMultimodal, kChaotic };
// kNone is left out: no ensemble, read back as "none".
inline constexpr EnumNames<RoundoffClass, 4> kRoundoffClassNames{{
    {RoundoffClass::kRobust, "robust"},
    {RoundoffClass::kSingular, "singular"},
    {RoundoffClass::kMultimodal, "multimodal"},
    {RoundoffClass::kChaotic, "chaotic"},
}};
static_assert(NamesAreUnique(kRoundoffClassNames));
std::string_view RoundoffClassName(RoundoffClass c);
std::string_view RoundoffClassMeaning(RoundoffClass c);

// Thresholds of the classification, documented in docs/model.md §4.
// Sorted member values split into modes where two neighbours are further apart than both
// kModeGap times the median |value| and kGapFactor times the median gap between neighbours
// (so an evenly spread, chaotic ensemble is one wide mode); a mode is tight when its range is
// within kTightSpread of its median. Members that stayed on the exact invariant themselves (an
// unkicked realisation that evaluates plant and observer identically, e.g. fused) are not generic:
// they are counted apart and left out of the modes.
inline constexpr double kModeGap = 1e-3;
inline constexpr double kGapFactor = 10;
inline constexpr double kTightSpread = 1e-4;

struct FigureAnalysis {
  double exact = 0;
  int members = 0, failed = 0;
  int on_invariant = 0;        // members that stayed on the invariant (left out of the modes)
  std::vector<Mode> modes;     // ascending
  std::vector<double> values;  // the generic members' values, ascending
  // The member value nearest to v within mode m.
  double Nearest(const Mode& m, double v) const;
  int exact_mode = -1;     // the mode holding the exact run, -1 if none (singular)
  int majority_mode = -1;  // the most populated mode (lowest value on ties)
  RoundoffClass cls = RoundoffClass::kNone;
  // The value that survives perturbation: the majority mode's median.
  std::optional<double> Generic() const;
  std::string Describe(int digits = 5) const;  // "multimodal: 2 modes, 9530..9541 (97%), ..."
};

// `values` holds one entry per member, NaN for a member that failed; `on_invariant` (empty, or
// one entry per member) marks the members that stayed on the invariant.
FigureAnalysis AnalyseFigure(double exact, std::span<const double> values,
                             std::span<const char> on_invariant = {});

// Legacy statistics of one metric over the members (kept for the tables and JSON).
struct Spread {
  double base = 0;  // the unperturbed run
  double median = 0, min = 0, max = 0, mean = 0, stddev = 0;
  double spread = 0;        // (max - min) / |median|
  bool base_inside = true;  // min <= base <= max
};

struct EnsembleSummary {
  int members = 0;
  int failed = 0;  // members that diverged or failed (left out of the statistics)
  Spread ise, itae, isc;
  FigureAnalysis ise_modes, itae_modes, isc_modes;
  // Round-off sensitive: the class of some metric is not robust, or a member failed.
  bool sensitive = false;
};

// The three classifications as a struct with the members ise, itae, isc, so that the metric
// table (solvers/metric_names.h) can name them.
struct EnsembleModes {
  FigureAnalysis ise, itae, isc;
};
inline EnsembleModes ModesOf(const EnsembleSummary& e) {
  return {e.ise_modes, e.itae_modes, e.isc_modes};
}

EnsembleSummary SummariseEnsemble(const SimulationResult& base,
                                  std::span<const SimulationResult> members,
                                  std::span<const char> on_invariant = {});

}  // namespace obsverify
