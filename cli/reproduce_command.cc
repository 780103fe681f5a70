// obsverify reproduce [--out DIR]: the whole report (reports/report_writer.h).
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/data_dir.h"
#include "reports/report_writer.h"
#include "studies/runner/study_runner.h"
#include "studies/spec/toml_reader.h"

namespace obsverify::cli {

using reports::OutputError;
using reports::Reproduce;
using reports::ReproduceOptions;
using reports::ReproduceSummary;

namespace {

std::string Absolute(const std::string& dir) {
  return std::filesystem::absolute(dir).lexically_normal().string();
}

void PrintSummaryJson(const ReproduceSummary& s) {
  const std::string abs = Absolute(s.out_dir);
  PrintJson({{"out", abs},
             {"report_html", abs + "/report.html"},
             {"report_md", abs + "/report.md"},
             {"tables", s.tables},
             {"plots", s.figures},
             {"plots_not_rendered", s.plots_failed},
             {"claims", s.claims},
             {"reproduced", s.reproduced},
             {"differs", s.differs},
             {"not_checkable", s.not_checkable},
             {"seconds", s.seconds}});
}

void PrintSummary(const ReproduceSummary& s) {
  const std::string abs = Absolute(s.out_dir);
  fmt::print("{} claims: {} reproduced, {} differ, {} not checkable\n", s.claims, s.reproduced,
             s.differs, s.not_checkable);
  fmt::print("{} tables, {} plots{} in {:.2f} s\n", s.tables, s.figures,
             s.plots_failed > 0 ? fmt::format(" ({} not rendered)", s.plots_failed) : "",
             s.seconds);
  fmt::print("report: {}/report.html\n        {}/report.md\n", abs, abs);
}

}  // namespace

void RegisterReproduce(CLI::App& app, Action* action) {
  auto opt = std::make_shared<ReproduceOptions>();
  auto json = std::make_shared<bool>(false);
  auto no_progress = std::make_shared<bool>(false);
  opt->data_dir = DefaultDataDir();
  CLI::App* sub =
      app.add_subcommand("reproduce", "Recompute the paper's tables beside the published values");
  sub->add_option("--out", opt->out_dir, "Report folder [reports/out]");
  sub->add_option("--data", opt->data_dir, "Folder with claims.toml and studies/");
  sub->add_option("--threads", opt->threads, "Worker threads [hardware concurrency]");
  sub->add_flag("--json", *json, "Print one JSON object (where the report is, what it holds)");
  sub->add_flag("--no-progress", *no_progress, "No progress line on stderr");
  sub->callback([opt, json, no_progress, action] {
    *action = [opt, json, no_progress] {
      if (opt->threads < 0) throw UsageError("--threads must be >= 0");
      if (opt->out_dir.empty()) throw UsageError("--out must name a folder");
      ReproduceOptions o = *opt;
      o.progress = !*no_progress && StderrIsTerminal();
      ReproduceSummary s;
      try {
        s = Reproduce(o);
      } catch (const DataFileError& e) {
        throw UsageError(e.what());
      } catch (const OutputError& e) {
        // Not bad input: the data were fine, the report could not be written (docs/cli.md 6.2).
        std::cerr << "obsverify: error: " << e.what() << '\n';
        return 1;
      }
      if (*json) {
        PrintSummaryJson(s);
      } else {
        PrintSummary(s);
      }
      return 0;
    };
  });
}

}  // namespace obsverify::cli
