# Refracted light paths: the exact one-sphere solver (integrators/light_paths/sphere_paths.h) and
# the general finder (integrators/light_paths/light_paths.h).
lmm_test(light_path_tests SOURCES
  sphere_paths_test.cpp
  sphere_paths_caustics_test.cpp
  light_paths_test.cpp
  light_paths_cases_test.cpp
  light_paths_stiff_test.cpp
  footprint_mean_test.cpp
  light_paths_budget_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/accel/test_scenes.cpp
  LIBS lmm_light_paths
  SLOW LightPathCases.* LightPathFinder.TessellatedSphereConvergesToExactSolver
       LightPathFinder.WavefrontOnAnalyticSphereMatchesExactSolver
       LightPathFinder.PathVerticesLieOnTheSurfacesAndObeySnell
       SpherePaths.NoPathMissedAgainstADenseForwardFan SpherePaths.GridRefinementFindsTheSamePaths
       SpherePaths.FluxThrough* SpherePaths.RandomPathsRetraceThroughXAndObeySnell
       SpherePaths.StiffCasesStayFiniteAndFast)
