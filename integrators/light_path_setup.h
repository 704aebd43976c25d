#pragma once
// What both methods do for `--shadows refracted`: build the light-path finder once per scene and
// report what it found. Formula (3) (RRTA) and formula (4) (LMM preprocessing) both query it.

#include <memory>

#include "core/diagnostics.h"
#include "core/stats.h"
#include "integrators/integrator.h"
#include "integrators/light_paths/light_paths.h"

namespace lmm {

// The solver's options for the scene's refracted-path settings.
LightPathOptions light_path_options(const RefractedPathSettings& settings);

// The finder for refracted mode, or nullptr when the scene has no refracting surface (kt > 0 and
// eta != 1): then refracted mode is straight mode and no path search runs. Records the setup in
// stats' "light_paths" section and warns through the context about meshes refracting facet by
// facet. Refuses (UsageError) wavefronts estimated above the memory limit unless context.force.
std::unique_ptr<LightPathFinder> prepare_light_paths(const Scene& scene, const RayTracer& tracer,
                                                     const IntegratorSettings& settings,
                                                     const IntegratorContext& context,
                                                     Stats& stats);

// The counters of a search (paths per query, solver work, failures by reason) into `section`.
void record_light_path_counters(const LightPathCounters& counters, Stats& section);

// The refracted-path queries of a render cut at the seed budget (LightPathOptions::
// max_seeds_per_query), in LMM's lattice preprocessing and at shading points, as `stats` holds
// them (record_light_path_counters' "truncated_queries").
uint64_t truncated_path_queries(const Stats& stats);

// One warning for all of them: the light through the tubes left unseeded is missing there.
void warn_truncated_path_queries(uint64_t truncated, int max_seeds, const WarningSink& warn);

// Irradiance weight of one path in formula (3) relative to Q' at the path's length and arrival
// direction: the product of kt (paper), times the focusing gain (physical).
inline double path_weight(const LightPath& path, CausticWeight weight) {
  return path.weight(weight);
}

}  // namespace lmm
