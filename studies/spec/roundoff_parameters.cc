#include "studies/spec/roundoff_parameters.h"

#include "solvers/systems/table_model_config.h"

namespace obsverify {
namespace {

// clang-format off
const Parameter<RoundoffSpec> kRoundoffParameters[] = {
    {.row = {.name = "roundoff", .key = "roundoff", .type = ParameterType::kBool,
             .default_text = "on for an STA scheme under euler",
             .help = "Whether the run gets a round-off ensemble (docs/model.md §4)"},
     .get = [](const RoundoffSpec& s) { return s.enabled.value_or(false) ? 1.0 : 0.0; },
     .set = [](RoundoffSpec& s, double v) { s.enabled = v != 0; }},
    {.row = {.name = "roundoff_scale", .key = "roundoff_scale", .default_text = "1",
             .help = "Unit of a one-ulp kick: eps max(|value|, scale)"},
     .get = [](const RoundoffSpec& s) { return s.scale; },
     .set = [](RoundoffSpec& s, double v) { s.scale = v; }},
    {.row = {.name = "roundoff_departures", .key = "roundoff_departures",
             .type = ParameterType::kInteger, .default_text = "10",
             .help = "Points of the departure design (kick times over the horizon)", .min = 0,
             .max = 100000},
     .get = [](const RoundoffSpec& s) { return static_cast<double>(s.departure_points); },
     .set = [](RoundoffSpec& s, double v) { s.departure_points = static_cast<int>(v); }},
};
// clang-format on

ModelRunResult NoRun(const RoundoffSpec&, const TimedKick&, const SimulationOptions&,
                     const ModelRecording*) {
  ModelRunResult r;
  r.status = SimulationStatus::kFailed;
  r.message = "the round-off keys are not a model";
  return r;
}

std::unique_ptr<ModelConfig> MakeRoundoff() {
  ModelFunctions<RoundoffSpec> f;
  f.simulate = NoRun;
  return std::make_unique<TableModelConfig<RoundoffSpec>>(&RoundoffTable(), RoundoffParameters(),
                                                          f);
}

}  // namespace

std::span<const Parameter<RoundoffSpec>> RoundoffParameters() { return kRoundoffParameters; }

const Model& RoundoffTable() {
  static const Model table = [] {
    Model m;
    m.name = "round-off keys";
    m.description = "a study run's round-off ensemble";
    m.parameters = RowsOf(RoundoffParameters());
    m.make = MakeRoundoff;
    return m;
  }();
  return table;
}

const RoundoffSpec& RoundoffOf(const ModelConfig& config) {
  return dynamic_cast<const TableModelConfig<RoundoffSpec>&>(config).config();
}

RoundoffSpec& RoundoffOf(ModelConfig& config) {
  return dynamic_cast<TableModelConfig<RoundoffSpec>&>(config).config();
}

}  // namespace obsverify
