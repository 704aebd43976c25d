// lmm_flux: the direct light a method delivers to a disc of a scene's surface (the integral of
// its direct-lighting term, integrators/surface_flux.h), for measuring LMM against RRTA on a
// caustic without a camera. scripts/caustic_flux_sweep.sh runs it over the lattice step.
// Libraries throw; this file prints errors and chooses the exit code.

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <cstdio>
#include <exception>

#include "core/error.h"
#include "core/scene_loader.h"
#include "core/stats.h"
#include "integrators/integrator.h"
#include "integrators/surface_flux.h"

namespace {

int run(const std::string& scene_path, const std::vector<std::string>& defines,
        const std::vector<double>& centre, const std::vector<double>& normal, double radius,
        int samples) {
  lmm::SceneLoadOptions load;
  load.overrides = defines;
  const lmm::Scene scene = lmm::load_scene(scene_path, load);
  const auto tracer = lmm::make_embree_tracer(scene);
  // The disc need not be in view: a view's light mesh would lack the points it reads.
  lmm::IntegratorSettings settings = scene.integrator;
  settings.light_mesh.lattice_points = lmm::LatticePoints::All;
  auto integrator = lmm::make_integrator(scene, *tracer, settings);
  const lmm::Timer timer;
  lmm::Stats stats;
  integrator->prepare(stats);
  const double prepare_s = timer.seconds();
  lmm::FluxDisc disc;
  disc.centre = {centre[0], centre[1], centre[2]};
  disc.normal = {normal[0], normal[1], normal[2]};
  disc.radius = radius;
  disc.samples_per_radius = samples;
  const lmm::SurfaceFlux f =
      lmm::integrate_direct_light(scene, *tracer, integrator->direct_lighting(), disc);
  std::printf("%s\n", fmt::format("flux {:.6f} points {} missed {} prepare_s {:.3f}", f.flux,
                                  f.points, f.missed, prepare_s)
                          .c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "lmm_flux: the direct light (mean of R, G, B, times area) a method delivers to a disc of "
      "the scene's surfaces; the method and its settings come from the scene's integrator block "
      "and -D overrides"};
  std::string scene_path;
  std::vector<std::string> defines;
  std::vector<double> centre, normal{0, 1, 0};
  double radius = 1.0;
  int samples = 64;
  app.add_option("scene", scene_path, "Scene file")->required();
  app.add_option("-D,--define", defines,
                 "Override a scene value, e.g. -D integrator.method=lmm "
                 "-D integrator.light_mesh.step=0.05");
  app.add_option("--centre", centre, "Disc centre x y z, on the surface")
      ->expected(3)
      ->required();
  app.add_option("--normal", normal, "Disc normal x y z (default 0 1 0)")->expected(3);
  app.add_option("--radius", radius, "Disc radius (default 1)")->check(CLI::PositiveNumber);
  app.add_option("--samples", samples, "Grid points per radius along each axis (default 64)")
      ->check(CLI::Range(1, 4096));
  try {
    app.parse(argc, argv);
    return run(scene_path, defines, centre, normal, radius, samples);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "lmm_flux: error: %s (see --help)\n", e.what());
    return 2;
  } catch (const lmm::Error& e) {
    std::fprintf(stderr, "lmm_flux: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lmm_flux: internal error: %s\n", e.what());
    return 2;
  }
}
