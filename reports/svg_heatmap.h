// A heatmap written directly as SVG (no gnuplot, so it is always rendered and byte for byte the
// same on every machine): one rectangle per cell, coloured by value on a linear or log scale
// (viridis) or by category, tick labels per row and column, a legend, and text escaped.
#pragma once

#include <string>
#include <vector>

namespace obsverify::reports {

struct Heatmap {
  std::string title, xlabel, ylabel;
  std::string legend_title;         // above the colour bar or the categories
  std::vector<std::string> xticks;  // one per column, left to right
  std::vector<std::string> yticks;  // one per row, bottom to top
  // Continuous: one value per cell, row-major (row iy * columns + ix, row 0 at the bottom);
  // NaN marks a cell without a value (a failed point).
  std::vector<double> values;
  bool log_color = false;  // log10 scale; falls back to linear when a value is <= 0
  // Categorical when non-empty: one index into category_names per cell, -1 for no value.
  std::vector<int> category;
  std::vector<std::string> category_names, category_colors;
  std::vector<std::string> cell_text;     // optional, one per cell, drawn inside it
  std::vector<std::string> cell_tooltip;  // optional, one per cell (<title>)
  std::string missing_label = "failed (no value)";
};

// The SVG document; every cell is a <rect class="cell">.
std::string HeatmapSvg(const Heatmap& h);

}  // namespace obsverify::reports
