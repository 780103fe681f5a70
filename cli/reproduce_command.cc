// obsverify reproduce [--out DIR]: the whole report (cli/report_writer.h).
#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/data_dir.h"
#include "cli/report_writer.h"
#include "studies/study_runner.h"
#include "studies/toml_reader.h"

namespace obsverify::cli {

void RegisterReproduce(CLI::App& app, Action* action) {
  auto opt = std::make_shared<ReproduceOptions>();
  opt->data_dir = DefaultDataDir();
  CLI::App* sub =
      app.add_subcommand("reproduce", "Recompute the paper's tables beside the published values");
  sub->add_option("--out", opt->out_dir, "Report folder [reports/out]");
  sub->add_option("--data", opt->data_dir, "Folder with claims.toml and studies/");
  sub->add_option("--threads", opt->threads, "Worker threads [hardware concurrency]");
  sub->callback([opt, action] {
    *action = [opt] {
      if (opt->threads < 0) throw UsageError("--threads must be >= 0");
      if (opt->out_dir.empty()) throw UsageError("--out must name a folder");
      ReproduceOptions o = *opt;
      o.progress = StderrIsTerminal();
      ReproduceSummary s;
      try {
        s = Reproduce(o);
      } catch (const DataFileError& e) {
        throw UsageError(e.what());
      } catch (const std::filesystem::filesystem_error& e) {
        throw UsageError(e.what());
      } catch (const std::runtime_error& e) {
        throw UsageError(e.what());
      }
      fmt::print("{} claims: {} reproduced, {} differ, {} not checkable\n", s.claims, s.reproduced,
                 s.differs, s.not_checkable);
      fmt::print("{} tables, {} plots{} in {:.2f} s\n", s.tables, s.figures,
                 s.plots_failed > 0 ? fmt::format(" ({} not rendered)", s.plots_failed) : "",
                 s.seconds);
      const std::string abs = std::filesystem::absolute(s.out_dir).lexically_normal().string();
      fmt::print("report: {}/report.html\n        {}/report.md\n", abs, abs);
      return 0;
    };
  });
}

}  // namespace obsverify::cli
