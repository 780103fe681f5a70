// Plots through gnuplot (Debian gnuplot-nox, svg terminal). A plot is data files plus a script;
// gnuplot runs once per plot. Missing gnuplot is not an error of the report: the plot is then
// listed as not rendered, with the reason.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace obsverify::reports {

// Titles, labels and the file name are text: RenderPlot quotes them (GnuplotString). `style`
// and `extra` are gnuplot commands, so they are built from the program's own literals only; a
// user string in them goes through GnuplotString.
struct PlotSeries {
  std::string title;
  std::vector<double> x, y;
  std::string style = "lines";  // gnuplot "with" clause
};

struct Plot {
  std::string file;  // base name, e.g. "convergence_ise" -> plots/convergence_ise.svg
  std::string title, xlabel, ylabel;
  bool logx = false, logy = false;
  std::vector<PlotSeries> series;
  std::string extra;  // extra gnuplot commands (set key ..., reference lines)
  int width = 900, height = 420;
};

bool GnuplotAvailable();

// `text` as a gnuplot string constant that gnuplot cannot interpret: single quotes, in which it
// expands no backquote, no @macro and no backslash escape, with ' doubled and every control
// character (a newline would end the command) replaced by a space.
std::string GnuplotString(std::string_view text);

// Writes dir/<file>.dat* and renders dir/<file>.svg; returns "" or the reason it failed.
std::string RenderPlot(const Plot& plot, const std::string& dir);

}  // namespace obsverify::reports
