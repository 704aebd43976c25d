#pragma once
// The report's plots: gnuplot (Debian's gnuplot-nox) draws each as SVG and PNG from a script
// that stays in plots/NAME.gp beside them, so that a reader can re-plot it.

#include <string>
#include <utility>
#include <vector>

#include "apps/bench/bench_report.h"

namespace lmm {

struct Series {
  std::string title;
  std::vector<std::pair<double, double>> points;
  bool points_only = false;  // unjoined points (a frontier's settings), not a line
};

// Side by side plots sharing the x axis (log-log): one multiplot, one SVG and one PNG.
struct Panel {
  std::string title, ylabel;
  std::vector<Series> series;
  std::string extra;  // gnuplot text before this panel's plot command (arrows, labels)
};
bool plot_panels(const ReportOptions& o, const std::string& name, const std::string& xlabel,
                 const std::vector<Panel>& panels, ReportResult& result);

// Runs a gnuplot script: `setup`, then `commands` once for the SVG and once for the PNG of
// out_dir/plots/NAME. The script stays beside them; a failure is a warning in result.
bool draw_gnuplot(const ReportOptions& o, const std::string& name, const std::string& setup,
                  const std::string& commands, std::pair<int, int> size, ReportResult& result);

// Draws series as lines with points into out_dir/plots/NAME.{svg,png}; `extra` is gnuplot text
// inserted before the plot command. On failure adds a warning to result and returns false.
bool plot(const ReportOptions& o, const std::string& name, const std::string& xlabel,
          const std::string& ylabel, bool log_x, bool log_y, const std::vector<Series>& series,
          const std::string& extra, ReportResult& result);

}  // namespace lmm
