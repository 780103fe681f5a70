// The command line as a front end of the parameter table (models/parameter_table.h): one option
// per row's flag, its help from the row, and the values given applied to any model's
// configuration (solvers/model_registry.h) with the row's type and validation.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "cli/cli_util.h"
#include "models/parameter_table.h"
#include "solvers/model_registry.h"

namespace obsverify::cli {

// The text given on the command line, by flag (without dashes); a command that takes several
// models registers the union of their rows' flags (one option per flag).
struct ParameterArgs {
  std::map<std::string, std::optional<std::string>, std::less<>> by_flag;
  // Whether --<flag> was given.
  bool Given(std::string_view flag) const;
};

// Registers --<row.flag> for every row whose flag is not in args->by_flag yet (so calling it
// for each model's rows registers the union); help = row.help, unit, [default_text], and
// "(<schemes> only)" when row.schemes is set; choices listed for kChoice. Row.required is NOT
// enforced by CLI11 (another model may not have the row): ApplyParameterArgs does it. The
// options' type names (NUMBER, INT, UINT, PAIR, WORD) let MakeStrict check a number's syntax
// while parsing.
void AddParameterOptions(CLI::App* sub, std::span<const ParameterRow> rows, ParameterArgs* args);

// For each row of config->model().parameters: parses the value given under its flag by the
// row's type (the CLI number syntax of cli_util.h, "a,b" for a pair, a word of `choices`), sets
// it on `config` by row index, and notes a row that does not apply to the config's scheme
// ("--nu is used by --scheme sta-bl only"; the value is then parsed but not set). A required
// row not given: UsageError "--kp is required". A given flag that is no row of this model:
// UsageError "--k is not a parameter of model 'pendulum' (see `obsverify models`)". A value
// outside the row's range: UsageError "--nu = -1: must be > 0". Throws UsageError naming the
// flag.
void ApplyParameterArgs(const ParameterArgs& args, ModelConfig* config, Notes* notes);

// The same for a run made of several tables (a model's configuration and the solver options'
// TableModelConfig): each config takes the flags of its own rows, and a given flag that is no row
// of any of them is refused naming the first one's model.
void ApplyParameterArgs(const ParameterArgs& args, std::span<ModelConfig* const> configs,
                        Notes* notes);

// The help text of one row, as AddParameterOptions writes it.
std::string ParameterHelp(const ParameterRow& row);

}  // namespace obsverify::cli
