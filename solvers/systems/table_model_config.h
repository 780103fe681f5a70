// A ModelConfig (solvers/systems/model_registry.h) over a model's own configuration struct and its
// parameter table (models/parameter_table.h): the rows give the access by index, the model
// gives its validation and its simulation. Every C++ model registers through this.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "models/parameter_table.h"
#include "solvers/integrators/run_outcome.h"
#include "solvers/systems/model_registry.h"

namespace obsverify {

// How a model validates and runs its configuration struct.
template <class Config>
struct ModelFunctions {
  bool (*valid)(const Config&, std::string* error) = nullptr;
  ModelRunResult (*simulate)(const Config&, const TimedKick& kick, const SimulationOptions&,
                             const ModelRecording*) = nullptr;
  // Optional: ModelConfig::FitsOptions.
  bool (*fits)(const Config&, const TimedKick& kick, const SimulationOptions&,
               std::string* error) = nullptr;
};

// The checks every row declares (finite, [min, max], > 0 with positive) on a kReal or kInteger
// value; empty when valid, else "<key> = <value>: must be ...".
std::string CheckRowValue(const ParameterRow& row, double value);

// A kick (ModelConfig::SetKick) names a kickable state of `model`; an inactive kick is valid.
inline bool KickIsValid(const Model& model, const TimedKick& kick, std::string* error) {
  if (!kick.active()) return true;
  if (kick.state >= 0 && kick.state < static_cast<int>(model.states.size()) &&
      model.states[kick.state].kickable)
    return true;
  *error = "kick: state " + std::to_string(kick.state) + " is not a kickable state";
  return false;
}

template <class Config>
class TableModelConfig final : public ModelConfig {
 public:
  TableModelConfig(const Model* model, std::span<const Parameter<Config>> table,
                   ModelFunctions<Config> functions, Config config = {})
      : model_(model), table_(table), functions_(functions), config_(std::move(config)) {}

  const Model& model() const override { return *model_; }
  std::unique_ptr<ModelConfig> Clone() const override {
    return std::make_unique<TableModelConfig>(*this);
  }
  double GetReal(int row) const override { return table_[row].get(config_); }
  void SetReal(int row, double value) override { table_[row].set(config_, value); }
  std::string GetText(int row) const override { return table_[row].get_text(config_); }
  bool SetText(int row, std::string_view word) override {
    return table_[row].set_text(config_, word);
  }
  std::array<double, 2> GetPair(int row) const override { return table_[row].get_pair(config_); }
  void SetPair(int row, std::array<double, 2> value) override {
    table_[row].set_pair(config_, value);
  }
  std::string scheme() const override {
    const Parameter<Config>* p = FindParameter(table_, "scheme");
    return p != nullptr ? p->get_text(config_) : std::string("default");
  }
  void SetKick(const TimedKick& kick) override { kick_ = kick; }

  bool IsValid(std::string* error) const override {
    for (const Parameter<Config>& p : table_) {
      if (p.row.type == ParameterType::kReal || p.row.type == ParameterType::kInteger) {
        *error = CheckRowValue(p.row, p.get(config_));
      } else if (p.row.type == ParameterType::kPair) {
        const auto v = p.get_pair(config_);
        *error = CheckRowValue(p.row, v[0]);
        if (error->empty()) *error = CheckRowValue(p.row, v[1]);
      }
      if (!error->empty()) return false;
    }
    if (!KickIsValid(*model_, kick_, error)) return false;
    return functions_.valid == nullptr || functions_.valid(config_, error);
  }

  bool FitsOptions(const SimulationOptions& options, std::string* error) const override {
    return functions_.fits == nullptr || functions_.fits(config_, kick_, options, error);
  }

  ModelRunResult Simulate(const SimulationOptions& options,
                          const ModelRecording* recording) const override {
    std::string error;
    if (!IsValid(&error)) {
      ModelRunResult r;
      r.status = SimulationStatus::kFailed;
      r.message = error;
      return r;
    }
    return functions_.simulate(config_, kick_, options, recording);
  }

  const Config& config() const { return config_; }
  Config& config() { return config_; }
  const TimedKick& kick() const { return kick_; }

 private:
  const Model* model_;
  std::span<const Parameter<Config>> table_;
  ModelFunctions<Config> functions_;
  Config config_;
  TimedKick kick_;
};

// How a solver run ended, as a model's result: status, message, end time, divergence and
// statistics, from an IntegrationResult or a SimulationResult. The metrics (and the invariant)
// are the model's to fill.
template <class Run>
ModelRunResult ModelOutcome(const Run& run) {
  ModelRunResult r;
  r.status = run.status;
  r.message = run.message;
  r.t_end = run.t_end;
  r.diverged_at = run.diverged_at;
  r.stats = run.stats;
  return r;
}

// The descriptive rows of a typed table (Model::parameters).
template <class Config>
std::vector<ParameterRow> RowsOf(std::span<const Parameter<Config>> table) {
  std::vector<ParameterRow> rows;
  rows.reserve(table.size());
  for (const Parameter<Config>& p : table) rows.push_back(p.row);
  return rows;
}

}  // namespace obsverify
