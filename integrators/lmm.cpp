#include "integrators/lmm.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <filesystem>
#include <type_traits>
#include <vector>

#include "core/error.h"
#include "core/stats.h"
#include "integrators/hit_tape.h"
#include "integrators/light_path_setup.h"
#include "integrators/refracted_path_source.h"
#include "integrators/resource_limits.h"
#include "integrators/tile_renderer.h"
#include "lightmesh/lattice_use.h"
#include "lightmesh/light_mesh_cache.h"
#include "lightmesh/needed_points.h"
#include "lightmesh/shaft_proofs.h"
#include "lightmesh/sole_surfaces.h"
#include "lightmesh/value_source.h"

namespace lmm {

namespace {

// The view pass's hits kept for the render at most (24 bytes a ray: 50 MB at 1080p with one
// sample); the tiles past it are traced again.
constexpr size_t kHitTapeBytes = size_t(256) << 20;

// The first pass of a view's light mesh: the Whitted tree of every pixel, which does not depend
// on the lighting, with a direct lighting that only notes what Psi will read.
class LatticeUseRecorder final : public DirectLighting {
 public:
  explicit LatticeUseRecorder(LatticeUse& use) : use_(use) {}
  Rgb shade(const ShadingPoint& sp, RenderCounters&) const override {
    // The same early exit as LightMeshLighting::shade: such points never interpolate.
    if (!reflects_no_direct_light(*sp.material))
      use_.record(sp.surface.position, sp.geometric_normal, sp.normal);
    return {};
  }
  bool reads_footprint() const override { return false; }

 private:
  LatticeUse& use_;
};

class LmmIntegrator final : public Integrator {
 public:
  LmmIntegrator(const Scene& scene, const RayTracer& tracer, const IntegratorSettings& settings,
                const IntegratorContext& context)
      : scene_(scene),
        tracer_(tracer),
        settings_(settings),
        context_(context),
        lattice_(Lattice::for_scene(settings.light_mesh, scene.bounds())),
        groups_(scene) {
    if (settings.light_samples > 0)
      throw UsageError(
          "integrator.light_samples (--light-samples) is RRTA's many-light baseline; LMM "
          "interpolates every light");
  }

  std::string name() const override { return "lmm"; }

  void record_settings(SettingsRecord& record) const override {
    record.set("step", lattice_.step());
    if (settings_.light_mesh.auto_step) record.set("step_rule", std::string("auto"));
    record.set("radius_factor", settings_.light_mesh.radius_factor);
    record.set("psi_weight", std::string(to_string(settings_.light_mesh.weight)));
  }

  void record_shading(const RenderCounters& c, Stats& shading) const override {
    const uint64_t interpolated = c.shading_points - c.lattice_fallbacks;
    shading.set("lattice_fallbacks", c.lattice_fallbacks);
    shading.set("fallback_fraction",
                c.shading_points ? double(c.lattice_fallbacks) / double(c.shading_points) : 0.0);
    // Sets of one row of values stop at their first proven survivor (InterpolationOptions::
    // shortcut_alike_sets): the mean size is that of the others.
    const uint64_t counted = interpolated - c.alike_sets;
    shading.set("mean_interpolation_set",
                counted ? double(c.interpolation_points) / double(counted) : 0.0);
    shading.set("alike_fraction", interpolated ? double(c.alike_sets) / double(interpolated) : 0.0);
  }

