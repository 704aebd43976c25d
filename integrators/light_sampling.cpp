#include "integrators/light_sampling.h"

#include <algorithm>

#include "core/error.h"
#include "core/random.h"

namespace lmm {

void draw_lights(const ShadingPoint& sp, const std::vector<PointLight>& lights, int samples,
                 std::span<double> selection) {
  if (selection.size() != lights.size() || samples < 1)
    throw Error("internal: draw_lights needs one selection entry per light and samples >= 1");
  std::fill(selection.begin(), selection.end(), 0.0);
  thread_local std::vector<double> cumulative;
  cumulative.resize(lights.size());
  double total = 0.0;
  for (size_t i = 0; i < lights.size(); ++i) {
    const Vec3 to_light = lights[i].position - sp.surface.position;
    const double distance = length(to_light);
    if (dot(to_light, sp.normal) > 0.0 && distance > 0.0) {
      const Rgb q = local_illumination(sp, lights[i], to_light / distance, distance);
      const double grey = (q.r + q.g + q.b) / 3.0;
      if (grey > 0.0 && std::isfinite(grey)) total += grey;
    }
    cumulative[i] = total;
  }
  if (!(total > 0.0)) return;
  for (int k = 0; k < samples; ++k) {
    // Stratum k of [0, total): each draw's u is uniform in its stratum, and the strata cover the
    // distribution once, so the weighted sum stays unbiased.
    const double u = (k + uniform01(sp.sample_key, uint64_t(k))) / samples * total;
    const size_t i =
        size_t(std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin());
    const size_t light = std::min(i, lights.size() - 1);
    const double p = (cumulative[light] - (light > 0 ? cumulative[light - 1] : 0.0)) / total;
    if (p > 0.0) selection[light] += 1.0 / (samples * p);
  }
}

}  // namespace lmm
