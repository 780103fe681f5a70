#include "reports/svg_heatmap.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "reports/xml_escape.h"

namespace obsverify::reports {
namespace {

// Viridis at nine evenly spaced points (matplotlib's table), interpolated linearly in RGB.
constexpr std::array<std::array<int, 3>, 9> kViridis = {{{68, 1, 84},
                                                         {71, 45, 123},
                                                         {59, 82, 139},
                                                         {44, 114, 142},
                                                         {33, 145, 140},
                                                         {40, 174, 128},
                                                         {94, 201, 98},
                                                         {173, 220, 48},
                                                         {253, 231, 37}}};
constexpr const char* kMissing = "#d9d9d9";

std::string Color(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double pos = t * (kViridis.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(pos), kViridis.size() - 2);
  const double f = pos - static_cast<double>(i);
  std::array<int, 3> c{};
  for (int k = 0; k < 3; ++k)
    c[k] =
        static_cast<int>(std::lround(kViridis[i][k] + f * (kViridis[i + 1][k] - kViridis[i][k])));
  return fmt::format("#{:02x}{:02x}{:02x}", c[0], c[1], c[2]);
}

std::string Tick(double v) { return fmt::format("{:.4g}", v); }

// The colour scale of the finite values: t(v) in [0, 1].
struct Scale {
  bool log = false;
  double lo = 0, hi = 0;
  bool any = false;
  double T(double v) const {
    const double a = log ? std::log10(v) : v;
    return hi > lo ? (a - lo) / (hi - lo) : 0.5;
  }
  double Value(double t) const {
    const double a = lo + t * (hi - lo);
    return log ? std::pow(10.0, a) : a;
  }
};

Scale MakeScale(const Heatmap& h) {
  Scale s;
  bool positive = true;
  for (double v : h.values)
    if (std::isfinite(v) && !(v > 0)) positive = false;
  s.log = h.log_color && positive;
  for (double v : h.values) {
    if (!std::isfinite(v)) continue;
    const double a = s.log ? std::log10(v) : v;
    s.lo = s.any ? std::min(s.lo, a) : a;
    s.hi = s.any ? std::max(s.hi, a) : a;
    s.any = true;
  }
  return s;
}

// Dark cells get white text.
bool Dark(const std::string& hex) {
  const int r = std::stoi(hex.substr(1, 2), nullptr, 16),
            g = std::stoi(hex.substr(3, 2), nullptr, 16),
            b = std::stoi(hex.substr(5, 2), nullptr, 16);
  return 0.299 * r + 0.587 * g + 0.114 * b < 140;
}

void Text(std::string* out, double x, double y, const std::string& text, const char* anchor,
          int size, const std::string& extra = "") {
  *out += fmt::format(
      "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"{}\" text-anchor=\"{}\"{}>{}</text>\n", x, y,
      size, anchor, extra, XmlEscape(text));
}

// Where things go: cells of cw x ch from (left, top), the legend right of them.
struct Layout {
  int nx = 0, ny = 0;
  bool categorical = false;
  double cw = 0, ch = 0, left = 100, top = 50, plot_w = 0, plot_h = 0, legend_x = 0;
};

Layout MakeLayout(const Heatmap& h) {
  Layout l;
  l.nx = static_cast<int>(h.xticks.size());
  l.ny = static_cast<int>(h.yticks.size());
  l.categorical = !h.category.empty();
  l.cw = std::clamp(600.0 / std::max(l.nx, 1), 12.0, 80.0);
  l.ch = std::clamp(400.0 / std::max(l.ny, 1), 12.0, 50.0);
  l.plot_w = l.cw * l.nx;
  l.plot_h = l.ch * l.ny;
  l.legend_x = l.left + l.plot_w + 30;
  return l;
}

void Cells(std::string* s, const Heatmap& h, const Layout& l, const Scale& scale) {
  const int nx = l.nx, ny = l.ny;
  const double cw = l.cw, ch = l.ch, left = l.left, top = l.top;
  const bool categorical = l.categorical;

  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      const std::size_t k = static_cast<std::size_t>(iy) * nx + ix;
      std::string fill = kMissing;
      if (categorical) {
        const int c = k < h.category.size() ? h.category[k] : -1;
        if (c >= 0 && c < static_cast<int>(h.category_colors.size())) fill = h.category_colors[c];
      } else if (k < h.values.size() && std::isfinite(h.values[k])) {
        fill = Color(scale.T(h.values[k]));
      }
      const double x = left + ix * cw, y = top + (ny - 1 - iy) * ch;
      *s += fmt::format(
          "<rect class=\"cell\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" "
          "fill=\"{}\" stroke=\"white\" stroke-width=\"1\">",
          x, y, cw, ch, fill);
      if (k < h.cell_tooltip.size()) *s += "<title>" + XmlEscape(h.cell_tooltip[k]) + "</title>";
      *s += "</rect>\n";
      if (k < h.cell_text.size() && !h.cell_text[k].empty() && cw >= 36 && ch >= 16)
        Text(s, x + cw / 2, y + ch / 2 + 4, h.cell_text[k], "middle", 10,
             Dark(fill) ? " fill=\"white\"" : "");
    }
  }
}