  void prepare(Stats& stats) override {
    const Timer timer;
    if (settings_.shadows == ShadowMode::Refracted)
      paths_ = prepare_light_paths(scene_, tracer_, settings_, context_, stats);
    // Shaft proofs decide most straight values without a segment (shaft_proofs.h).
    const StraightTransmittanceSource straight(scene_, tracer_,
                                               double(kBrickEdge) * lattice_.step(), groups_);
    std::optional<RefractedPathSource> refracted;
    if (paths_)
      refracted.emplace(scene_, tracer_, *paths_, settings_.caustic_weight, lattice_.step(),
                        settings_.light_mesh.directions == LmmDirections::Arrival);
    const LatticeValueSource& source =
        refracted ? static_cast<const LatticeValueSource&>(*refracted) : straight;
    const std::string& cache = settings_.light_mesh.cache;
    const bool cache_existed = !cache.empty() && std::filesystem::exists(cache);
    // A cache serves other views too, so it always holds every point.
    bool view_points = false;
    if (!cache.empty()) check_whole_mesh_estimate(source);
    LightMeshLoad load =
        cache.empty() ? build_without_cache(source, stats, view_points)
                      : load_or_build_light_mesh(scene_, lattice_, source, cache, context_.progress,
                                                 context_.light_mesh_share);
    const bool computed = !load.from_cache;
    std::string cache_state = "off";
    if (!cache.empty())
      cache_state = computed ? "recomputed (" + load.note +
                                   (load.write_error.empty() ? "" : "; not written") + ")"
                             : "hit";
    // A missing cache file is the normal first run; anything else deserves a word.
    if (!load.note.empty() && cache_existed) warn(context_.warn, load.note + "; recomputed");
    // The render goes on without the file, but the user asked for it: always say so.
    if (!load.write_error.empty())
      warn(context_.warn, "the light mesh was not cached: " + load.write_error);
    mesh_.emplace(std::move(load.mesh));
    lighting_ =
        std::make_unique<LightMeshLighting>(scene_, tracer_, *mesh_, paths_.get(),
                                            settings_.caustic_weight, settings_.light_mesh.weight);

    const LightMeshStats& s = mesh_->stats();
    Stats& section = stats.section("light_mesh");
    section.set("step", lattice_.step());
    // "auto" or "given": an auto step is the scene's diagonal / kAutoStepDivisor.
    section.set("step_source", std::string(settings_.light_mesh.auto_step ? "auto" : "given"));
    section.set("radius_factor", lattice_.radius_factor());
    section.set("radius", lattice_.radius());
    section.set("cache", cache_state);
    section.set("points", std::string(view_points ? "view" : "all"));
    section.set("needed_points", s.needed_points);
    if (view_points) {
      section.set("view_points", s.view_points);
      section.set("masked_values", s.masked_values);
    }
    section.set("dense_points", s.dense_points);
    section.set("bytes", s.bytes);
    section.set("search_s", computed ? s.search_seconds : 0.0);
    section.set("values_s", computed ? s.preprocessing_seconds : 0.0);
    section.set("segments", computed ? s.preprocessing_segments : uint64_t(0));
    if (!refracted && computed) {
      // Summed over sharing processes, each of which calls this alike (a process that evaluated
      // nothing built no proofs).
      const ShaftProofs* proofs = straight.proofs();
      uint64_t proven[5] = {straight.proven_lit(), straight.proven_blocked(),
                            straight.proven_transmitted(),
                            proofs ? uint64_t(proofs->occluder_count()) : 0,
                            proofs ? uint64_t(proofs->light_runs()) : 0};
      if (LightMeshShare* share = context_.light_mesh_share) {
        share->sum(std::span<uint64_t>(proven, 3));
        proven[3] = share->max(proven[3]);
        proven[4] = share->max(proven[4]);
      }
      Stats& shafts = section.section("shaft_proofs");
      shafts.set("build_s", proofs ? proofs->build_seconds() : 0.0);
      shafts.set("occluders", proven[3]);
      shafts.set("light_runs", proven[4]);
      shafts.set("lit", proven[0]);
      shafts.set("blocked", proven[1]);
      shafts.set("transmitted", proven[2]);
    }
    section.set("prepare_s", timer.seconds());
    if (refracted && computed) {
      Stats& lattice = stats.section("light_paths").section("lattice");
      lattice.set("search_s", s.preprocessing_seconds);  // all of the values' time is the search
      record_light_path_counters(shared(refracted->counters()), lattice);
    }
  }

  const HitTape* traced_hits() const override { return traced_hits_.get(); }

  const DirectLighting& direct_lighting() const override {
    if (!lighting_) throw Error("internal: the LMM integrator was used before prepare()");
    return *lighting_;
  }

 private:
  // Every point near a surface: the area estimate. A frame's points are checked once its view
  // pass has recorded them (their search walks only the frame's bricks), so a sky dome around a
  // small view is not refused for the dome's area.
  void check_whole_mesh_estimate(const LatticeValueSource& source) const {
    check_light_mesh_estimate(estimate_light_mesh(scene_, lattice_, columns(source)),
                              context_.force);
  }

