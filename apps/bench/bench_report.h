#pragma once
// `lmm report`: bench rows (bench_runner.h) into a Markdown page (and its HTML form with an
// image viewer, report_html.h) with the answers in numbers
// (crossover light count, speed-ups, fitted growth exponents, LMM's error per setting, the two
// targets), a table per sweep, plots drawn by gnuplot (Debian's gnuplot-nox) as SVG and PNG,
// and the bench's contact sheets (bench_sheets.h).

#include <optional>
#include <string>
#include <vector>

#include "apps/bench/bench_info.h"
#include "apps/bench/bench_runner.h"

namespace lmm {

struct ReportOptions {
  std::string out_dir = "out/report";    // README.md and plots/ go here
  std::string source;                    // what produced the rows (quoted in the page)
  std::string gnuplot = "gnuplot";       // the program (name or path, run without a shell, given
                                         // plots/NAME.gp); plots are skipped if it cannot run
  std::vector<BenchLimit> limits;        // raw Embree rates (the "limit" section), if measured
  std::string sheets_dir;                // the bench's sheets/ folder; copied into out_dir/sheets
  std::optional<BenchInfo> info;         // the bench's machine and build, where it recorded them
  std::string images_dir;                // the bench's images/ folder: the HTML page's viewer
};

struct ReportResult {
  std::string markdown;             // path of the page
  std::string html;                 // path of its HTML form with the image viewer (index.html)
  std::vector<std::string> plots;   // paths of the SVG and PNG files written
  std::vector<std::string> sheets;  // paths of the contact sheets copied beside the page
  std::vector<std::string> warnings;
};

ReportResult write_report(const std::vector<BenchRow>& rows, const ReportOptions& options);

// Least-squares slope of log(y) against log(x) over points with x, y > 0: the exponent a of
// y ~ x^a. NaN with fewer than two such points.
double fitted_exponent(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace lmm
