add_subdirectory(light_paths)

# integrators: one per file pair over a shared Whitted tree walker and tile renderer.
add_library(lmm_integrators STATIC
  whitted_walker.cpp
  shading.cpp
  tile_renderer.cpp
  hit_tape.cpp
  rrta.cpp
  light_sampling.cpp
  lmm.cpp
  refracted_path_source.cpp
  light_path_setup.cpp
  resource_limits.cpp
  integrator_registry.cpp
  render_job.cpp
  surface_flux.cpp)
target_link_libraries(lmm_integrators PUBLIC lmm_lightmesh lmm_light_paths TBB::tbb)
