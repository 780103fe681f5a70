#include "reports/matrix_section.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <functional>

namespace obsverify::reports {
namespace {

// The names the study files and the report use for the schemes (the row labels).
std::string SchemeTitle(Scheme s) {
  switch (s) {
    case Scheme::kIi:
      return "I&I";
    case Scheme::kStaSign:
      return "STA + sign";
    case Scheme::kStaBoundaryLayer:
      return "STA + b.l.";
    case Scheme::kStaImplicit:
      return "implicit STA";
  }
  return "?";
}

std::string MetricTitle(const std::string& m) {
  if (m == "ise" || m == "itae" || m == "isc") {
    std::string up = m;
    for (char& c : up) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return up;
  }
  return m;
}

std::size_t RunIndex(const Study& st, const std::string& id) {
  return static_cast<std::size_t>(st.FindRun(id) - st.runs.data());  // the parser checked it
}

template <class T>
std::size_t IndexOf(std::vector<T>& v, const T& x) {
  const auto it = std::find(v.begin(), v.end(), x);
  if (it != v.end()) return static_cast<std::size_t>(it - v.begin());
  v.push_back(x);
  return v.size() - 1;
}

// ColorBrewer RdBu from its light end: white, then five steps to the darkest. Every channel
// falls from one stop to the next, so the lightness falls monotonically with |x|.
constexpr std::array<Rgb, 6> kReds{{{255, 255, 255},
                                    {253, 219, 199},
                                    {244, 165, 130},
                                    {214, 96, 77},
                                    {178, 24, 43},
                                    {103, 0, 31}}};
constexpr std::array<Rgb, 6> kBlues{{{255, 255, 255},
                                     {209, 229, 240},
                                     {146, 197, 222},
                                     {67, 147, 195},
                                     {33, 102, 172},
                                     {5, 48, 97}}};
constexpr double kWhiteBelow = 1e-6;  // |x| at or below: white
constexpr double kFullAt = 1;         // |x| at or above: the darkest colour

double Linear(int channel) {
  const double c = channel / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// WCAG relative luminance.
double Luminance(const Rgb& c) {
  return 0.2126 * Linear(c.r) + 0.7152 * Linear(c.g) + 0.0722 * Linear(c.b);
}

}  // namespace

const char* const kMatrixLegend =
    "Colour: the relative error x on a log scale of |x|, white at 1e-06 or less, darkest at 1 or "
    "more; red where the run is above the reference, blue where below; 0: exactly the "
    "reference's value; - (grey): no such run, or no value.";

RelativeErrorMatrix ComputeMatrix(const StudyResults& s, const MatrixSpec& m) {
  const Study& st = *s.study;
  RelativeErrorMatrix x;
  std::vector<double> hs;
  std::vector<std::size_t> row_of;
  for (const std::string& id : m.runs) {
    const StudyRun& run = *st.FindRun(id);
    row_of.push_back(
        IndexOf(x.rows, SchemeTitle(run.config.scheme) + ", " + std::string(run.options.solver)));
    IndexOf(hs, run.options.dt);
  }
  std::sort(hs.begin(), hs.end(), std::greater<>());
  for (const std::string& metric : m.metrics)
    for (double h : hs) x.columns.push_back({metric, h});
  const std::size_t cols = x.columns.size();
  x.values.assign(x.rows.size() * cols, std::nullopt);
  x.runs.assign(x.rows.size() * cols, "");
  const RunOutcome& ref = s.runs[RunIndex(st, m.reference)];
  for (std::size_t i = 0; i < m.runs.size(); ++i) {
    const std::size_t r = RunIndex(st, m.runs[i]);
    const std::size_t h = static_cast<std::size_t>(
        std::find(hs.begin(), hs.end(), st.runs[r].options.dt) - hs.begin());
    for (std::size_t k = 0; k < m.metrics.size(); ++k) {
      const std::size_t cell = row_of[i] * cols + k * hs.size() + h;
      x.runs[cell] = m.runs[i];
      const auto a = s.runs[r].Metric(m.metrics[k], nullptr);
      const auto b = ref.Metric(m.metrics[k], nullptr);
      if (!a || !b) continue;
      const double v = *a / *b - 1;
      if (std::isfinite(v)) x.values[cell] = v;
    }
  }
  return x;
}

std::string MatrixCellText(const std::optional<double>& x) {
  if (!x) return "-";
  if (*x == 0) return "0";
  return fmt::format("{:+.1e}", *x);
}

Rgb DivergingColour(double x) {
  if (!std::isfinite(x) || x == 0) return kReds[0];
  const std::array<Rgb, 6>& ramp = x > 0 ? kReds : kBlues;
  const double lo = std::log10(kWhiteBelow), hi = std::log10(kFullAt);
  const double t = std::clamp((std::log10(std::abs(x)) - lo) / (hi - lo), 0.0, 1.0);
  const double pos = t * static_cast<double>(ramp.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(pos), ramp.size() - 2);
  const double f = pos - static_cast<double>(i);
  const auto mix = [&](int a, int b) { return static_cast<int>(std::lround(a + f * (b - a))); };
  return {mix(ramp[i].r, ramp[i + 1].r), mix(ramp[i].g, ramp[i + 1].g),
          mix(ramp[i].b, ramp[i + 1].b)};
}

std::string MatrixCellStyle(const std::optional<double>& x) {
  if (!x) return "background:#cccccc";
  const Rgb c = DivergingColour(*x);
  // White text where it contrasts more than black (WCAG contrast ratios).
  const double l = Luminance(c);
  const bool white = (1.05 / (l + 0.05)) > ((l + 0.05) / 0.05);
  // A number is not broken at its exponent's '-'.
  return fmt::format("background:#{:02x}{:02x}{:02x};white-space:nowrap{}", c.r, c.g, c.b,
                     white ? ";color:#fff" : "");
}

ReportTable MatrixTable(const StudyResults& s, const MatrixSpec& m) {
  const RelativeErrorMatrix x = ComputeMatrix(s, m);
  ReportTable t;
  t.caption =
      m.title.empty() ? "Relative error against " + s.study->FindRun(m.reference)->label : m.title;
  t.csv = m.id + ".csv";
  t.legend = kMatrixLegend;
  t.header = {"scheme, solver"};
  for (const MatrixColumn& c : x.columns)
    t.header.push_back(fmt::format("{}, h = {:g}", MetricTitle(c.metric), c.h));
  const std::size_t cols = x.columns.size();
  for (std::size_t r = 0; r < x.rows.size(); ++r) {
    std::vector<std::string> row{x.rows[r]};
    ReportRowMeta meta;
    for (std::size_t c = 0; c < cols; ++c) {
      const std::optional<double>& v = x.values[r * cols + c];
      row.push_back(MatrixCellText(v));
      meta.styles.push_back({static_cast<int>(c + 1), MatrixCellStyle(v)});
    }
    t.rows.push_back(std::move(row));
    t.meta.push_back(std::move(meta));
  }
  return t;
}

void MatrixEntries(ReportContext& ctx, const StudyResults& s) {
  std::string section;
  for (const MatrixSpec& m : s.study->matrices) {
    if (!m.section.empty() && m.section != section) ctx.doc.Heading(3, m.section);
    section = m.section;
    ctx.doc.Table(MatrixTable(s, m));
  }
}

}  // namespace obsverify::reports
