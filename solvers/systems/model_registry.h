// The model registry (docs/model.md, "Models"): every model the pipeline can take as a
// parameter, with what it declares (its parameter table, states, outputs, named metrics and
// optional capabilities) and one configured instance behind an interface, so that the stages
// above the solvers (studies, maps, round-off ensembles, claims, the report, the front ends)
// work on any registered model. The paper's loop is the model "pendulum", the default.
#pragma once

#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "models/parameter_table.h"
#include "models/timed_kick.h"
#include "solvers/simulation_options.h"
#include "solvers/simulation_result.h"

namespace obsverify {

struct StateInfo {
  std::string_view name;  // trajectory column and kick target: "x", "xh2"
  bool kickable = true;   // a round-off ensemble may perturb it
  std::string_view help;
};

struct MetricInfo {
  std::string_view name;  // "ise", "x_pp": the name claims and study files use
  std::string_view unit;
  std::string_view help;  // one sentence: its definition, citing docs/model.md
};

// What a model offers beyond simulating; a stage that needs a capability the model lacks
// refuses with one line naming it (RequireCapability).
struct ModelCapabilities {
  bool switching_surfaces = false;  // CVODE locates its switchings as roots
  bool sliding = false;             // and follows Filippov sliding on them
  bool sampled = false;             // a plant/controller split (the `sampled` solver)
  bool realisations = false;        // arithmetic realisations beside the plain one
  bool jacobian = false;            // an analytic Jacobian (rosenbrock4, CVODE's Newton)
};

// The model's exact invariant (docs/model.md §4), when it has one: a set the exact run can sit
// on bit for bit, which round-off ensembles and the departure analysis look at.
struct InvariantInfo {
  std::string_view text;  // "eo = 0", "x = 0"
  std::string_view help;
};

// One run of a model: the outcome, its named metrics and solver statistics.
struct ModelRunResult {
  SimulationStatus status = SimulationStatus::kNotRun;
  std::string message = "not run";
  std::string note;  // how a scheme was realised when the solver could not take it literally
  double t_end = 0;
  double diverged_at = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> metrics;  // parallel to Model::metrics; NaN where undefined
  SolverStatistics stats;
  // With an invariant: the run sat on it at every sample of the window; and the time of the
  // first sample off it after it was reached (NaN: never reached, or never left).
  bool on_invariant = false;
  double departed_at = std::numeric_limits<double>::quiet_NaN();
  bool ok() const { return status == SimulationStatus::kOk; }
};

// A recorded sample: the full state (parallel to Model::states) and the outputs (parallel to
// Model::outputs).
struct ModelSample {
  double t = 0;
  std::span<const double> x;
  std::span<const double> outputs;
};
struct ModelRecording {
  double every = 0;  // seconds between samples; 0 = every step
  std::function<void(const ModelSample&)> sink;
};

struct Model;

// One configured instance of a model: its own configuration struct behind an interface, read
// and written through its parameter table by row index (Model::parameters).
class ModelConfig {
 public:
  virtual ~ModelConfig() = default;
  virtual const Model& model() const = 0;
  virtual std::unique_ptr<ModelConfig> Clone() const = 0;

  // By row of Model::parameters, with the accessor of the row's type (models/parameter_table.h).
  virtual double GetReal(int row) const = 0;  // kReal, kInteger, kBool
  virtual void SetReal(int row, double value) = 0;
  virtual std::string GetText(int row) const = 0;  // kChoice
  virtual bool SetText(int row, std::string_view word) = 0;
  virtual std::array<double, 2> GetPair(int row) const = 0;  // kPair
  virtual void SetPair(int row, std::array<double, 2> value) = 0;

  // The scheme (the row named "scheme"; a model without one has the single scheme "default").
  virtual std::string scheme() const = 0;
  // A perturbation during the run; kick.state indexes Model::states, and only kickable states
  // may be kicked (IsValid refuses the others).
  virtual void SetKick(const TimedKick& kick) = 0;
  // The rows' validation and the model's own (messages name the row's key).
  virtual bool IsValid(std::string* error) const = 0;
  // Whether a run of this configuration under `options` is possible (a scheme a solver cannot
  // take, a kick off the grid): checked before a run so that a front end refuses it as bad
  // input; messages name the field ("SimulationOptions::dt"). Simulate() checks it too.
  virtual bool FitsOptions(const SimulationOptions& /*options*/, std::string* /*error*/) const {
    return true;
  }
  virtual ModelRunResult Simulate(const SimulationOptions& options,
                                  const ModelRecording* recording = nullptr) const = 0;
};

struct Model {
  std::string_view name;         // "pendulum", "relay"
  std::string_view description;  // one line
  std::vector<ParameterRow> parameters;
  std::vector<std::string_view> schemes;  // the words of the "scheme" row, default first
  std::vector<StateInfo> states;
  std::vector<std::string_view> outputs;
  std::vector<MetricInfo> metrics;
  std::optional<InvariantInfo> invariant;
  ModelCapabilities capabilities;
  // A configuration with every parameter at its default.
  std::function<std::unique_ptr<ModelConfig>()> make;

