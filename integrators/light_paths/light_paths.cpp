#include "integrators/light_paths/light_paths.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "integrators/light_paths/light_path_trace.h"
#include "integrators/light_paths/path_wavefront.h"
#include "integrators/light_paths/sphere_paths.h"
#include "core/error.h"
#include "core/stats.h"

namespace lmm {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// An exact-sphere path re-traced through the scene must pass this close to x (relative to the
// scene): the solver is exact to ~1e-11, so anything farther means the trace took another way.
constexpr double kValidationTolerance = 1e-7;
// Two solutions whose emission directions differ by less than ~1.4e-6 rad are one path.
constexpr double kSameDirectionCosine = 1.0 - 1e-12;

// The largest angle one refraction can turn a ray by: the grazing ray's, pi/2 - asin(1/n).
double max_turn(double eta) {
  const double n = std::max(eta, 1.0 / eta);
  return 0.5 * kPi - std::asin(1.0 / n);
}

}  // namespace

void LightPathCounters::add(const LightPathCounters& o) {
  queries += o.queries;
  for (size_t i = 0; i < paths_histogram.size(); ++i) paths_histogram[i] += o.paths_histogram[i];
  straight_paths += o.straight_paths;
  exact_sphere_paths += o.exact_sphere_paths;
  wavefront_paths += o.wavefront_paths;
  singular_paths += o.singular_paths;
  culled_refractors += o.culled_refractors;
  tube_candidates += o.tube_candidates;
  most_seeds_per_query = std::max(most_seeds_per_query, o.most_seeds_per_query);
  truncated_queries += o.truncated_queries;
  tube_nodes += o.tube_nodes;
  tube_tests += o.tube_tests;
  newton_solves += o.newton_solves;
  newton_iterations += o.newton_iterations;
  duplicates += o.duplicates;
  traces += o.traces;
  for (size_t i = 0; i < failures.size(); ++i) failures[i] += o.failures[i];
}

struct LightPathFinder::Impl {
  Impl(const Scene& s, const RayTracer& t, const LightPathOptions& o)
      : scene(s), options(o), seed_budget(seed_budget_of(o)), tracer(s, t, o.max_crossings) {}

  const Scene& scene;
  LightPathOptions options;
  int seed_budget;
  RefractiveTracer tracer;
  std::vector<Refractor> refractors;
  Vec3 union_centre;
  double union_radius = 0.0;
  double chain_deviation = 0.0;  // the most a path of max_crossings refractions can turn
  // [light][refractor]: exact solver for analytic spheres, wavefront for the rest (and for
  // spheres' chains into other refractors); null where not needed.
  std::vector<std::vector<std::unique_ptr<SphereLightPaths>>> exact;
  std::vector<std::vector<std::unique_ptr<Wavefront>>> wavefronts;
  double build_seconds = 0.0;

  void collect_refractors();
  // The deviation bound: can a path from `light` through the ball (c, r) reach x turning by at
  // most `deviation`?
  // (c1, r1) bounds the first refracting crossing, (c2, r2) the last.
  static bool reachable(const Vec3& light, const Vec3& c1, double r1, const Vec3& c2, double r2,
                        const Vec3& x, double deviation);
  void straight(const Vec3& light, const Vec3& x, std::vector<LightPath>& out,
                LightPathCounters& counters, LightRayTrace& trace) const;
  void exact_paths(size_t light, uint32_t index, const Vec3& x, std::vector<LightPath>& out,
                   LightPathCounters& counters, LightRayTrace& trace) const;
  void wavefront_paths(size_t light, uint32_t index, const Vec3& x, std::vector<LightPath>& out,
                       LightPathCounters& counters, LightRayTrace& trace) const;
};

