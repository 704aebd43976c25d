# Refracted light paths: the exact one-sphere solver (accel/sphere_paths.h) and the general
# finder (accel/light_paths.h).
lmm_test(light_path_tests SOURCES
  sphere_paths_test.cpp
  sphere_paths_caustics_test.cpp
  light_paths_test.cpp
  light_paths_cases_test.cpp
  light_paths_stiff_test.cpp
  test_scenes.cpp
  LIBS lmm_accel)
