// The sections of the report, one function each. They render results that studies/runner and
// verify/ computed (a Verification run with RunnerOptions::figures); nothing here simulates.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "reports/claim_links.h"
#include "reports/gnuplot.h"
#include "reports/report_document.h"
#include "verify/verifier.h"

namespace obsverify::reports {

struct ReportContext {
  const Verification* verification = nullptr;
  std::vector<const StudyResults*> studies;  // in report order (ReportOrder)
  std::filesystem::path plots_dir;           // RenderPlot's folder
  ReportDocument doc;
  int plots_failed = 0;
  std::string section;  // the last section heading of the figure entries
  // The studies given a section, with their headings' anchors (the claims' links back).
  std::vector<StudyAnchor> study_anchors;
  // Files for tables/, name -> text: the JSON files, and a CSV that keeps more columns than its
  // table on the page (written after the tables' CSVs, so it replaces that table's).
  std::vector<std::pair<std::string, std::string>> json_files;
};

// Studies with an `order` first (by it), then the others in load order.
std::vector<const StudyResults*> ReportOrder(const StudySet& set);

// Every claim a [[spectrum]] names exists; throws DataFileError naming the file otherwise.
void CheckSpectrumClaims(const Verification& v);

// Renders `plot` and adds it as a figure, or says in a paragraph why it is not rendered.
void AddPlot(ReportContext& ctx, const Plot& plot, const std::string& caption);

// True when the claims file sets no title: the report is the paper's, with its title, its
// notes on the I&I and STA figures and its hardware section. A titled claims file is a
// project of its own, reported under its title and description without them.
bool IsPaperReport(const Verification& v);
// "obsverify: the paper's tables recomputed", or "obsverify: <title>" for a titled project.
std::string ReportTitle(const Verification& v);

void IntroSection(ReportContext& ctx);
void StudySections(ReportContext& ctx);
void RoundoffSection(ReportContext& ctx);
// "When round-off strikes" (reports/departure_section.cc): the departure sweeps, the
// chattering power and the explain groups.
void DepartureSection(ReportContext& ctx);
void ConvergenceSection(ReportContext& ctx);
void WorkPrecisionSections(ReportContext& ctx);
void FigureSections(ReportContext& ctx);
// The [[sweep_plot]] entries: a metric of runs against a run parameter.
void SweepPlotSections(ReportContext& ctx);
void SpectrumSections(ReportContext& ctx);
// The [[map]] entries (reports/map_sections.cc): heatmaps, a grid table, CSV and JSON.
void MapSections(ReportContext& ctx);
void HardwareSection(ReportContext& ctx);
void ClaimsSection(ReportContext& ctx);

}  // namespace obsverify::reports