// The colour bar (or the category swatches) and the swatch of the cells without a value.
void Legend(std::string* s, const Heatmap& h, const Layout& l, const Scale& scale) {
  const int nx = l.nx, ny = l.ny;
  const double top = l.top, plot_h = l.plot_h, legend_x = l.legend_x;
  const bool categorical = l.categorical;

  // Legend.
  Text(s, legend_x, top - 8, h.legend_title, "start", 11);
  double swatch_y = top;
  if (categorical) {
    for (std::size_t c = 0; c < h.category_names.size(); ++c, swatch_y += 20) {
      *s += fmt::format(
          "<rect class=\"swatch\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"14\" height=\"14\" "
          "fill=\"{}\"/>\n",
          legend_x, swatch_y, c < h.category_colors.size() ? h.category_colors[c] : kMissing);
      Text(s, legend_x + 20, swatch_y + 11, h.category_names[c], "start", 11);
    }
  } else if (scale.any) {
    *s += "<defs><linearGradient id=\"scale\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">";
    for (std::size_t i = 0; i < kViridis.size(); ++i) {
      const double t = static_cast<double>(i) / (kViridis.size() - 1);
      *s += fmt::format("<stop offset=\"{:.3f}\" stop-color=\"{}\"/>", t, Color(t));
    }
    *s += "</linearGradient></defs>\n";
    const double bar_h = std::max(plot_h, 100.0);
    *s += fmt::format(
        "<rect class=\"colorbar\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"18\" height=\"{:.1f}\" "
        "fill=\"url(#scale)\"/>\n",
        legend_x, top, bar_h);
    const int ticks = scale.hi > scale.lo ? 5 : 1;
    for (int i = 0; i < ticks; ++i) {
      const double t = ticks == 1 ? 0.5 : static_cast<double>(i) / (ticks - 1);
      Text(s, legend_x + 24, top + bar_h * (1 - t) + 4, Tick(scale.Value(t)), "start", 10);
    }
    if (h.log_color && !scale.log)
      Text(s, legend_x, top + bar_h + 16, "linear: some values <= 0", "start", 10);
    swatch_y = top + bar_h + 24;
  }
  bool missing = false;
  for (std::size_t k = 0; k < static_cast<std::size_t>(nx) * ny; ++k)
    missing |= categorical ? (k >= h.category.size() || h.category[k] < 0)
                           : (k >= h.values.size() || !std::isfinite(h.values[k]));
  if (missing) {
    *s += fmt::format(
        "<rect class=\"swatch\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"14\" height=\"14\" "
        "fill=\"{}\"/>\n",
        legend_x, swatch_y, kMissing);
    Text(s, legend_x + 20, swatch_y + 11, h.missing_label, "start", 11);
  }
}

}  // namespace

std::string HeatmapSvg(const Heatmap& h) {
  const Layout l = MakeLayout(h);
  const double width = l.legend_x + 190, height = l.top + l.plot_h + 80;
  const Scale scale = MakeScale(h);
  std::string s = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" "
      "viewBox=\"0 0 {0:.0f} {1:.0f}\" font-family=\"sans-serif\">\n"
      "<rect x=\"0\" y=\"0\" width=\"{0:.0f}\" height=\"{1:.0f}\" fill=\"white\"/>\n",
      width, height);
  Text(&s, l.left + l.plot_w / 2, 28, h.title, "middle", 15);
  Cells(&s, h, l, scale);
  // Axes: a tick label per column and per row.
  for (int ix = 0; ix < l.nx; ++ix)
    Text(&s, l.left + (ix + 0.5) * l.cw, l.top + l.plot_h + 16, h.xticks[ix], "middle", 10);
  for (int iy = 0; iy < l.ny; ++iy)
    Text(&s, l.left - 6, l.top + (l.ny - 1 - iy + 0.5) * l.ch + 4, h.yticks[iy], "end", 10);
  Text(&s, l.left + l.plot_w / 2, l.top + l.plot_h + 40, h.xlabel, "middle", 12);
  Text(&s, 18, l.top + l.plot_h / 2, h.ylabel, "middle", 12,
       fmt::format(" transform=\"rotate(-90 18 {:.1f})\"", l.top + l.plot_h / 2));
  Legend(&s, h, l, scale);
  s += "</svg>\n";
  return s;
}

}  // namespace obsverify::reports
