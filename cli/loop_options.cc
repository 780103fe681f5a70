#include "cli/loop_options.h"

#include <vector>

#include "models/parameter_table.h"

namespace obsverify::cli {

void AddLoopOptions(CLI::App* sub, LoopArgs* args, bool with_dt,
                    const std::string& trajectory_flag) {
  const bool own_reference = trajectory_flag == "--reference";
  std::vector<ParameterRow> rows;
  const ParameterRow* reference = nullptr;
  for (const ParameterRow& row : api::LoopRows()) {
    if (row.name == "dt" && !with_dt) continue;
    if (row.name == "reference" && !own_reference) {
      reference = &row;
      continue;
    }
    rows.push_back(row);
  }
  AddParameterOptions(sub, rows, &args->parameters);
  if (reference == nullptr) return;
  // The reference row under the command's own flag: its word is checked here, so that an
  // unknown one is refused in that flag's name.
  const std::string choices(reference->choices);
  sub->add_option(trajectory_flag, args->parameters.by_flag[std::string(reference->flag)],
                  ParameterHelp(*reference))
      ->type_name("WORD")
      ->check(CLI::Validator(
          [choices](std::string& word) -> std::string {
            if (AppliesTo({.schemes = choices}, word)) return {};
            std::string listed = choices;
            for (std::size_t at = listed.find(','); at != std::string::npos;
                 at = listed.find(',', at + 2))
              listed.insert(at + 1, " ");
            return "unknown reference trajectory '" + word + "' (" + listed + ")";
          },
          "", "reference trajectory"));
}

}  // namespace obsverify::cli
