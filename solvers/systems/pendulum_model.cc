#include "solvers/systems/pendulum_model.h"

#include <array>
#include <cmath>
#include <limits>

#include "models/loop_parameters.h"
#include "solvers/loop/simulate.h"
#include "solvers/systems/table_model_config.h"

namespace obsverify {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kXh1 = 2, kXh2 = 3;

// LoopConfig::IsValid in the rows' keys. The boundary layer's h comes with the options' step
// (Simulate checks it), so it is not this check's.
bool ValidLoop(const LoopConfig& c, std::string* error) {
  static const FieldWords keys(LoopFields(), RowsOf(LoopParameters()), false, "");
  LoopConfig v = c;
  if (std::isnan(v.layer_h)) v.layer_h = 1;
  if (v.IsValid(error)) return true;
  *error = keys.Rename(*error);
  return false;
}

// The I&I loop's state is (x1, x2, x2I, thI1, thI2): its observer has no xh1 or xh2 to kick.
bool ValidKick(const LoopConfig& c, const TimedKick& kick, std::string* error) {
  if (!kick.active() || IsSta(c.scheme) || kick.state < kXh1) return true;
  *error = "kick: state " + std::string(PendulumModel().states[kick.state].name) +
           " is an STA observer state; --scheme ii has none";
  return false;
}

ModelRunResult SimulateLoop(const LoopConfig& config, const TimedKick& kick,
                            const SimulationOptions& options, const ModelRecording* recording) {
  std::string error;
  if (!ValidKick(config, kick, &error)) {
    ModelRunResult r;
    r.status = SimulationStatus::kFailed;
    r.message = error;
    return r;
  }
  LoopConfig c = config;
  c.kick = kick;
  if (recording == nullptr) return PendulumRunResult(Simulate(c, options));
  const bool sta = IsSta(c.scheme);
  Recording rec;
  rec.every = recording->every;
  rec.sink = [&](const TrajectorySample& s) {
    // The I&I observer's velocity estimate is its v; it has no xh1, nor an eo.
    const std::array<double, 4> x = {s.x[0], s.x[1], sta ? s.x[kXh1] : kNaN,
                                     sta ? s.x[kXh2] : s.out.v};
    const std::array<double, 3> out = {s.out.e1, s.out.u, sta ? s.x[kXh1] - s.x[0] : kNaN};
    recording->sink(ModelSample{s.t, x, out});
  };
  return PendulumRunResult(Simulate(c, options, &rec));
}

std::unique_ptr<ModelConfig> MakePendulum() {
  ModelFunctions<LoopConfig> f;
  f.valid = ValidLoop;
  f.simulate = SimulateLoop;
  return std::make_unique<TableModelConfig<LoopConfig>>(&PendulumModel(), LoopParameters(), f);
}

Model BuildPendulum() {
  Model m;
  m.name = "pendulum";
  m.description = "the paper's pendulum under a tracking law with an STA or I&I observer";
  m.parameters = RowsOf(LoopParameters());
  m.schemes = {"sta-sign", "ii", "sta-bl", "sta-implicit"};
  m.states = {
      {"x1", false, "plant angle (rad)"},
      {"x2", true, "plant velocity (rad/s)"},
      {"xh1", true, "STA angle estimate (rad); the STA schemes only (kicking it moves eo)"},
      {"xh2", true,
       "STA velocity estimate (rad/s); the STA schemes only (I&I: its trajectory column is "
       "the velocity estimate v)"},
  };
  m.outputs = {"e1", "u", "observer_error"};
  m.metrics = {
      {"ise", "rad^2 s", "integral of e1^2 over the window (docs/model.md §2)"},
      {"itae", "rad s^2", "integral of t |e1| over the window (docs/model.md §2)"},
      {"isc", "", "integral of u^2 over the window (docs/model.md §2)"},
      {"eo_sup", "rad", "sup |xh1 - x1| over the sup window (docs/model.md §2)"},
      {"e2_sup", "rad/s", "sup |v - x2| over the sup window (docs/model.md §2)"},
      {"u_tv", "1/s", "total variation of u per second over the window (docs/model.md §2)"},
  };
  m.invariant = InvariantInfo{"eo = 0",
                              "the sign STA's exact run keeps xh1 = x1 bit for bit "
                              "(docs/model.md §1.4); the STA schemes only"};
  m.capabilities = {.switching_surfaces = true,
                    .sliding = true,
                    .sampled = true,
                    .realisations = true,
                    .jacobian = true};
  m.make = MakePendulum;
  return m;
}

}  // namespace

const Model& PendulumModel() {
  static const Model model = BuildPendulum();
  return model;
}

const LoopConfig& LoopOf(const ModelConfig& config) {
  return dynamic_cast<const TableModelConfig<LoopConfig>&>(config).config();
}

LoopConfig& LoopOf(ModelConfig& config) {
  return dynamic_cast<TableModelConfig<LoopConfig>&>(config).config();
}

ModelRunResult PendulumRunResult(const SimulationResult& r) {
  ModelRunResult m = ModelOutcome(r);
  m.note = r.note;
  m.metrics = {r.metrics.ise, r.metrics.itae, r.metrics.isc,
               r.path.eo_sup, r.path.e2_sup,  r.path.u_tv};
  m.on_invariant = r.path.on_invariant;
  m.departed_at = r.path.departed_at;
  return m;
}

}  // namespace obsverify
