// obsverify study FILE...: runs study files (data/studies/*.toml or a user's own, format in
// docs/study_format.md) and prints each run beside the published values.
#include <fmt/format.h>

#include <memory>
#include <vector>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/roundoff_command.h"
#include "reports/model_sections.h"
#include "reports/study_json.h"
#include "studies/runner/study_runner.h"
#include "studies/spec/study_file.h"

namespace obsverify::cli {

using reports::StudyResultsJson;
using reports::StudyText;

void RegisterStudy(CLI::App& app, Action* action) {
  struct Args {
    std::vector<std::string> files;
    int threads = 0;
    bool json = false, no_progress = false;
    WorkLimits limits = {};
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("study", "Run study files and compare with the paper");
  sub->add_option("files", args->files, "Study files (TOML)")->required();
  sub->add_option("--threads", args->threads, "Worker threads [hardware concurrency]");
  AddWorkLimitOptions(sub, &args->limits);
  sub->add_flag("--json", args->json, "Print one JSON object instead of tables");
  sub->add_flag("--no-progress", args->no_progress, "No progress line on stderr");
  sub->callback([args, action] {
    *action = [args]() {
      if (args->threads < 0) throw UsageError("--threads must be >= 0");
      std::vector<Study> studies;
      RunnerOptions options{args->threads, !args->no_progress && StderrIsTerminal()};
      options.limits = args->limits;
      options.departures = true;
      StudySet set;
      try {
        for (const std::string& f : args->files) studies.push_back(LoadStudy(f));
        set = StudySet::Run(studies, options);  // WorkLimitError before anything runs
      } catch (const DataFileError& e) {
        throw UsageError(e.what());
      }
      if (args->json) {
        nlohmann::json all = nlohmann::json::array();
        for (const StudyResults& s : set.results()) {
          nlohmann::json j = StudyResultsJson(s);
          reports::AddModelEntriesJson(s, &j);  // nothing for a study without model entries
          all.push_back(std::move(j));
        }
        PrintJson({{"studies", all}});
        return 0;
      }
      for (const StudyResults& s : set.results())
        fmt::print("{}{}\n", StudyText(s), reports::ModelEntriesText(s));
      return 0;
    };
  });
}

}  // namespace obsverify::cli
