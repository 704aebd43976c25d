#include "integrators/light_path_setup.h"

#include <string>

#include "integrators/resource_limits.h"

namespace lmm {

LightPathOptions light_path_options(const RefractedPathSettings& settings) {
  LightPathOptions options;
  options.max_crossings = settings.max_crossings;
  options.wavefront_resolution = settings.path_grid;
  options.exact_spheres = settings.exact_spheres;
  options.max_seeds_per_query = settings.max_seeds;
  return options;
}

std::unique_ptr<LightPathFinder> prepare_light_paths(const Scene& scene, const RayTracer& tracer,
                                                     const IntegratorSettings& settings,
                                                     const IntegratorContext& context,
                                                     Stats& stats) {
  check_wavefront_estimate(estimate_wavefront_bytes(scene, settings.paths), settings.paths.path_grid,
                           context.force);
  const WarningSink& warn = context.warn;
  auto finder = std::make_unique<LightPathFinder>(scene, tracer, light_path_options(settings.paths),
                                                  context.progress);
  Stats& section = stats.section("light_paths");
  section.set("caustic_weight", std::string(to_string(settings.caustic_weight)));
  section.set("refractors", finder->refractor_count());
  if (!finder->bends_light()) {
    section.set("search", "none: no surface refracts (kt > 0 and eta != 1)");
    return nullptr;
  }
  const LightPathOptions& o = finder->options();
  section.set("max_crossings", o.max_crossings);
  section.set("exact_spheres", o.exact_spheres);
  section.set("wavefront_resolution", o.wavefront_resolution);
  section.set("max_seeds_per_query", finder->seed_budget());
  section.set("wavefronts", finder->wavefront_count());
  section.set("wavefront_rays", finder->wavefront_rays());
  section.set("wavefront_bytes", finder->wavefront_bytes());
  section.set("wavefront_build_s", finder->build_seconds());
  for (const std::string& name : finder->faceted_refractors())
    lmm::warn(warn, "mesh '" + name + "' has no vertex normals: it refracts facet by facet");
  return finder;
}

void record_light_path_counters(const LightPathCounters& c, Stats& section) {
  section.set("queries", c.queries);
  Stats& histogram = section.section("paths_per_query");
  histogram.set("0", c.paths_histogram[0]);
  histogram.set("1", c.paths_histogram[1]);
  histogram.set("2", c.paths_histogram[2]);
  histogram.set("3+", c.paths_histogram[3]);
  section.set("straight_paths", c.straight_paths);
  section.set("exact_sphere_paths", c.exact_sphere_paths);
  section.set("wavefront_paths", c.wavefront_paths);
  section.set("singular_paths", c.singular_paths);
  section.set("culled_refractors", c.culled_refractors);
  section.set("tube_nodes", c.tube_nodes);
  section.set("tube_tests", c.tube_tests);
  section.set("tube_candidates", c.tube_candidates);
  section.set("most_seeds_per_query", c.most_seeds_per_query);
  section.set("truncated_queries", c.truncated_queries);
  section.set("duplicates", c.duplicates);
  section.set("newton_solves", c.newton_solves);
  section.set("newton_iterations", c.newton_iterations);
  section.set("traces", c.traces);
  Stats& failures = section.section("failures");
  uint64_t failed = 0;
  for (size_t i = 0; i < c.failures.size(); ++i) {
    failures.set(to_string(PathFailure(i)), c.failures[i]);
    failed += c.failures[i];
  }
  // Of the candidate paths (exact-sphere roots and Newton solves), the share dropped: blocked
  // ones are real shadows, the rest are solver failures.
  const uint64_t candidates = c.exact_sphere_paths + c.wavefront_paths + c.duplicates + failed;
  const uint64_t blocked = c.failures[size_t(PathFailure::Blocked)];
  section.set("blocked_rate", candidates ? double(blocked) / double(candidates) : 0.0);
  section.set("solver_failure_rate",
              candidates ? double(failed - blocked) / double(candidates) : 0.0);
}

uint64_t truncated_path_queries(const Stats& stats) {
  const Stats* paths = stats.find_section("light_paths");
  if (!paths) return 0;
  uint64_t truncated = 0;
  for (const char* phase : {"lattice", "shading"})
    if (const Stats* section = paths->find_section(phase))
      if (section->contains("truncated_queries"))
        truncated += uint64_t(section->number("truncated_queries"));
  return truncated;
}

void warn_truncated_path_queries(uint64_t truncated, int max_seeds, const WarningSink& sink) {
  if (truncated == 0) return;
  warn(sink, std::to_string(truncated) +
                 " refracted light-path queries were cut short at --max-path-seeds " +
                 std::to_string(max_seeds) +
                 " (Newton seeds per point, light and refractor): a refracting mesh puts more ray "
                 "tubes than that over one point (a soup of tiny facets?), and the light through "
                 "the rest is missing there (stats: light_paths.*.truncated_queries)");
}

}  // namespace lmm
