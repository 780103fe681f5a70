#include "solvers/model_registry.h"

#include <cmath>

#include "models/field_message.h"
#include "solvers/pendulum_model.h"
#include "solvers/relay_model.h"
#include "solvers/table_model_config.h"

namespace obsverify {
namespace {

template <class Rows, class Name>
int IndexOf(const Rows& rows, std::string_view name, Name field) {
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (field(rows[i], name)) return static_cast<int>(i);
  return -1;
}

// The registered models, the default first. A model registers by adding its entry here.
const std::vector<const Model*>& Registry() {
  static const std::vector<const Model*> models = {
      &PendulumModel(),
      &RelayModel(),
  };
  return models;
}

}  // namespace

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

std::span<const Model* const> Models() { return Registry(); }

const Model* FindModel(std::string_view name) {
  for (const Model* m : Registry())
    if (m->name == name) return m;
  return nullptr;
}

const Model& DefaultModel() { return *Registry().front(); }

std::string ModelNames() {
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
