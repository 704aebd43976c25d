#pragma once
// What every rendering method plugs into: a direct-lighting rule evaluated at each shading point
// of the shared Whitted tree, plus optional work done once before the image (the light mesh).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "accel/ray_tracer.h"
#include "core/colour.h"
#include "core/diagnostics.h"
#include "core/image_io.h"
#include "core/progress.h"
#include "core/render_settings.h"
#include "core/scene.h"
#include "core/stats.h"
#include "integrators/light_paths/light_paths.h"
#include "integrators/shading.h"
#include "integrators/trace_observer.h"

namespace lmm {

class LightMeshShare;  // lightmesh/light_mesh.h
class HitTape;         // integrators/hit_tape.h

// Work counted per thread and summed at the end (integers, so the sums are deterministic).
struct RenderCounters {
  uint64_t primary_rays = 0;
  uint64_t reflection_rays = 0;
  uint64_t refraction_rays = 0;
  uint64_t shadow_rays = 0;    // point-light shadow queries (formula 1)
  uint64_t segment_tests = 0;  // light-mesh visibility segments P -> x_k (algorithm Psi)
  uint64_t shading_points = 0;
  uint64_t lattice_fallbacks = 0;     // shading points with an empty interpolation set
  uint64_t interpolation_points = 0;  // sum of m over shading points that used the light mesh
  uint64_t alike_sets = 0;      // of those, points whose set held one row of values (no m counted)
  LightPathCounters paths;      // refracted shadow paths searched at shading points
  uint64_t path_search_ns = 0;  // thread time in that search (statistics only)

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
  // What shade() does at `point`, light by light, for a debugging printout (TraceObserver):
  // traces its own rays, never called by a render. The default knows nothing.
  virtual void explain(const ShadingPoint& point, ShadeExplanation& out) const {
    (void)point;
    (void)out;
  }
  // Whether shade() reads ShadingPoint::footprint; where it does not, camera rays are traced
  // without the differentials it is measured from.
  virtual bool reads_footprint() const { return true; }
};

// What a method needs from the app beyond its settings.
struct IntegratorContext {
  WarningSink warn;       // what deserves a look but is no error (the app prints it)
  bool force = false;     // preprocess even above the memory and work limits (resource_limits.h)
  ProgressSink progress;  // where the preprocessing phases report; empty: nowhere
  // Processes that build the light mesh together (a distributed render); null: this one alone.
  LightMeshShare* light_mesh_share = nullptr;
  // With a share: the tiles of a frame-wide pass before the image (LMM's view pass) this process
  // renders, as TileRenderOptions::renders_tile; exactly one process renders each.
  std::function<bool(size_t tile)> renders_tile;
};

// A render's settings go both into the summary and into the EXR header.
class SettingsRecord {
 public:
  SettingsRecord(Stats& stats, ImageMetadata& metadata) : stats_(stats), metadata_(metadata) {}
  void set(const char* key, const std::string& value) {
    stats_.set(key, value);
    metadata_.set(key, value);
  }
  void set(const char* key, std::string_view value) { set(key, std::string(value)); }
  template <typename Number>
  void set(const char* key, Number value) {
    stats_.set(key, value);
    metadata_.set(key, double(value));
  }

 private:
  Stats& stats_;
  ImageMetadata& metadata_;
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string name() const = 0;
  // The settings of its own that the method uses (LMM: the lattice step and radius).
  virtual void record_settings(SettingsRecord& record) const { (void)record; }
  // Work done once per scene before any pixel; records what it did in `stats`.
  virtual void prepare(Stats& stats) { (void)stats; }
  virtual const DirectLighting& direct_lighting() const = 0;
  // The hits of the camera's Whitted trees where prepare() already traced them (LMM's view
  // pass), for the render to read back (TileRenderOptions::replay_hits); null: none.
  virtual const HitTape* traced_hits() const { return nullptr; }
  // What the method's own shading counted, into the summary's "shading" section.
  virtual void record_shading(const RenderCounters& counters, Stats& shading) const {
    (void)counters;
    (void)shading;
  }
};

using IntegratorFactory = std::function<std::unique_ptr<Integrator>(
    const Scene&, const RayTracer&, const IntegratorSettings&, const IntegratorContext&)>;

// The method of settings.method, from the one method -> factory table.
std::unique_ptr<Integrator> make_integrator(const Scene& scene, const RayTracer& tracer,
                                            const IntegratorSettings& settings,
                                            const IntegratorContext& context = {});

}  // namespace lmm
