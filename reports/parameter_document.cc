#include "reports/parameter_document.h"

#include <cctype>

#include "models/parameter_docs.h"
#include "solvers/option_parameters.h"
#include "solvers/systems/model_registry.h"
#include "studies/spec/roundoff_parameters.h"

namespace obsverify::reports {
namespace {

constexpr std::string_view kIntro = R"(# Parameters

Generated from the parameter tables in the code; do not edit by hand. After changing a table,
run `build/parameter_table_test --gtest_filter=ParameterDocs.*`: on a mismatch it prints
the expected text of this file.

Each row is one parameter. *name* is its name in result JSON, CSV columns and Python keyword
arguments; *key* its study-file key (docs/study_format.md); *flag* its command-line option
(docs/cli.md). A row without a key or a flag is not set from that front end. *schemes* lists
the schemes the row has an effect on; a value given for another scheme is accepted and noted as
having no effect. *axis* marks the rows a map (or sweep) may take as an axis. A *required* row
must be given on the command line and in Python; a study file takes the model's default for it
(the configuration struct's).
)";

std::string Section(std::string_view title, std::string_view description,
                    std::span<const ParameterRow> rows) {
  std::string out = "\n## ";
  out.append(title).append("\n\n").append(description).append(".\n\n");
  return out + ParameterTableMarkdown(rows);
}

}  // namespace

std::string ParametersDocument() {
  std::string out(kIntro);
  for (const Model* m : Models()) {
    std::string title = "Model `";
    title.append(m->name).append("`");
    std::string description(m->description);
    if (!description.empty()) description[0] = static_cast<char>(std::toupper(description[0]));
    description.append("; schemes: ");
    for (std::size_t i = 0; i < m->schemes.size(); ++i)
      description.append(i == 0 ? "" : ", ").append(m->schemes[i]);
    if (!m->schemes.empty()) description.append(" (the first is the default)");
    out += Section(title, description, m->parameters);
  }
  out += Section("Solver options", "Every model's runs take these", OptionsTable().parameters);
  out += Section("Round-off keys", "A study run's round-off ensemble (study files only)",
                 RoundoffTable().parameters);
  return out;
}

}  // namespace obsverify::reports
