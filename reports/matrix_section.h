// The [[matrix]] entries of a study (docs/study_format.md, "Matrices"): the relative errors of
// runs against a reference run as one compact table, rows (scheme, solver), columns
// (metric, step h, largest first), each cell coloured on a diverging scale.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "reports/report_document.h"
#include "reports/report_sections.h"
#include "studies/runner/study_runner.h"

namespace obsverify::reports {

struct MatrixColumn {
  std::string metric;
  double h = 0;
};

struct RelativeErrorMatrix {
  std::vector<std::string> rows;  // "STA + sign, euler", in order of first appearance
  std::vector<MatrixColumn> columns;
  // Row-major, rows x columns: run.metric / reference.metric - 1; none where no run of the
  // matrix has that cell, the run or the reference has no value, or the ratio is not finite.
  std::vector<std::optional<double>> values;
  std::vector<std::string> runs;  // parallel to values: the run id of the cell, or empty
};

RelativeErrorMatrix ComputeMatrix(const StudyResults& s, const MatrixSpec& m);

// "+1.2e-03" (two significant digits), "0" when exactly zero, "-" without a value.
std::string MatrixCellText(const std::optional<double>& x);

struct Rgb {
  int r = 0, g = 0, b = 0;
};
// The diverging scale (ColorBrewer RdBu): red above the reference, blue below, |x| on a log
// scale from white at 1e-6 (or less) to the darkest at 1 (or more); 0 is white.
Rgb DivergingColour(double x);
// The cell's inline CSS: its background, grey without a value, and white text where the
// background is dark enough that white reads better than black.
std::string MatrixCellStyle(const std::optional<double>& x);

// The line under a matrix that explains its colours.
extern const char* const kMatrixLegend;

ReportTable MatrixTable(const StudyResults& s, const MatrixSpec& m);

// Adds the study's matrices to the document; a matrix with a `section` goes under a level-3
// heading, shared by consecutive matrices naming the same one.
void MatrixEntries(ReportContext& ctx, const StudyResults& s);

}  // namespace obsverify::reports
