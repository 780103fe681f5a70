// A strip of one figure's round-off ensemble, small enough to sit in a table cell (160 x 18 px):
// one tick per member at its value on a linear axis, the exact run as a black triangle above
// the ticks, the paper's value as an orange line (or an orange arrow at the edge when it lies
// further out), and a <title> with the numbers for a hover. Written directly as SVG, numbers
// only; the one piece of text from a data file (the paper's printed value) is escaped.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace obsverify::reports {

inline constexpr int kStripWidth = 160;
inline constexpr int kStripHeight = 18;

struct Strip {
  std::vector<double> members;  // the completed members' values, in any order
  std::optional<double> exact;  // the exact run
  std::optional<double> paper;  // the paper's value, when it prints one number
  std::string paper_text;       // as printed ("0.02985", "<0.0005"); empty: the paper has none
};

// The axis spans the members and the exact run, and at least kTightSpread (studies/roundoff.h)
// of their magnitude, centred on them. The paper's value widens it when it lies within one
// such span of it; further out it is an arrow at that edge, so that a far-off value does not
// squash the members into one pixel.
struct StripAxis {
  double lo = 0, hi = 0;
  int paper_side = 0;  // -1: arrow at the left edge, +1: at the right, 0: drawn on the axis
};
StripAxis StripRange(const Strip& s);

// The line under a table of strips that explains their marks.
inline constexpr const char* kStripLegend =
    "Strip: a grey tick per member of the round-off ensemble at its value (members on the same "
    "half pixel share a tick, taller the more it holds), on a linear axis over the members and "
    "the exact run (at least 1e-4 of their value wide); black triangle: the exact run; orange "
    "line: the paper's value, or an orange "
    "arrow at the edge where it lies further out than the members' spread. Hover a strip for "
    "its numbers; the modes of every figure are in the CSV.";

// The SVG element (no XML declaration, for inline use in HTML); empty when there is no finite
// value to draw. Members on the same half pixel share one tick, taller the more it holds.
std::string StripSvg(const Strip& s);

}  // namespace obsverify::reports
