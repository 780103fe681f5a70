// JSON and table forms of study results, shared by `study`, `verify` and `reproduce`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "studies/roundoff.h"
#include "studies/runner/study_runner.h"
#include "verify/verdict.h"

namespace obsverify::reports {

nlohmann::json NumberOrNull(double x);
nlohmann::json EnsembleJson(const EnsembleSummary& e);
nlohmann::json FigureAnalysisJson(const FigureAnalysis& a);
// {"study", "title", "where", "runs": [...], "derived": [...]}; each run with its
// configuration, status, metrics, published values and their verdicts by the default rule.
nlohmann::json StudyResultsJson(const StudyResults& s);

// One published cell against its measured value by the default tolerance rule.
Judgement JudgeCell(const PublishedValue& published, std::optional<double> measured);

// Plain-text table of one study for the terminal.
std::string StudyText(const StudyResults& s);

}  // namespace obsverify::reports
