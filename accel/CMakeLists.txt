# accel: the only code that includes Embree, and nothing but acceleration. Its headers expose no
# Embree types.
add_library(lmm_accel STATIC
  ray_tracer.cpp
  embree_tracer.cpp
  embree_scene.cpp
  embree_filters.cpp
  brute_force_tracer.cpp
  box_hierarchy.cpp)
target_link_libraries(lmm_accel
  PUBLIC lmm_core TBB::tbb
  PRIVATE embree)

# The raw Embree throughput benchmark: a tool (lmm embree-limit, lmm bench, the micro-benchmark),
# not part of the renderer, so no renderer library links it. It stays here for the private Embree
# header.
add_library(lmm_raw_throughput STATIC raw_throughput.cpp)
target_link_libraries(lmm_raw_throughput PUBLIC lmm_core TBB::tbb PRIVATE lmm_accel embree)
