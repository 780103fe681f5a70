// obsverify map FILE: the [[map]] entries of a study file (docs/study_format.md, "Maps"), each a
// figure over a grid of two run parameters, as text grids, JSON, or CSV.
#include <fmt/format.h>

#include <memory>
#include <vector>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/roundoff_command.h"
#include "io/atomic_file.h"
#include "reports/map_report.h"
#include "reports/model_sections.h"
#include "studies/job_exchange.h"
#include "studies/model_map.h"
#include "studies/progress.h"
#include "studies/runner/study_runner.h"
#include "studies/spec/study_file.h"

namespace obsverify::cli {

using reports::Csv;
using reports::MapJson;
using reports::MapPointsTable;
using reports::MapText;

namespace {

struct MapArgs;
std::vector<const ModelMapSpec*> SelectedModelMaps(const Study& s, const MapArgs& a);

struct MapArgs {
  std::string file, csv, only;
  int threads = 0;
  bool json = false, no_progress = false;
  WorkLimits limits = {};
};

std::vector<const MapSpec*> Selected(const Study& s, const MapArgs& a) {
  std::vector<const MapSpec*> out;
  for (const MapSpec& m : s.maps)
    if (a.only.empty() || m.id == a.only) out.push_back(&m);
  if (s.maps.empty() && s.model_maps.empty())
    throw UsageError(a.file + ": the study has no [[map]] entries");
  if (out.empty() && SelectedModelMaps(s, a).empty())
    throw UsageError("--map: no [[map]] '" + a.only + "' in " + a.file);
  return out;
}

// Through the atomic writer (docs/cli.md §20): the old file stays whole until the new one is.
void WriteCsv(const std::string& path, const std::string& text) {
  try {
    WriteFileAtomically(path, text);
  } catch (const FileWriteError& e) {
    throw IoError(e.what());
  }
}

// Every selected map is counted before the first is planned: one line with the entry's line.
void CheckLimits(const std::vector<const MapSpec*>& specs, const MapArgs& a) {
  std::string why;
  if (!a.limits.IsValid(&why)) throw UsageError(why);
  for (const MapSpec* spec : specs) {
    MapOptions o = spec->options;
    o.limits = a.limits;
    if (!WithinLimits(MapWork(o), a.limits, &why))
      throw UsageError(a.file + ":" + std::to_string(spec->line) + ": map '" + spec->id +
                       "' needs " + why);
  }
}

// The [[map]] entries of the file on another model (studies/model_map.h), each counted against
// the limits before any runs; the pendulum's maps of the file are unaffected.
std::vector<const ModelMapSpec*> SelectedModelMaps(const Study& s, const MapArgs& a) {
  std::vector<const ModelMapSpec*> out;
  for (const ModelMapSpec& m : s.model_maps)
    if (a.only.empty() || m.id == a.only) out.push_back(&m);
  return out;
}

// One CSV has one header: the pendulum's maps share theirs, a model's maps over the same axes
// share theirs. A selection of maps with different columns is refused before any work, rather
// than writing files the user did not name.
void CheckOneCsvHeader(const std::vector<const MapSpec*>& specs,
                       const std::vector<const ModelMapSpec*>& model_specs, const MapArgs& a) {
  if (a.csv.empty()) return;
  std::vector<std::pair<std::string, std::vector<std::string>>> maps;
  for (const MapSpec* spec : specs) maps.push_back({spec->id, {}});
  for (const ModelMapSpec* spec : model_specs)
    maps.push_back({spec->id, reports::ModelMapCsvHeader(*spec)});
  for (const auto& [id, header] : maps)
    if (header != maps.front().second)
      throw UsageError(fmt::format(
          "--csv: maps '{}' and '{}' of {} have different columns; one CSV holds the "
          "pendulum's maps, or the maps of one model over the same axes: choose with --map",
          maps.front().first, id, a.file));
}

std::vector<MapResult> RunSelectedModelMaps(const std::vector<const ModelMapSpec*>& specs,
                                            const MapArgs& a) {
  if (specs.empty()) return {};
  std::string why;
  for (const ModelMapSpec* spec : specs)
    if (!WithinLimits(ModelMapWork(spec->options), a.limits, &why))
      throw UsageError(a.file + ":" + std::to_string(spec->line) + ": map '" + spec->id +
                       "' needs " + why);
  std::vector<MapResult> out;
  for (const ModelMapSpec* spec : specs) {
    ProgressLine progress = ProgressLine::OnStderr(
        "map " + spec->id, static_cast<long>(ModelMapWork(spec->options).runs),
        !a.no_progress && StderrIsTerminal());
    out.push_back(RunModelMap(spec->options, a.threads, progress.Callback()));
  }
  return out;
}

int RunMaps(const MapArgs& a) {
  if (a.threads < 0) throw UsageError("--threads must be >= 0");
  Study study;
  try {
    study = LoadStudy(a.file);
  } catch (const DataFileError& e) {
    throw UsageError(e.what());
  }
  const std::vector<const MapSpec*> specs = Selected(study, a);
  // A --csv that can never be written (a directory, a FIFO) is refused before the work.
  if (!a.csv.empty() && WritesOutput()) {
    try {
      WriteTarget(a.csv);
    } catch (const FileWriteError& e) {
      throw IoError(e.what());
    }
  }
  const std::vector<const ModelMapSpec*> model_specs = SelectedModelMaps(study, a);
  CheckOneCsvHeader(specs, model_specs, a);
  CheckLimits(specs, a);
  const std::vector<MapResult> model_results = RunSelectedModelMaps(model_specs, a);
  std::vector<MapResult> results;
  for (const MapSpec* spec : specs) {
    MapOptions o = spec->options;
    o.threads = a.threads;
    o.limits = a.limits;
    const MapPlan plan = PlanMap(o);
    ProgressLine progress =
        ProgressLine::OnStderr("map " + spec->id, static_cast<long>(plan.jobs.size()),
                               !a.no_progress && StderrIsTerminal());
    results.push_back(RunMap(o, plan, progress.Callback()));
  }
  // Under mpirun every rank holds every result; rank 0 alone writes (docs/mpi.md §4).
  if (!a.csv.empty() && WritesOutput()) {
    std::vector<std::pair<const MapSpec*, const MapResult*>> rows;
    for (std::size_t i = 0; i < specs.size(); ++i) rows.push_back({specs[i], &results[i]});
    std::vector<std::pair<const ModelMapSpec*, const MapResult*>> model_rows;
    for (std::size_t i = 0; i < model_specs.size(); ++i)
      model_rows.push_back({model_specs[i], &model_results[i]});
    WriteCsv(a.csv,
             Csv(specs.empty() ? reports::ModelMapPointsTable(model_rows) : MapPointsTable(rows)));
  }
  if (a.json) {
    nlohmann::json all = nlohmann::json::array();
    for (std::size_t i = 0; i < specs.size(); ++i)
      all.push_back(MapJson(study.id, *specs[i], results[i]));
    for (std::size_t i = 0; i < model_specs.size(); ++i)
      all.push_back(reports::ModelMapJson(study.id, *model_specs[i], model_results[i]));
    PrintJson({{"maps", all}});
    return 0;
  }
  for (std::size_t i = 0; i < specs.size(); ++i)
    fmt::print("{}{}", i > 0 ? "\n" : "", MapText(*specs[i], results[i]));
  for (std::size_t i = 0; i < model_specs.size(); ++i)
    fmt::print("{}{}", i + specs.size() > 0 ? "\n" : "",
               reports::ModelMapText(*model_specs[i], model_results[i]));
  return 0;
}

}  // namespace

void RegisterMap(CLI::App& app, Action* action) {
  auto args = std::make_shared<MapArgs>();
  CLI::App* sub =
      app.add_subcommand("map", "Run the [[map]] entries of a study file (a figure over a grid)");
  sub->add_option("file", args->file, "Study file (TOML) with [[map]] entries")->required();
  sub->add_option("--map", args->only, "Only the map with this id");
  sub->add_option("--csv", args->csv, "Also write every point as CSV to this file");
  sub->add_option("--threads", args->threads, "Worker threads [hardware concurrency]");
  AddWorkLimitOptions(sub, &args->limits);
  sub->add_flag("--json", args->json, "Print one JSON object instead of text grids");
  sub->add_flag("--no-progress", args->no_progress, "No progress line on stderr");
  sub->callback([args, action] { *action = [args] { return RunMaps(*args); }; });
}

}  // namespace obsverify::cli
