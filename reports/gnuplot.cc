#include "reports/gnuplot.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "reports/process.h"
#include "studies/spec/user_text.h"

namespace obsverify::reports {

bool GnuplotAvailable() {
  static const bool available = FoundInPath("gnuplot");
  return available;
}

std::string GnuplotString(std::string_view text) {
  std::string out = "'";
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (const std::size_t n = ControlCharacterBytes(text, i); n > 0) {
      out += ' ';
      i += n - 1;
    } else {
      out += text[i];
      if (text[i] == '\'') out += '\'';
    }
  }
  return out + "'";
}

std::string RenderPlot(const Plot& plot, const std::string& dir) {
  if (!GnuplotAvailable()) return "gnuplot not found (install gnuplot-nox)";
  std::string script = fmt::format(
      "set terminal svg size {},{} dynamic enhanced font 'Helvetica,12' background rgb "
      "'white'\nset output {}\nset title {} noenhanced\nset xlabel {}\n"
      "set ylabel {}\nset grid\nset key inside right top box opaque noenhanced\n",
      plot.width, plot.height, GnuplotString(plot.file + ".svg"), GnuplotString(plot.title),
      GnuplotString(plot.xlabel), GnuplotString(plot.ylabel));
  if (plot.logx) script += "set logscale x\nset format x '%g'\n";
  if (plot.logy) script += "set logscale y\nset format y '%.0e'\n";
  script += plot.extra + "\nplot ";
  bool any = false;
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const PlotSeries& s = plot.series[i];
    // Relative names: the script runs in `dir`, so it still works after the report folder
    // is moved into place (or anywhere else).
    const std::string data = fmt::format("{}.{}.dat", plot.file, i);
    std::ofstream out(dir + "/" + data);
    std::size_t points = 0;
    for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      if ((plot.logx && s.x[k] <= 0) || (plot.logy && s.y[k] <= 0)) continue;
      out << fmt::format("{:.17g} {:.17g}\n", s.x[k], s.y[k]);
      ++points;
    }
    if (!out) return "cannot write " + data;
    if (points == 0) continue;
    script += fmt::format("{}{} using 1:2 with {} title {}", any ? ", " : "", GnuplotString(data),
                          s.style, GnuplotString(s.title));
    any = true;
  }
  if (!any) return "no data to plot";
  script += "\n";
  const std::string script_file = fmt::format("{}/{}.gp", dir, plot.file);
  {
    std::ofstream out(script_file);
    out << script;
    if (!out) return "cannot write " + script_file;
  }
  // An argument vector and a working directory, never a shell: the folder is user text. The
  // script is named "./<file>.gp" so that gnuplot cannot read it as an option.
  const ProcessResult run =
      RunProcess({"gnuplot", "./" + plot.file + ".gp"}, dir, "", plot.file + ".log");
  if (!run.started) return "gnuplot did not start: " + run.error;
  if (!run.ok())
    return fmt::format("gnuplot failed ({}; see {}/{}.log)", run.error, dir, plot.file);
  return "";
}

}  // namespace obsverify::reports
