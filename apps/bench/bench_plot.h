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
};

// Draws series as lines with points into out_dir/plots/NAME.{svg,png}; `extra` is gnuplot text
// inserted before the plot command. On failure adds a warning to result and returns false.
bool plot(const ReportOptions& o, const std::string& name, const std::string& xlabel,
          const std::string& ylabel, bool log_x, bool log_y, const std::vector<Series>& series,
          const std::string& extra, ReportResult& result);

}  // namespace lmm