  LightMeshLoad build_without_cache(const LatticeValueSource& source, Stats& stats,
                                    bool& view_points) {
    using Choice = LatticePoints;
    // The pass costs about a Whitted tree and a sphere query per sample; a value costs a segment
    // (or a path search), and the search for every point a walk of every triangle, which costs
    // about what a sample of the pass does (0.4 us each here). Auto takes the pass when the
    // lattice over the scene's surfaces holds eight times more values than there are samples,
    // or the scene more triangles than samples (docs/results/notes.md).
    const double samples = double(scene_.camera.width) * double(scene_.camera.height) *
                           double(scene_.render.samples_per_pixel);
    const LatticePoints choice = settings_.light_mesh.lattice_points;
    view_points = choice == Choice::View;
    if (choice == Choice::Auto) {
      const double points = estimated_needed_points(scene_, lattice_);
      view_points = points * double(scene_.lights.size()) > 8.0 * samples ||
                    double(scene_.triangle_count()) > samples;
    }
    if (!view_points) {
      check_whole_mesh_estimate(source);
      LightMeshData d = LightMesh::find_points(scene_, lattice_, nullptr, context_.progress,
                                               context_.light_mesh_share, &groups_);
      compute_light_mesh_values(d, source, nullptr, context_.progress, context_.light_mesh_share);
      return {LightMesh(std::move(d)), false, "", ""};
    }
    // Which lights a point's shaded points weigh is known only for formula (5) as written: the
    // refracted channels are seen along other directions.
    const bool one_channel = source.channels() == 1;
    LatticeUse use(lattice_, one_channel ? std::span<const PointLight>(scene_.lights)
                                         : std::span<const PointLight>());
    const LatticeUseRecorder recorder(use);
    TileRenderOptions pass_options;
    pass_options.keep_image = false;
    pass_options.progress = context_.progress;
    pass_options.progress_title = "view pass";
    // The render walks the same trees: it reads their hits back rather than tracing them again.
    traced_hits_ = std::make_unique<HitTape>(
        hit_tape_tiles(scene_.camera.width, scene_.camera.height), kHitTapeBytes);
    pass_options.record_hits = traced_hits_.get();
    // Sharing processes each render a part of the pass and search a part of the points.
    LightMeshShare* share = context_.light_mesh_share;
    if (share) pass_options.renders_tile = context_.renders_tile;
    const TileRenderResult pass = render_tiles(scene_, tracer_, recorder, pass_options);
    const LatticeUse::Points used = use.take(share);
    // The pass's rays, and the hits kept for the render, of every process that shares it.
    uint64_t pass_counts[3] = {pass.counters.rays_traced(), traced_hits_->bytes(),
                               traced_hits_->kept_tiles()};
    if (share) share->sum(std::span<uint64_t>(pass_counts));
    const uint64_t pass_rays = pass_counts[0];
    check_light_mesh_estimate(estimate_light_mesh(double(used.points.point_count()),
                                                  scene_.lights.size(), columns(source)),
                              context_.force);
    LightMeshData d =
        LightMesh::find_points(scene_, lattice_, &used.points, context_.progress, share, &groups_);
    const LightMask mask = used.mask_for(d.points, share);
    Stats& section = stats.section("light_mesh_view_pass");
    section.set("seconds", pass.seconds);
    section.set("rays", pass_rays);
    section.set("shading_points", used.recorded);
    section.set("hit_tape_bytes", pass_counts[1]);
    section.set("hit_tape_tiles", pass_counts[2]);
    compute_light_mesh_values(d, source, &mask, context_.progress, share);
    return {LightMesh(std::move(d)), false, "", ""};
  }

  // The counters of every process that built the light mesh together (of this one alone without
  // a share): all sums but one maximum.
  LightPathCounters shared(LightPathCounters counters) const {
    LightMeshShare* share = context_.light_mesh_share;
    if (!share) return counters;
    static_assert(std::is_trivially_copyable_v<LightPathCounters> &&
                  sizeof(LightPathCounters) % sizeof(uint64_t) == 0);
    const uint64_t most_seeds = counters.most_seeds_per_query;
    std::array<uint64_t, sizeof(LightPathCounters) / sizeof(uint64_t)> words;
    std::memcpy(words.data(), &counters, sizeof counters);
    share->sum(words);
    std::memcpy(static_cast<void*>(&counters), words.data(), sizeof counters);
    counters.most_seeds_per_query = share->max(most_seeds);
    return counters;
  }

  size_t columns(const LatticeValueSource& source) const {
    return scene_.lights.size() * source.channels();
  }

