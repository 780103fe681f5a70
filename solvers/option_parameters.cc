#include "solvers/option_parameters.h"

#include <string>

#include "solvers/solver_registry.h"
#include "solvers/systems/table_model_config.h"

namespace obsverify {
namespace {

// The largest step limit a row accepts: exact as a double, and far inside a long.
constexpr double kMaxStepLimit = 1e18;

// clang-format off
const Parameter<SimulationOptions> kOptionParameters[] = {
    {.row = {.name = "solver", .key = "solver", .flag = "solver", .type = ParameterType::kChoice,
             .default_text = "euler", .help = "Integrator",
             .choices = "euler,odeint-euler,rk4,dopri5,cash-karp54,rosenbrock4,cvode-bdf,"
                        "cvode-adams,sampled"},
     .get_text = [](const SimulationOptions& o) { return o.solver; },
     .set_text = [](SimulationOptions& o, std::string_view w) {
       if (FindSolver(w) == nullptr) return false;
       o.solver = std::string(w);
       return true;
     }},
    {.row = {.name = "dt", .key = "dt", .flag = "dt", .default_text = "none", .unit = "s",
             .help = "Step h (fixed-step solvers and sampled; sets the boundary-layer width)",
             .axis = true, .positive = true},
     .get = [](const SimulationOptions& o) { return o.dt; },
     .set = [](SimulationOptions& o, double v) { o.dt = v; }},
    {.row = {.name = "T", .key = "T", .flag = "T", .default_text = "60", .unit = "s",
             .help = "Horizon", .axis = true, .positive = true},
     .get = [](const SimulationOptions& o) { return o.T; },
     .set = [](SimulationOptions& o, double v) { o.T = v; }},
    {.row = {.name = "t_from", .key = "from", .flag = "from", .default_text = "0", .unit = "s",
             .help = "Metric window start", .axis = true},
     .get = [](const SimulationOptions& o) { return o.t_from; },
     .set = [](SimulationOptions& o, double v) { o.t_from = v; }},
    {.row = {.name = "sup_from", .key = "sup_from", .default_text = "from", .unit = "s",
             .help = "Window start of the sup metrics eo_sup and e2_sup", .axis = true},
     .get = [](const SimulationOptions& o) { return o.sup_from; },
     .set = [](SimulationOptions& o, double v) { o.sup_from = v; }},
    {.row = {.name = "rtol", .key = "rtol", .flag = "rtol", .default_text = "1e-8",
             .help = "Relative tolerance (adaptive solvers, sampled plant)", .axis = true},
     .get = [](const SimulationOptions& o) { return o.rtol; },
     .set = [](SimulationOptions& o, double v) { o.rtol = v; }},
    {.row = {.name = "atol", .key = "atol", .flag = "atol", .default_text = "1e-10",
             .help = "Absolute tolerance (adaptive solvers, sampled plant)", .axis = true},
     .get = [](const SimulationOptions& o) { return o.atol; },
     .set = [](SimulationOptions& o, double v) { o.atol = v; }},
    {.row = {.name = "plant_solver", .key = "plant_solver", .flag = "plant-solver",
             .type = ParameterType::kChoice, .default_text = "cvode-bdf",
             .help = "Plant integrator of --solver sampled",
             .choices = "cvode-bdf,cvode-adams,dopri5,cash-karp54"},
     .get_text = [](const SimulationOptions& o) { return o.plant_solver; },
     .set_text = [](SimulationOptions& o, std::string_view w) {
       if (!IsAdvanceSolver(w)) return false;
       o.plant_solver = std::string(w);
       return true;
     }},
    {.row = {.name = "max_steps", .flag = "max-steps", .type = ParameterType::kInteger,
             .default_text = "5000000",
             .help = "Step limit of the adaptive solvers: status failed when reached",
             .max = kMaxStepLimit, .positive = true},
     .get = [](const SimulationOptions& o) { return static_cast<double>(o.max_steps); },
     .set = [](SimulationOptions& o, double v) { o.max_steps = static_cast<long>(v); }},
    {.row = {.name = "arithmetic", .flag = "arith", .type = ParameterType::kChoice,
             .default_text = "plain",
             .help = "Arithmetic realisation (docs/model.md §4); other than plain with --solver "
                     "euler only, vector with the STA schemes only",
             .choices = "plain,fused,order-b,order-c,vector"},
     .get_text = [](const SimulationOptions& o) {
       return std::string(ArithmeticName(o.arithmetic));
     },
     .set_text = [](SimulationOptions& o, std::string_view w) {
       const auto a = ParseArithmetic(w);
       if (a) o.arithmetic = *a;
       return a.has_value();
     }},
};
// clang-format on

constexpr FieldRow kOptionFields[] = {
    {"SimulationOptions::solver", "solver"},
    {"SimulationOptions::dt", "dt"},
    {"SimulationOptions::T", "T"},
    {"SimulationOptions::t_from", "t_from"},
    {"SimulationOptions::sup_from", "sup_from"},
    {"SimulationOptions::rtol", "rtol"},
    {"SimulationOptions::atol", "atol"},
    {"SimulationOptions::plant_solver", "plant_solver"},
    {"SimulationOptions::max_steps", "max_steps"},
};

ModelRunResult NoRun(const SimulationOptions&, const TimedKick&, const SimulationOptions&,
                     const ModelRecording*) {
  ModelRunResult r;
  r.status = SimulationStatus::kFailed;
  r.message = "the solver options are not a model";
  return r;
}

std::unique_ptr<ModelConfig> MakeOptions() {
  ModelFunctions<SimulationOptions> f;
  f.simulate = NoRun;
  return std::make_unique<TableModelConfig<SimulationOptions>>(&OptionsTable(), OptionParameters(),
                                                               f);
}

}  // namespace

std::span<const FieldRow> OptionFields() { return kOptionFields; }

std::span<const Parameter<SimulationOptions>> OptionParameters() { return kOptionParameters; }

const Model& OptionsTable() {
  static const Model table = [] {
    Model m;
    m.name = "solver options";
    m.description = "how a run is integrated";
    m.parameters = RowsOf(OptionParameters());
    m.make = MakeOptions;
    return m;
  }();
  return table;
}

const SimulationOptions& OptionsOf(const ModelConfig& config) {
  return dynamic_cast<const TableModelConfig<SimulationOptions>&>(config).config();
}

SimulationOptions& OptionsOf(ModelConfig& config) {
  return dynamic_cast<TableModelConfig<SimulationOptions>&>(config).config();
}

}  // namespace obsverify
