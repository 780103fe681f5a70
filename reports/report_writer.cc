#include "reports/report_writer.h"

#include <fmt/format.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "reports/report_sections.h"
#include "studies/parallel_for.h"

namespace obsverify::reports {
namespace {

namespace fs = std::filesystem;

void WriteFile(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  out.close();  // the last flush can fail too (a full disk)
  if (!out) throw OutputError("cannot write " + p.string() + ": " + std::strerror(errno));
}

// The report's sections in order; each renders results computed by the runner.
void BuildDocument(ReportContext& ctx) {
  IntroSection(ctx);
  StudySections(ctx);
  RoundoffSection(ctx);
  DepartureSection(ctx);
  ConvergenceSection(ctx);
  WorkPrecisionSections(ctx);
  FigureSections(ctx);
  SweepPlotSections(ctx);
  MapSections(ctx);
  SpectrumSections(ctx);
  HardwareSection(ctx);
  ClaimsSection(ctx);
}

void WriteReport(const ReportContext& ctx, const fs::path& stage, double seconds, int threads) {
  // CSV of every table that names one; then the files of ctx.json_files, which may replace one.
  for (const ReportBlock& b : ctx.doc.blocks())
    if (b.kind == ReportBlock::Kind::kTable && !b.table.csv.empty())
      WriteFile(stage / "tables" / b.table.csv, Csv(b.table));
  for (const auto& [name, text] : ctx.json_files) WriteFile(stage / "tables" / name, text);
  ReportDocument doc = ctx.doc;
  doc.Paragraph(fmt::format("Computed in {:.2f} s on {} threads.", seconds, threads));
  const std::string title = ReportTitle(*ctx.verification);
  WriteFile(stage / "report.md", doc.Markdown(title));
  WriteFile(stage / "report.html", doc.Html(title));
}

}  // namespace

ReproduceSummary Reproduce(const ReproduceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  // Checked before any work: a folder that may not be replaced is refused untouched.
  ReportFolder folder(options.out_dir);
  RunnerOptions runner{options.threads, options.progress};
  runner.figures = true;
  std::unique_ptr<Verification> v = Verification::Run(options.data_dir, runner);
  CheckSpectrumClaims(*v);

  const fs::path stage = folder.CreateStage();
  ReportContext ctx;
  ctx.verification = v.get();
  ctx.studies = ReportOrder(v->study_set());
  ctx.plots_dir = stage / "plots";
  double seconds = 0;
  try {
    for (const char* sub : {"tables", "plots"}) {
      std::error_code ec;
      if (!fs::create_directory(stage / sub, ec))
        throw OutputError("cannot create " + (stage / sub).string() + ": " + ec.message());
    }
    BuildDocument(ctx);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    WriteReport(ctx, stage, seconds, ResolveThreads(options.threads));
    folder.Commit(stage);
  } catch (...) {
    ReportFolder::Discard(stage);  // a failed run leaves nothing half-written
    throw;
  }

  const VerificationSummary sum = v->Summary();
  ReproduceSummary r;
  r.out_dir = folder.path().string();
  r.tables = ctx.doc.tables();
  r.figures = ctx.doc.figures();
  r.plots_failed = ctx.plots_failed;
  r.claims = sum.total;
  r.reproduced = sum.reproduced;
  r.differs = sum.differs;
  r.not_checkable = sum.not_checkable;
  r.seconds = seconds;
  return r;
}

}  // namespace obsverify::reports
