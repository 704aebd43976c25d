# lightmesh: lattice, sparse storage, preprocessing, interpolation (algorithm Psi).
# It knows no integrator.
add_library(lmm_lightmesh STATIC
  lattice.cpp
  distance.cpp
  sole_surfaces.cpp
  convex_meshes.cpp
  needed_points.cpp
  needed_points_search.cpp
  sparse_lattice.cpp
  value_source.cpp
  shaft_proofs.cpp
  shaft_faces.cpp
  shaft_light_runs.cpp
  light_mesh.cpp
  interpolation.cpp
  candidate_cells.cpp
  lattice_use.cpp
  light_mesh_cache.cpp)
target_link_libraries(lmm_lightmesh PUBLIC lmm_accel TBB::tbb)
