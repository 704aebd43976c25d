#pragma once
// The many-light baseline (issue: "the comparison a user needs"): instead of a shadow ray to
// every light, K rays per shading point to lights drawn in proportion to their unshadowed
// contribution Q(i,P), each weighted by 1 / (K p_i) so that the estimate's mean is exact RRTA.

#include <span>
#include <vector>

#include "core/scene.h"
#include "integrators/shading.h"

namespace lmm {

// selection[i] = (number of the K draws that picked light i) / (K p_i), p_i = Q_i / sum Q (grey
// of Q's diffuse and specular terms, unshadowed): sum_i selection[i] V_i Q_i is then an
// unbiased estimate of sum_i V_i Q_i. The K draws are stratified over the cumulative
// distribution, from the counter-based stream of sp.sample_key. All zero where no light
// contributes. selection.size() must equal lights.size().
void draw_lights(const ShadingPoint& sp, const std::vector<PointLight>& lights, int samples,
                 std::span<double> selection);

}  // namespace lmm
