#include "solvers/systems/model_registry.h"

#include <cmath>
#include <filesystem>
#include <mutex>

#include "models/field_message.h"
#include "solvers/systems/file_model.h"
#include "solvers/systems/pendulum_model.h"
#include "solvers/systems/relay_model.h"
#include "solvers/systems/table_model_config.h"

namespace obsverify {
namespace {

template <class Rows, class Name>
int IndexOf(const Rows& rows, std::string_view name, Name field) {
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (field(rows[i], name)) return static_cast<int>(i);
  return -1;
}

// The registered models, the default first. A model of the tree registers by adding its
// entry here; one outside the tree through RegisterModel (C++) or ResolveModel (a model file).
std::vector<const Model*>& Registry() {
  static std::vector<const Model*> models = {
      &PendulumModel(),
      &RelayModel(),
  };
  return models;
}

std::mutex& RegistryMutex() {
  static std::mutex m;
  return m;
}

std::vector<std::string>& StartupErrors() {
  static std::vector<std::string> errors;
  return errors;
}

bool IsIdentifier(std::string_view s) {
  if (s.empty() || s.size() > 64) return false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    const bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    const bool digit = c >= '0' && c <= '9';
    if (!(alpha || (i > 0 && (digit || c == '-')))) return false;
  }
  return true;
}

}  // namespace

bool IsModelFilePath(std::string_view s) {
  return s.find('/') != std::string_view::npos || s.ends_with(".toml");
}

int Model::ParameterIndex(std::string_view n) const {
  return IndexOf(parameters, n, [](const ParameterRow& r, std::string_view s) {
    return r.name == s || r.key == s || r.flag == s;
  });
}

int Model::StateIndex(std::string_view n) const {
  return IndexOf(states, n, [](const StateInfo& s, std::string_view x) { return s.name == x; });
}

int Model::MetricIndex(std::string_view n) const {
  return IndexOf(metrics, n, [](const MetricInfo& m, std::string_view x) { return m.name == x; });
}

bool RegisterModel(const Model* model, int api_version, std::string* error) {
  if (model == nullptr) {
    *error = "a model registration without a model";
    return false;
  }
  if (api_version != kModelApiVersion) {
    *error = "model '" + std::string(model->name) + "' was built against model interface " +
             std::to_string(api_version) + ", this obsverify has " +
             std::to_string(kModelApiVersion) + ": rebuild it against this package";
    return false;
  }
  if (!IsIdentifier(model->name)) {
    *error = "model name '" + std::string(model->name) +
             "' is not an identifier (letters, digits, '_' and '-', at most 64)";
    return false;
  }
  if (model->make == nullptr) {
    *error = "model '" + std::string(model->name) + "' has no make() for its configurations";
    return false;
  }
  const std::lock_guard<std::mutex> lock(RegistryMutex());
  for (const Model* m : Registry()) {
    if (m->name == model->name) {
      *error = "model name '" + std::string(model->name) + "' is taken by another model";
      return false;
    }
  }
  Registry().push_back(model);
  return true;
}

namespace internal {
bool RegisterAtStartup(const Model* model, int api_version) {
  std::string error;
  if (RegisterModel(model, api_version, &error)) return true;
  const std::lock_guard<std::mutex> lock(RegistryMutex());
  StartupErrors().push_back(error);
  return false;
}
}  // namespace internal

std::vector<std::string> RegistrationErrors() {
  const std::lock_guard<std::mutex> lock(RegistryMutex());
  return StartupErrors();
}

const Model* ResolveModel(std::string_view name, const std::string& base_dir, std::string* error) {
  if (IsModelFilePath(name)) {
    std::filesystem::path p(name);
    if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
    return LoadFileModel(p.string(), error);
  }
  if (const Model* m = FindModel(name)) return m;
  *error = "unknown model '" + std::string(name) + "' (models: " + ModelNames() +
           ", or a model file path ending in .toml)";
  return nullptr;
}

std::span<const Model* const> Models() { return Registry(); }

const Model* FindModel(std::string_view name) {
  const std::lock_guard<std::mutex> lock(RegistryMutex());
  for (const Model* m : Registry())
    if (m->name == name) return m;
  return nullptr;
}

const Model& DefaultModel() { return *Registry().front(); }

std::string ModelNames() {
  const std::lock_guard<std::mutex> lock(RegistryMutex());
  std::string names;
  for (const Model* m : Registry()) {
    if (!names.empty()) names += ", ";
    names += m->name;
  }
  return names;
}

std::string MissingCapability(const Model& model, std::string_view what, bool has,
                              std::string_view stage) {
  if (has) return "";
  return "model '" + std::string(model.name) + "' has no " + std::string(what) + " (needed by " +
         std::string(stage) + ")";
}

std::string MissingSolverCapability(const Model& model, const SimulationOptions& options) {
  if (options.solver == "rosenbrock4")
    return MissingCapability(model, "jacobian", model.capabilities.jacobian, "solver rosenbrock4");
  if (options.solver == "sampled")
    return MissingCapability(model, "plant/controller split", model.capabilities.sampled,
                             "solver sampled");
  return "";
}

bool ModelRunFits(const ModelConfig& config, const SimulationOptions& options, std::string* error) {
  if (!options.IsValid(error)) return false;
  *error = MissingSolverCapability(config.model(), options);
  if (!error->empty()) return false;
  return config.FitsOptions(options, error);
}

std::string CheckRowValue(const ParameterRow& row, double value) {
  if (!std::isfinite(value)) return FieldMessage(row.name, value, "must be finite");
  if (row.positive && !(value > 0)) return FieldMessage(row.name, value, "must be > 0");
  if (value < row.min)
    return FieldMessage(row.name, value, "must be >= " + ShortestNumber(row.min));
  if (value > row.max)
    return FieldMessage(row.name, value, "must be <= " + ShortestNumber(row.max));
  if (row.type == ParameterType::kInteger && value != std::floor(value))
    return FieldMessage(row.name, value, "must be a whole number");
  return "";
}

}  // namespace obsverify
