#pragma once
// What every rendering method plugs into: a direct-lighting rule evaluated at each shading point
// of the shared Whitted tree, plus optional work done once before the image (the light mesh).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "accel/light_paths.h"
#include "accel/ray_tracer.h"
#include "core/colour.h"
#include "core/scene.h"
#include "core/stats.h"
#include "integrators/shading.h"

namespace lmm {

// Work counted per thread and summed at the end (integers, so the sums are deterministic).
struct RenderCounters {
  uint64_t primary_rays = 0;
  uint64_t reflection_rays = 0;
  uint64_t refraction_rays = 0;
  uint64_t shadow_rays = 0;          // point-light shadow queries (formula 1)
  uint64_t segment_tests = 0;        // light-mesh visibility segments P -> x_k (algorithm Psi)
  uint64_t shading_points = 0;
  uint64_t lattice_fallbacks = 0;    // shading points with an empty interpolation set
  uint64_t interpolation_points = 0; // sum of m over shading points that used the light mesh
  LightPathCounters paths;           // refracted shadow paths searched at shading points
  uint64_t path_search_ns = 0;       // thread time in that search (statistics only)

  void add(const RenderCounters& o);
  uint64_t rays_traced() const {
    return primary_rays + reflection_rays + refraction_rays + shadow_rays + segment_tests +
           paths.traces;
  }
};

class DirectLighting {
 public:
  virtual ~DirectLighting() = default;
  // Light arriving directly from the point lights, reflected towards the viewer:
  // sum over lights of visibility * Q(i,P). Ambient is added by the walker.
  virtual Rgb shade(const ShadingPoint& point, RenderCounters& counters) const = 0;
};

enum class ShadowMode { Straight, Refracted };
ShadowMode parse_shadow_mode(std::string_view text);  // throws UsageError
std::string_view to_string(ShadowMode mode);

struct IntegratorSettings {
  ShadowMode shadows = ShadowMode::Straight;
  LightMeshSettings light_mesh;     // from the scene, possibly overridden by flags
  std::string light_mesh_cache;     // empty: no cache file
  CausticWeight caustic_weight = CausticWeight::Paper;  // refracted mode's path weight
  LightPathOptions light_paths;     // refracted mode's path search
  // Refracted LMM: the refracted part of the lattice values is seen along its mean arrival
  // direction (true), or along the straight direction to the light as in formula (5) (false).
  bool lmm_arrival_directions = true;
  // LMM without a cache file: preprocess only the lattice points (and lights) this frame's
  // shaded points read (lightmesh/lattice_use.h), found by a pass of the Whitted tree before the
  // render (View), or every point near a surface (All); the image is the same. Auto chooses View
  // when the values it may save outweigh the pass.
  enum class LatticePoints { Auto, View, All };
  LatticePoints lattice_points = LatticePoints::Auto;
  bool progress = false;            // progress lines for long preprocessing
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string name() const = 0;
  // Work done once per scene before any pixel; records what it did in `stats`.
  virtual void prepare(Stats& stats) { (void)stats; }
  virtual const DirectLighting& direct_lighting() const = 0;
};

using IntegratorFactory = std::function<std::unique_ptr<Integrator>(
    const Scene&, const RayTracer&, const IntegratorSettings&)>;

// The name -> factory table ("rrta", "lmm", ...). Throws UsageError for an unknown name.
std::unique_ptr<Integrator> make_integrator(std::string_view method, const Scene& scene,
                                            const RayTracer& tracer,
                                            const IntegratorSettings& settings);
std::vector<std::string> integrator_names();

}  // namespace lmm
