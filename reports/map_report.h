// The forms of a parameter map (studies/map.h): JSON, CSV (one row per point), a text grid for
// the terminal, and its SVG heatmaps (reports/svg_heatmap.h). Shared by `obsverify map` and the
// report's map section, so both say the same.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "reports/report_document.h"
#include "reports/svg_heatmap.h"
#include "studies/map.h"
#include "studies/spec/map_spec.h"

namespace obsverify::reports {

// {"id", "label", "study", "x": {"key", "values"}, "y", "metric", "value", "points", "ran",
//  "reason", "simulations", "failed", "grid": [{"x", "y", "ok", "reason", "exact", "generic",
//  "class", "ensemble"}, ...]}; a failed point has null values and its reason.
nlohmann::json MapJson(const std::string& study, const MapSpec& spec, const MapResult& r);

// One row per point: map, x_key, x, y_key, y, status, exact, generic, class, members,
// failed_members, modes, reason (numbers to the last bit; empty cells for no value).
ReportTable MapPointsTable(const std::vector<std::pair<const MapSpec*, const MapResult*>>& maps);

// The heatmaps of a map: the exact values (points exact or both), the generic values (points
// ensemble or both) and the classes (with ensembles), each with its file suffix.
std::vector<std::pair<std::string, Heatmap>> MapHeatmaps(const MapSpec& spec, const MapResult& r);

// The map as text grids (rows y from the top, columns x) and the failed points with reasons.
std::string MapText(const MapSpec& spec, const MapResult& r);

}  // namespace obsverify::reports