  const Scene& scene_;
  const RayTracer& tracer_;
  IntegratorSettings settings_;
  IntegratorContext context_;
  Lattice lattice_;
  // Grouped once for the needed-point search and the shaft proofs, when either runs.
  LazySurfaceGroups groups_;
  std::unique_ptr<LightPathFinder> paths_;
  std::unique_ptr<HitTape> traced_hits_;  // the view pass's, when it ran
  std::optional<LightMesh> mesh_;
  std::unique_ptr<LightMeshLighting> lighting_;
};

}  // namespace

LightMeshLighting::LightMeshLighting(const Scene& scene, const RayTracer& tracer,
                                     const LightMesh& mesh, const LightPathFinder* paths,
                                     CausticWeight weight, PsiWeight psi_weight)
    : scene_(scene),
      tracer_(tracer),
      mesh_(mesh),
      fallback_(scene, tracer, paths, weight),
      lights_(scene.lights) {
  psi_options_.weight = psi_weight;
  // Formula 5's loop reads the means in float: they may come in float (an alike set's row as
  // it is).
  psi_options_.float_means = mesh.channels() == 1;
}

Rgb LightMeshLighting::shade(const ShadingPoint& sp, RenderCounters& counters) const {
  if (reflects_no_direct_light(*sp.material)) return {};
  thread_local std::vector<double> means;
  means.resize(mesh_.columns());
  // The geometric normal decides the visible half-space (step 2 of Psi): an interpolated normal
  // may lean across the surface and admit lattice points behind it.
  const InterpolationResult r =
      mesh_.interpolate(sp.surface, sp.geometric_normal, tracer_, means, psi_options_);
  counters.segment_tests += r.segment_tests;
  if (r.m == 0) {
    ++counters.lattice_fallbacks;
    return fallback_.shade(sp, counters);
  }
  if (r.alike)
    ++counters.alike_sets;
  else
    counters.interpolation_points += r.m;
  if (mesh_.channels() == kRefractedChannels) return shade_with_arrival_directions(sp, means);
  if (r.float_means)
    return weighted_local_illumination(sp, lights_,
                                       std::span<const float>(r.float_means, means.size()));
  return weighted_local_illumination(sp, lights_, means);
}

void LightMeshLighting::explain(const ShadingPoint& sp, ShadeExplanation& out) const {
  fallback_.explain(sp, out);
  if (reflects_no_direct_light(*sp.material)) return;
  std::vector<double> means(mesh_.columns());
  // The whole set, for its size: the shortcut of alike sets stops at one survivor.
  InterpolationOptions whole = psi_options_;
  whole.shortcut_alike_sets = false;
  whole.float_means = false;  // the explanation reports the means as doubles
  const InterpolationResult r =
      mesh_.interpolate(sp.surface, sp.geometric_normal, tracer_, means, whole);
  out.interpolation_set = r.m;
  if (r.m == 0) return;  // the fallback's terms are what the render used
  const size_t channels = mesh_.channels();
  for (LightTerm& term : out.lights) {
    const double* c = &means[term.light * channels];
    term.interpolated = c[0];
    term.contribution = term.q * c[0];
    if (channels == kRefractedChannels) term.interpolated_refracted = c[1];
  }
  if (channels == kRefractedChannels)
    out.note =
        "contributions: the straight channel's (formula 5); the refracted one is seen "
        "along its mean arrival direction";
}

Rgb LightMeshLighting::shade_with_arrival_directions(const ShadingPoint& sp,
                                                     std::span<const double> means) const {
  // Formula (5) for the straight part; the refracted part from its mean irradiance vector m
  // (the channels are described at kRefractedChannels). Each path k adds w_k n.l_k to the
  // diffuse term, so the mean diffuse term is n.m exactly, however many directions the paths
  // arrive from; r n.(m/|m|) would overstate it by r/|m| where they disagree (the focused core of
  // a caustic, where paths cross). The Phong term is not linear in the direction: it takes the
  // whole weight r along m's direction.
  const size_t lights = scene_.lights.size();
  const Material& material = *sp.material;
  thread_local std::vector<double> straight;
  straight.resize(lights);
  Rgb refracted;
  for (size_t i = 0; i < lights; ++i) {
    const double* c = &means[i * kRefractedChannels];
    straight[i] = c[0];
    const double r = c[1];
    if (!(r > 0.0)) continue;
    const PointLight& light = scene_.lights[i];
    const Vec3 to_light = light.position - sp.surface.position;
    const double distance = length(to_light);
    const Vec3 m{2.0 * c[2] - r, 2.0 * c[3] - r, 2.0 * c[4] - r};
    const double m_length = length(m);
    // Directions that cancel out over the set carry no direction: the straight one then.
    const Vec3 l = m_length > 1e-6 * r ? m / m_length : to_light / distance;
    if (!(dot(sp.normal, l) > 0.0)) continue;
    const double scale = light_falloff(light, distance);
    refracted += light.intensity * material.colour *
                 (material.kd * std::max(0.0, dot(sp.normal, m)) * scale);
    if (const double highlight = phong_highlight(sp, l); highlight > 0.0)
      refracted += light.intensity * (highlight * r * scale);
  }
  return weighted_local_illumination(sp, lights_, straight) + refracted;
}

std::unique_ptr<Integrator> make_lmm_integrator(const Scene& scene, const RayTracer& tracer,
                                                const IntegratorSettings& settings,
                                                const IntegratorContext& context) {
  return std::make_unique<LmmIntegrator>(scene, tracer, settings, context);
}

}  // namespace lmm
