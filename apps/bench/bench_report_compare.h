#pragma once
// The report's comparison sections (bench_comparisons.cpp's sweeps): per configuration, the
// frontier of error against time of LMM over (h, kl) and of RRTA with sampled lights over K
// against exact RRTA, the equal-time and equal-error tables, the crossover map of LMM's speed-up
// over lights x triangles, and the frames of an orbit from one cached light mesh.

#include <string>
#include <vector>

#include "apps/bench/bench_report.h"

namespace lmm {

struct ComparisonPage {
  std::string answers;   // lines for "The answers" ("- ...\n")
  std::string sections;  // the sections themselves
};

ComparisonPage comparison_sections(const std::vector<BenchRow>& rows, const ReportOptions& o,
                                   ReportResult& result);

}  // namespace lmm
