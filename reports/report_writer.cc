#include "reports/report_writer.h"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "reports/report_sections.h"
#include "studies/parallel_for.h"

namespace obsverify::cli {
namespace {

namespace fs = std::filesystem;

void WriteFile(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  if (!out) throw OutputError("cannot write " + p.string());
}

void PrepareDir(const fs::path& out) {
  std::error_code ec;
  if (!fs::exists(out, ec)) return;
  if (!fs::is_directory(out, ec)) throw OutputError(out.string() + " exists and is not a folder");
  const bool ours = fs::exists(out / "report.md", ec) || fs::is_empty(out, ec);
  if (!ours)
    throw OutputError("refusing to replace " + out.string() +
                      ": it is not an obsverify report folder (no report.md)");
}

// Staging folder beside the target, renamed into place when complete.
fs::path MakeStage(const fs::path& out) {
  const fs::path stage =
      out.parent_path() / (out.filename().string() + ".partial-" + std::to_string(getpid()));
  std::error_code ec;
  fs::remove_all(stage, ec);
  fs::create_directories(stage / "tables", ec);
  if (!ec) fs::create_directories(stage / "plots", ec);
  if (ec) throw OutputError("cannot create " + stage.string() + ": " + ec.message());
  return stage;
}

void MoveIntoPlace(const fs::path& stage, const fs::path& out) {
  std::error_code ec;
  fs::remove_all(out, ec);
  if (!out.parent_path().empty()) fs::create_directories(out.parent_path(), ec);
  fs::rename(stage, out, ec);
  if (ec) throw OutputError("cannot move the report into " + out.string() + ": " + ec.message());
}

// The report's sections in order; each renders results computed by the runner.
void BuildDocument(ReportContext& ctx) {
  IntroSection(ctx);
  StudySections(ctx);
  RoundoffSection(ctx);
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
  for (const auto& [name, text] : ctx.json_files) WriteFile(stage / "tables" / name, text);
  // CSV of every table that names one.
  for (const ReportBlock& b : ctx.doc.blocks())
    if (b.kind == ReportBlock::Kind::kTable && !b.table.csv.empty())
      WriteFile(stage / "tables" / b.table.csv, Csv(b.table));
  ReportDocument doc = ctx.doc;
  doc.Paragraph(fmt::format("Computed in {:.2f} s on {} threads.", seconds, threads));
  const std::string title = "obsverify: the paper's tables recomputed";
  WriteFile(stage / "report.md", doc.Markdown(title));
  WriteFile(stage / "report.html", doc.Html(title));
}

}  // namespace

ReproduceSummary Reproduce(const ReproduceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path out = options.out_dir;
  PrepareDir(out);
  RunnerOptions runner{options.threads, options.progress};
  runner.figures = true;
  std::unique_ptr<Verification> v = Verification::Run(options.data_dir, runner);
  CheckSpectrumClaims(*v);

  const fs::path stage = MakeStage(out);
  ReportContext ctx;
  ctx.verification = v.get();
  ctx.studies = ReportOrder(v->study_set());
  ctx.plots_dir = stage / "plots";
  double seconds = 0;
  try {
    BuildDocument(ctx);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    WriteReport(ctx, stage, seconds, ResolveThreads(options.threads));
    MoveIntoPlace(stage, out);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(stage, ec);  // a failed run leaves nothing half-written
    throw;
  }

  const VerificationSummary sum = v->Summary();
  ReproduceSummary r;
  r.out_dir = out.string();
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

}  // namespace obsverify::cli
