lmm_test(lightmesh_tests SOURCES
  lattice_test.cpp
  needed_points_test.cpp
  preprocessing_test.cpp
  shared_preprocessing_test.cpp
  interpolation_test.cpp
  psi_smooth_weight_test.cpp
  candidate_cells_test.cpp
  cache_test.cpp
  cache_from_memory_test.cpp
  instancing_test.cpp
  shaft_proofs_test.cpp
  convex_meshes_test.cpp
  LIBS lmm_lightmesh)
