# light_paths: the refracted light-path solver (exact paths through spheres, the general
# wavefront + Newton search through meshes). Light transport, not acceleration: it needs only the
# RayTracer interface, and neither it nor lightmesh/ knows the other.
add_library(lmm_light_paths STATIC
  sphere_paths.cpp
  light_path_trace.cpp
  path_wavefront.cpp
  path_tubes.cpp
  light_paths.cpp
  footprint_mean.cpp)
target_link_libraries(lmm_light_paths PUBLIC lmm_accel TBB::tbb)
