lmm_test(accel_tests SOURCES
  test_scenes.cpp
  tracer_agreement_test.cpp
  transmittance_test.cpp
  watertight_test.cpp
  instancing_test.cpp
  raw_throughput_test.cpp
  LIBS lmm_accel)
include(${CMAKE_CURRENT_SOURCE_DIR}/light_path_tests.cmake)