void LightPathFinder::Impl::collect_refractors() {
  // A refracting instance is a refractor like a mesh: the tracer's hits and Scene::surface_at
  // give its world-space triangles, so only its bounding ball is computed here.
  auto add_mesh = [&](const TriangleMesh& mesh, const Transform* to_world, RefractorId id,
                      uint32_t material, const std::string& name) {
    if (!refracts(scene.materials[material]) || mesh.vertex_count() == 0) return;
    auto vertex = [&](uint32_t v) {
      return to_world ? to_world->point(mesh.vertex(v)) : mesh.vertex(v);
    };
    Bounds3 b;
    for (uint32_t v = 0; v < mesh.vertex_count(); ++v) b.extend(vertex(v));
    Refractor r;
    r.id = id;
    r.centre = b.centre();
    for (uint32_t v = 0; v < mesh.vertex_count(); ++v)
      r.radius = std::max(r.radius, length(vertex(v) - r.centre));
    r.radius = r.radius * (1.0 + 1e-6) + 1e-9 * tracer.scale();
    r.eta = scene.materials[material].eta;
    r.name = name;
    r.faceted = !mesh.has_normals();
    refractors.push_back(r);
  };
  for (uint32_t i = 0; i < scene.meshes.size(); ++i)
    add_mesh(scene.meshes[i], nullptr, {ShapeKind::Mesh, i}, scene.meshes[i].material,
             scene.meshes[i].name);
  for (uint32_t i = 0; i < scene.instances.size(); ++i) {
    const MeshInstance& instance = scene.instances[i];
    add_mesh(scene.prototypes[instance.prototype], &instance.object_to_world,
             {ShapeKind::Instance, i}, instance.material, instance.name);
  }
  for (uint32_t i = 0; i < scene.spheres.size(); ++i) {
    const Sphere& s = scene.spheres[i];
    if (!refracts(scene.materials[s.material])) continue;
    Refractor r;
    r.id = {ShapeKind::Sphere, i};
    r.centre = s.centre;
    r.radius = s.radius;
    r.eta = scene.materials[s.material].eta;
    r.name = "sphere " + std::to_string(i);
    refractors.push_back(r);
  }
  Bounds3 all;
  double turn = 0.0;
  for (const Refractor& r : refractors) {
    all.extend(r.centre - Vec3{r.radius, r.radius, r.radius});
    all.extend(r.centre + Vec3{r.radius, r.radius, r.radius});
    turn = std::max(turn, max_turn(r.eta));
  }
  if (!refractors.empty()) {
    union_centre = all.centre();
    union_radius = 0.5 * all.extent();
  }
  chain_deviation = std::min(kPi, options.max_crossings * turn);
}

bool LightPathFinder::Impl::reachable(const Vec3& light, const Vec3& c1, double r1,
                                      const Vec3& c2, double r2, const Vec3& x,
                                      double deviation) {
  if (deviation >= kPi) return true;
  const Vec3 to_c = c1 - light, from_c = x - c2;
  const double d1 = length(to_c), d2 = length(from_c);
  if (d1 <= r1 || d2 <= r2) return true;
  // Emission directions lie within a1 of to_c, arrival directions within a2 of from_c.
  const double a1 = std::asin(r1 / d1), a2 = std::asin(r2 / d2);
  const double between = std::atan2(length(cross(to_c, from_c)), dot(to_c, from_c));
  return between - a1 - a2 <= deviation;
}

void LightPathFinder::Impl::straight(const Vec3& light, const Vec3& x, std::vector<LightPath>& out,
                                     LightPathCounters& counters, LightRayTrace& trace) const {
  const Vec3 to_x = x - light;
  const double distance = length(to_x);
  if (!(distance > 0.0)) return;
  const Vec3 d = to_x / distance;
  tracer.trace(light, d, trace);
  ++counters.traces;
  if (distance > trace.segments[0].length + tracer.end_tolerance()) return;
  LightPath p;
  p.emission_direction = p.arrival_direction = d;
  p.length = distance;
  p.transmittance = tracer.transmittance_at(trace, 0, distance);
  p.focusing = 1.0 / (distance * distance);
  p.solver = PathSolver::Straight;
  if (!(p.transmittance > 0.0)) return;
  out.push_back(p);
  ++counters.straight_paths;
}

