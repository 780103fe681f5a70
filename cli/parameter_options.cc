#include "cli/parameter_options.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <vector>

#include "models/field_message.h"
#include "models/parameter_docs.h"
#include "solvers/systems/table_model_config.h"

namespace obsverify::cli {
namespace {

const char* TypeName(const ParameterRow& row) {
  switch (row.type) {
    case ParameterType::kReal:
      return "NUMBER";
    case ParameterType::kInteger:
      return row.min < 0 ? "INT" : "UINT";
    case ParameterType::kBool:
      return "BOOL";
    case ParameterType::kChoice:
      return "WORD";
    case ParameterType::kPair:
      return "PAIR";
  }
  return "TEXT";
}

}  // namespace

std::string ParameterHelp(const ParameterRow& row) {
  std::string help(row.help);
  if (!row.unit.empty()) help += " (" + std::string(row.unit) + ")";
  if (row.type == ParameterType::kChoice) help += ": " + ListedWords(row.choices);
  if (!row.schemes.empty()) help += " (" + ListedWords(row.schemes) + " only)";
  if (!row.default_text.empty()) help += " [" + std::string(row.default_text) + "]";
  return help;
}

void AddParameterOptions(CLI::App* sub, std::span<const ParameterRow> rows, ParameterArgs* args) {
  for (const ParameterRow& row : rows) {
    // A row without a flag is not on the command line (a study-file key only).
    if (row.flag.empty() || args->by_flag.contains(row.flag)) continue;
    // std::map keeps its nodes in place: the option may hold a reference to the value.
    std::optional<std::string>& value = args->by_flag[std::string(row.flag)];
    sub->add_option(DashedFlag(row.flag), value, ParameterHelp(row))->type_name(TypeName(row));
  }
}

}  // namespace obsverify::cli
