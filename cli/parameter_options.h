// The command line as a front end of the parameter table (models/parameter_table.h): one option
// per row's flag and its help from the row; the values given are applied to any model's
// configuration by api/parameter_args.h.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "api/parameter_args.h"
#include "cli/cli_util.h"
#include "models/parameter_table.h"
#include "solvers/systems/model_registry.h"

namespace obsverify::cli {

// The parameters' text by flag and its application to a configuration are the front ends'
// shared ones (api/parameter_args.h).
using api::ApplyParameterArgs;
using api::ParameterArgs;

// Registers --<row.flag> for every row with a flag that is not in args->by_flag yet (so calling it
// for each model's rows registers the union); help = row.help, unit, [default_text], and
// "(<schemes> only)" when row.schemes is set; choices listed for kChoice. Row.required is NOT
// enforced by CLI11 (another model may not have the row): ApplyParameterArgs does it, and checks
// each value by its row's type. The options' type names (NUMBER, INT, UINT, PAIR, WORD, BOOL)
// show the type in --help; MakeStrict refuses a left-out value ("--kp --json") at parse time and
// an integer's syntax (INT, UINT).
void AddParameterOptions(CLI::App* sub, std::span<const ParameterRow> rows, ParameterArgs* args);

// The help text of one row, as AddParameterOptions writes it.
std::string ParameterHelp(const ParameterRow& row);

}  // namespace obsverify::cli
