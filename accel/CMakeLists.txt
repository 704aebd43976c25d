# accel: the only code that includes Embree. Its headers expose no Embree types.
add_library(lmm_accel STATIC
  ray_tracer.cpp
  embree_tracer.cpp
  embree_scene.cpp
  embree_filters.cpp
  brute_force_tracer.cpp
  raw_throughput.cpp
  sphere_paths.cpp
  light_path_trace.cpp
  path_wavefront.cpp
  path_tubes.cpp
  light_paths.cpp)
target_link_libraries(lmm_accel
  PUBLIC lmm_core TBB::tbb
  PRIVATE embree)
