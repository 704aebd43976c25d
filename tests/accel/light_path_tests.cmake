# Exact refracted light paths through one sphere (accel/sphere_paths.h).
lmm_test(light_path_tests SOURCES sphere_paths_test.cpp sphere_paths_caustics_test.cpp LIBS lmm_accel)
