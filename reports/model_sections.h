// The entries of a study on another registered model (studies/spec/model_study.h) in the
// `study` command's JSON and text, and in the report: per study a table of its runs (the
// parameters that differ between them, every metric of the model, published values with their
// verdicts), its ladders with the observed orders, and its maps as grids, heatmaps and CSV.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "reports/report_document.h"
#include "studies/runner/study_runner.h"

namespace obsverify::reports {

struct ReportContext;

bool HasModelEntries(const Study& s);

// {"model_runs": [...], "model_ladders": [...], "model_maps": [...]}.
nlohmann::json ModelEntriesJson(const StudyResults& s);

// The study's JSON object with its model entries added (unchanged for a study without any).
void AddModelEntriesJson(const StudyResults& s, nlohmann::json* study);

// One map of another model as JSON ({"study", "id", "model", "x", "y", "metric", "xs", "ys",
// "points", ...}) and as a text grid, for `obsverify map`.
nlohmann::json ModelMapJson(const std::string& study, const ModelMapSpec& spec,
                            const MapResult& map);
std::string ModelMapText(const ModelMapSpec& spec, const MapResult& map);

// The points of maps of another model, one row per point: map, the x axis's name, the y axis's
// name (a row's name, or dt), status (ok or failed), the value under its name
// (ModelMapValueName), reason; numbers to the last bit, an empty cell for no value. Maps share
// a table only if they have the same header (ModelMapCsvHeader).
std::vector<std::string> ModelMapCsvHeader(const ModelMapSpec& spec);
ReportTable ModelMapPointsTable(
    const std::vector<std::pair<const ModelMapSpec*, const MapResult*>>& maps);

// One run of a model with its round-off ensemble, as `study --json` shows a model run, and its
// ensemble as a text table (metric, exact, min, median, max, spread, class), for `roundoff`.
nlohmann::json ModelRunOutcomeJson(const ModelRunSpec& spec, const ModelRunOutcome& outcome);
std::string ModelEnsembleText(const Model& model, const ModelRunOutcome& outcome);

// Plain-text tables of the model entries, for the terminal ("" without any).
std::string ModelEntriesText(const StudyResults& s);

// The model entries of a study inside its own report section: the runs, the ladders, each map
// as a heatmap (plots/map_<study>_<id>.svg), its grid and tables/map_<study>_<id>.csv; and
// tables/<study>_model.json.
void ModelStudyEntries(ReportContext& ctx, const StudyResults& s);

}  // namespace obsverify::reports
