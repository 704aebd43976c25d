lmm_test(accel_tests SOURCES
  test_scenes.cpp
  tracer_agreement_test.cpp
  transmittance_test.cpp
  watertight_test.cpp
  instancing_test.cpp
  box_hierarchy_test.cpp
  LIBS lmm_accel)

# The raw Embree benchmark is a target of its own (lmm_raw_throughput), tested on its own.
lmm_test(raw_throughput_tests SOURCES raw_throughput_test.cpp test_scenes.cpp
  LIBS lmm_raw_throughput lmm_accel)
