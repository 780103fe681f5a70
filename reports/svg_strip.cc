#include "reports/svg_strip.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "reports/xml_escape.h"
#include "studies/roundoff.h"

namespace obsverify::reports {
namespace {

// The axis runs between these x; the margins hold the exact run's triangle and the arrows.
constexpr double kLeft = 6, kRight = kStripWidth - 6;
constexpr double kBaseline = 17;
constexpr const char* kPaperColour = "#e66101";

// Half pixels: finer than a screen shows, coarse enough to keep the markup short.
double HalfPixel(double x) { return std::round(2 * x) / 2; }

std::vector<double> Finite(const std::vector<double>& v) {
  std::vector<double> out;
  for (double x : v)
    if (std::isfinite(x)) out.push_back(x);
  return out;
}

std::string Title(const Strip& s, const std::vector<double>& members) {
  std::string t;
  if (!members.empty()) {
    const auto [lo, hi] = std::minmax_element(members.begin(), members.end());
    t = fmt::format("{} members: {:.6g} .. {:.6g}", members.size(), *lo, *hi);
  }
  if (s.exact && std::isfinite(*s.exact))
    t += fmt::format("{}exact run {:.6g}", t.empty() ? "" : "; ", *s.exact);
  if (!s.paper_text.empty()) t += (t.empty() ? "paper " : "; paper ") + s.paper_text;
  return XmlEscape(t);
}

}  // namespace

StripAxis StripRange(const Strip& s) {
  std::vector<double> v = Finite(s.members);
  if (s.exact && std::isfinite(*s.exact)) v.push_back(*s.exact);
  StripAxis a;
  if (v.empty()) {
    if (s.paper && std::isfinite(*s.paper)) a.lo = a.hi = *s.paper;
    return a;
  }
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  a.lo = *lo;
  a.hi = *hi;
  // No narrower than a tight mode of the classification, so that a robust ensemble is a
  // clump in the middle rather than its last digits spread over the strip.
  const double least = kTightSpread * std::max(std::abs(a.lo), std::abs(a.hi));
  if (a.hi - a.lo < least) {
    const double mid = a.lo / 2 + a.hi / 2;
    a.lo = mid - least / 2;
    a.hi = mid + least / 2;
  }
  if (!s.paper || !std::isfinite(*s.paper)) return a;
  const double p = *s.paper, span = a.hi - a.lo;
  if (p < a.lo - span) {
    a.paper_side = -1;
  } else if (p > a.hi + span) {
    a.paper_side = 1;
  } else {
    a.lo = std::min(a.lo, p);
    a.hi = std::max(a.hi, p);
  }
  return a;
}

std::string StripSvg(const Strip& s) {
  const std::vector<double> members = Finite(s.members);
  const bool exact = s.exact && std::isfinite(*s.exact);
  const bool paper = s.paper && std::isfinite(*s.paper);
  if (members.empty() && !exact && !paper) return "";
  const StripAxis a = StripRange(s);
  const auto x_of = [&](double v) {
    if (!(a.hi > a.lo)) return HalfPixel((kLeft + kRight) / 2);
    return HalfPixel(kLeft + (v - a.lo) / (a.hi - a.lo) * (kRight - kLeft));
  };
  std::string svg = fmt::format(
      "<svg class=\"strip\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "role=\"img\"><title>{2}</title><path d=\"M{3:g} {4:g}H{5:g}\" stroke=\"#bbb\"/>",
      kStripWidth, kStripHeight, Title(s, members), kLeft, kBaseline + 0.5, kRight);
  std::map<double, int> ticks;  // x -> members on it
  for (double v : members) ++ticks[x_of(v)];
  if (!ticks.empty()) {
    const double n = std::max<double>(static_cast<double>(members.size()), 2);
    svg += "<path class=\"members\" fill=\"none\" stroke=\"#444\" d=\"";
    for (const auto& [x, count] : ticks) {
      const double h = HalfPixel(4 + 8 * std::log(count) / std::log(n));
      svg += fmt::format("M{:g} {:g}v{:g}", x, kBaseline - h, h);
    }
    svg += "\"/>";
  }
  if (exact)
    svg += fmt::format("<path class=\"exact\" d=\"M{:g} 0h6l-3 4z\"/>", x_of(*s.exact) - 3);
  if (paper && a.paper_side == 0)
    svg +=
        fmt::format("<path class=\"paper\" stroke=\"{}\" stroke-width=\"1.5\" d=\"M{:g} 0v{}\"/>",
                    kPaperColour, x_of(*s.paper), kStripHeight);
  else if (paper)
    svg += fmt::format("<path class=\"paper-arrow\" fill=\"{}\" d=\"M{} 9l{}-4v8z\"/>",
                       kPaperColour, a.paper_side < 0 ? 0 : kStripWidth, a.paper_side < 0 ? 6 : -6);
  return svg + "</svg>";
}

}  // namespace obsverify::reports