void LightPathFinder::Impl::exact_paths(size_t light, uint32_t index, const Vec3& x,
                                        std::vector<LightPath>& out, LightPathCounters& counters,
                                        LightRayTrace& trace) const {
  thread_local std::vector<RefractedPath> found;
  found.clear();
  exact[light][index]->paths(x, found);
  const Vec3 l = scene.lights[light].position;
  const RefractorId id = refractors[index].id;
  for (const RefractedPath& rp : found) {
    // Re-trace through the whole scene: this checks every segment for blocking and multiplies
    // the kt of anything else crossed on the way.
    tracer.trace(l, rp.emission_direction, trace);
    ++counters.traces;
    const size_t k = size_t(rp.crossings);
    bool ok = trace.segments.size() > k && trace.segments[k].one_refractor &&
              trace.segments[k].first_refractor == id;
    double along = 0.0;
    if (ok) {
      const TracedSegment& s = trace.segments[k];
      along = dot(x - s.origin, s.direction);
      const double off_ray = length(x - s.origin - s.direction * along);
      ok = off_ray <= kValidationTolerance * tracer.scale() && along >= -tracer.end_tolerance() &&
           along <= s.length + tracer.end_tolerance();
    }
    if (!ok) {
      ++counters.failures[size_t(PathFailure::Blocked)];
      continue;
    }
    const TracedSegment& s = trace.segments[k];
    LightPath p;
    p.emission_direction = rp.emission_direction;
    p.arrival_direction = s.direction;
    p.length = s.path_length + length(x - s.origin);
    p.transmittance = tracer.transmittance_at(trace, k, along);
    p.refractions = int(k);
    p.solver = PathSolver::ExactSphere;
    const double length2 = p.length * p.length;
    p.singular = rp.singular || !(rp.focusing * length2 <= options.max_focusing_gain);
    p.focusing = p.singular ? options.max_focusing_gain / length2 : rp.focusing;
    counters.singular_paths += p.singular;
    out.push_back(p);
    ++counters.exact_sphere_paths;
  }
}

void LightPathFinder::Impl::wavefront_paths(size_t light, uint32_t index, const Vec3& x,
                                            std::vector<LightPath>& out,
                                            LightPathCounters& counters,
                                            LightRayTrace& trace) const {
  thread_local std::vector<TubeSeed> seeds;
  seeds.clear();
  const Wavefront& wavefront = *wavefronts[light][index];
  if (!wavefront.seeds(x, size_t(seed_budget), seeds, counters)) ++counters.truncated_queries;
  counters.tube_candidates += seeds.size();
  counters.most_seeds_per_query = std::max<uint64_t>(counters.most_seeds_per_query, seeds.size());
  const size_t first_new = out.size();
  for (const TubeSeed& seed : seeds) {
    LightPath p;
    if (!wavefront.solve(x, seed, options.max_focusing_gain, p, counters, trace)) continue;
    bool duplicate = false;
    for (size_t i = first_new; i < out.size() && !duplicate; ++i)
      duplicate = out[i].refractions == p.refractions &&
                  dot(out[i].emission_direction, p.emission_direction) > kSameDirectionCosine;
    if (duplicate) {
      ++counters.duplicates;
      continue;
    }
    counters.singular_paths += p.singular;
    out.push_back(p);
    ++counters.wavefront_paths;
  }
}

LightPathFinder::LightPathFinder(const Scene& scene, const RayTracer& tracer,
                                 const LightPathOptions& options, const ProgressSink& progress)
    : impl_(std::make_unique<Impl>(scene, tracer, options)) {
  if (options.max_crossings < 1 || options.max_crossings > 64)
    throw UsageError("max crossings must be between 1 and 64, got " +
                     std::to_string(options.max_crossings));
  if (options.wavefront_resolution < 2 || options.wavefront_resolution > 4096)
    throw UsageError("path grid resolution must be between 2 and 4096, got " +
                     std::to_string(options.wavefront_resolution));
  if (!(options.max_focusing_gain >= 1.0))
    throw UsageError("max focusing gain must be at least 1");
  if (options.max_seeds_per_query < 0)
    throw UsageError("max seeds per query must be at least 0 (0: by the grid), got " +
                     std::to_string(options.max_seeds_per_query));
  const Timer timer;
  Impl& m = *impl_;
  m.collect_refractors();
  const size_t lights = scene.lights.size(), count = m.refractors.size();
  m.exact.resize(lights);
  m.wavefronts.resize(lights);
  if (count == 0) return;
  // Chains into a second refractor need the wavefront even where a sphere is solved exactly.
  const bool chains = count > 1 && options.max_crossings > 2;
  for (size_t l = 0; l < lights; ++l) {
    m.exact[l].resize(count);
    m.wavefronts[l].resize(count);
  }
  ProgressReporter reporter("wavefronts", lights * count, progress);
  tbb::parallel_for(size_t(0), lights * count, [&](size_t job) {
    const size_t l = job / count;
    const uint32_t r = uint32_t(job % count);
    const Refractor& refractor = m.refractors[r];
    const Vec3 light = scene.lights[l].position;
    const bool sphere = refractor.id.kind == ShapeKind::Sphere && options.exact_spheres;
    if (sphere)
      m.exact[l][r] = std::make_unique<SphereLightPaths>(light, refractor.centre, refractor.radius,
                                                         refractor.eta);
    if (!sphere || chains) {
      auto w = std::make_unique<Wavefront>(m.tracer, light, refractor, r,
                                           options.wavefront_resolution, sphere);
      if (!w->empty()) m.wavefronts[l][r] = std::move(w);
    }
    reporter.update(1);
  });
  reporter.done();
  m.build_seconds = timer.seconds();
}

