#include "cli/loop_options.h"

#include <vector>

#include "models/parameter_table.h"

namespace obsverify::cli {

void AddLoopOptions(CLI::App* sub, LoopArgs* args, bool with_dt) {
  std::vector<ParameterRow> rows;
  for (const ParameterRow& row : api::LoopRows())
    if (row.name != "dt" || with_dt) rows.push_back(row);
  AddParameterOptions(sub, rows, &args->parameters);
}

}  // namespace obsverify::cli
