// Table cells shared by the report's section files (report_sections.cc, ladder_sections.cc,
// figure_sections.cc).
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <string>

#include "verify/verdict.h"

namespace obsverify::reports {

inline std::string Num(double x) {
  if (!std::isfinite(x)) return "-";
  return fmt::format("{:.5g}", x);
}
inline std::string Num(const std::optional<double>& x) { return x ? Num(*x) : "-"; }
inline std::string VerdictCell(const Judgement& j) {
  std::string v(VerdictName(j.verdict));
  if (j.verdict == Verdict::kDiffers && j.ratio) v += fmt::format(" (x{:.3g})", *j.ratio);
  return v;
}

}  // namespace obsverify::reports