LightPathFinder::~LightPathFinder() = default;

void LightPathFinder::find(const Vec3& x, size_t light, std::vector<LightPath>& out,
                           LightPathCounters& counters) const {
  const Impl& m = *impl_;
  thread_local LightRayTrace trace;
  const size_t before = out.size();
  ++counters.queries;
  const Vec3 l = m.scene.lights.at(light).position;
  m.straight(l, x, out, counters, trace);
  if (!m.refractors.empty() && Impl::reachable(l, m.union_centre, m.union_radius, m.union_centre,
                                                m.union_radius, x, m.chain_deviation)) {
    for (uint32_t r = 0; r < m.refractors.size(); ++r) {
      const Refractor& refractor = m.refractors[r];
      if (m.exact[light][r]) {
        if (Impl::reachable(l, refractor.centre, refractor.radius, refractor.centre,
                            refractor.radius, x, 2.0 * max_turn(refractor.eta)))
          m.exact_paths(light, r, x, out, counters, trace);
        else
          ++counters.culled_refractors;
      }
      if (m.wavefronts[light][r]) {
        if (Impl::reachable(l, refractor.centre, refractor.radius, m.union_centre,
                            m.union_radius, x, m.chain_deviation))
          m.wavefront_paths(light, r, x, out, counters, trace);
        else
          ++counters.culled_refractors;
      }
    }
  } else {
    counters.culled_refractors += m.refractors.size();
  }
  ++counters.paths_histogram[std::min<size_t>(3, out.size() - before)];
}

std::vector<Vec3> LightPathFinder::vertices(size_t light, const LightPath& path,
                                            const Vec3& x) const {
  const Impl& m = *impl_;
  LightRayTrace trace;
  m.tracer.trace(m.scene.lights.at(light).position, path.emission_direction, trace);
  std::vector<Vec3> out;
  const size_t k = std::min<size_t>(size_t(path.refractions), trace.segments.size() - 1);
  for (size_t s = 0; s <= k; ++s) {
    const TracedSegment& segment = trace.segments[s];
    out.push_back(segment.origin);
    // Crossings of non-bending surfaces on this segment, up to x on the last one.
    const double end = s == k ? dot(x - segment.origin, segment.direction) : segment.length;
    for (uint32_t p = segment.passes_begin; p < segment.passes_end; ++p)
      if (trace.passes[p].t < end) out.push_back(segment.origin + segment.direction * trace.passes[p].t);
  }
  out.push_back(x);
  return out;
}

bool LightPathFinder::bends_light() const { return !impl_->refractors.empty(); }
size_t LightPathFinder::refractor_count() const { return impl_->refractors.size(); }

size_t LightPathFinder::wavefront_count() const {
  size_t n = 0;
  for (const auto& per_light : impl_->wavefronts)
    for (const auto& w : per_light) n += w != nullptr;
  return n;
}

size_t LightPathFinder::wavefront_rays() const {
  size_t n = 0;
  for (const auto& per_light : impl_->wavefronts)
    for (const auto& w : per_light)
      if (w) n += w->rays();
  return n;
}

size_t LightPathFinder::wavefront_bytes() const {
  size_t n = 0;
  for (const auto& per_light : impl_->wavefronts)
    for (const auto& w : per_light)
      if (w) n += w->bytes();
  return n;
}

double LightPathFinder::build_seconds() const { return impl_->build_seconds; }
const LightPathOptions& LightPathFinder::options() const { return impl_->options; }
int LightPathFinder::seed_budget() const { return impl_->seed_budget; }

std::vector<std::string> LightPathFinder::faceted_refractors() const {
  // Once per name: the instances of one faceted mesh are one warning, not one per placement.
  std::vector<std::string> names;
  for (const Refractor& r : impl_->refractors)
    if (r.faceted && std::find(names.begin(), names.end(), r.name) == names.end())
      names.push_back(r.name);
  return names;
}

}  // namespace lmm
