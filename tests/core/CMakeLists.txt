lmm_test(core_scene_tests SOURCES
  json_test.cpp
  scene_loader_test.cpp
  light_array_test.cpp
  shapes_test.cpp
  instances_test.cpp
  mesh_loader_test.cpp
  gltf_loader_test.cpp
  model_stage_test.cpp
  readers_from_memory_test.cpp
  mesh_generator_test.cpp
  LIBS lmm_core lmm_generate
  SLOW PlyLoader.MillionTriangleBinaryLoadsFast)
lmm_test(core_image_tests SOURCES
  image_io_test.cpp
  image_compare_test.cpp
  stats_test.cpp
  progress_test.cpp
  LIBS lmm_core)
lmm_test(core_math_tests SOURCES
  math_test.cpp
  hash_test.cpp
  LIBS lmm_core)
