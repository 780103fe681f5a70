// A run's parameters as text by flag, as the command line and the Python module both take them,
// applied to any model's configuration (solvers/systems/model_registry.h) by the rows' types and
// validation (models/parameter_table.h).
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "api/errors.h"
#include "solvers/systems/model_registry.h"

namespace obsverify::api {

// The text given, by flag (without dashes); a command that takes several models registers the
// union of their rows' flags (one option per flag). Unset: not given.
struct ParameterArgs {
  std::map<std::string, std::optional<std::string>, std::less<>> by_flag;
  // Whether --<flag> was given.
  bool Given(std::string_view flag) const;
};

// For each row of config->model().parameters: parses the value given under its flag by the
// row's type (the number syntax of api/number_syntax.h, "a,b" for a pair, a word of `choices`,
// true/false/1/0 for a bool), sets it on `config` by row index, and notes a row that does not
// apply to the config's scheme ("--nu is used by --scheme sta-bl only"; the value is then
// parsed but not set). A required row not given: UsageError "--kp is required". A given flag
// that is no row of this model: UsageError "--k is not a parameter of model 'pendulum' (see
// `obsverify models`)". A value outside the row's range: UsageError "--nu = -1: must be > 0".
// Throws UsageError naming the flag.
void ApplyParameterArgs(const ParameterArgs& args, ModelConfig* config, Notes* notes);

// The same for a run made of several tables (a model's configuration and the solver options'
// TableModelConfig): each config takes the flags of its own rows, and a given flag that is no row
// of any of them is refused naming the first one's model.
void ApplyParameterArgs(const ParameterArgs& args, std::span<ModelConfig* const> configs,
                        Notes* notes);

}  // namespace obsverify::api