  int ParameterIndex(std::string_view name) const;  // -1 if absent (name, key or flag)
  int StateIndex(std::string_view name) const;      // -1 if absent
  int MetricIndex(std::string_view name) const;     // -1 if absent
};

// The version of the model interface (Model, ModelConfig, the parameter rows, the solver
// templates). A C++ model is compiled against it and registers with it; a registration from a
// different version is refused with both numbers, since the structs may differ in layout.
#define OBSVERIFY_MODEL_API_VERSION 1
inline constexpr int kModelApiVersion = OBSVERIFY_MODEL_API_VERSION;

// Adds a model to the registry (thread-safe; models are registered before runs start, and a
// registered Model lives until the process ends). False with a one-line reason: api_version is
// not kModelApiVersion, the name is not an identifier or is taken, or the model has no `make`.
bool RegisterModel(const Model* model, int api_version, std::string* error);

// Registers a C++ model at start-up from its source file, at namespace scope (docs/cli.md,
// "Your own C++ models"):
//   OBSVERIFY_REGISTER_MODEL(own_model::CartModel);  // const obsverify::Model& CartModel();
// The version is the one of the header the model was compiled against. A refusal is kept and
// reported by the command line before any command runs (RegistrationErrors).
#define OBSVERIFY_REGISTER_MODEL(function) OBSVERIFY_REGISTER_MODEL_AT_(function, __LINE__)
#define OBSVERIFY_REGISTER_MODEL_AT_(function, line) OBSVERIFY_REGISTER_MODEL_AT2_(function, line)
#define OBSVERIFY_REGISTER_MODEL_AT2_(function, line)              \
  [[maybe_unused]] static const bool obsverify_registered_##line = \
      ::obsverify::internal::RegisterAtStartup(&function(), OBSVERIFY_MODEL_API_VERSION)
namespace internal {
bool RegisterAtStartup(const Model* model, int api_version);
}  // namespace internal
// The refusals of OBSVERIFY_REGISTER_MODEL, one line each (empty when all registered).
std::vector<std::string> RegistrationErrors();

// Whether a front end's model word is a model file's path: it ends in ".toml" or contains '/'.
// (A model name is an identifier, so the two never meet.)
bool IsModelFilePath(std::string_view word);

// A model by name, or a model file by path (IsModelFilePath), relative to base_dir ("" = the
// working directory), loaded once (solvers/systems/file_model.h). nullptr with a one-line error
// naming the models there are, or the file's load error.
const Model* ResolveModel(std::string_view name_or_path, const std::string& base_dir,
                          std::string* error);

// Every registered model, the default ("pendulum") first.
std::span<const Model* const> Models();
const Model* FindModel(std::string_view name);
const Model& DefaultModel();
std::string ModelNames();  // "pendulum, relay", for messages

// The one-line refusal of a stage that needs a capability the model lacks:
// "model 'relay' has no <what> (needed by <stage>)". Empty when the model has it.
std::string MissingCapability(const Model& model, std::string_view what, bool has,
                              std::string_view stage);

// The capability a run of `model` under `options` needs and the model lacks, as one
// MissingCapability line; empty when it has what the run needs. rosenbrock4 needs `jacobian`
// and the solver `sampled` needs `sampled`; CVODE without `jacobian` forms its Newton matrix
// from difference quotients, which needs nothing of the model.
std::string MissingSolverCapability(const Model& model, const SimulationOptions& options);

// Whether a run of `config` under `options` can start, as every front end checks it before a
// run: the options' own validity, the capabilities the solver needs (MissingSolverCapability),
// then the model's FitsOptions.
bool ModelRunFits(const ModelConfig& config, const SimulationOptions& options, std::string* error);

}  // namespace obsverify
