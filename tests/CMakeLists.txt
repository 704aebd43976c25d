find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per module, mirroring the libraries. Each case gets the CTest label `fast`,
# or `slow` when one of the gtest filter patterns in SLOW names it: cases taking over a second in
# the release build, and those that assert a time limit. The sanitizer build (README.md, section
# Sanitizers and fuzzing) runs only the fast ones.
function(lmm_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;SLOW" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    LMM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LMM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(T_SLOW)
    list(JOIN T_SLOW ":" slow)
    gtest_discover_tests(${name} TEST_FILTER "${slow}" DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT 300 LABELS slow)
    gtest_discover_tests(${name} TEST_FILTER "-${slow}" DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT 300 LABELS fast)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS fast)
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(accel)
add_subdirectory(lightmesh)
add_subdirectory(integrators)
add_subdirectory(apps)

# The library layering (core < accel < lightmesh | integrators/light_paths < integrators < apps,
# Embree only in accel/, no printing in the libraries), and proof that the check catches each
# kind of violation on small bad trees.
add_test(NAME layering
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_layering.sh ${PROJECT_SOURCE_DIR})
add_test(NAME layering_check_catches_bad_includes
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/layering_test.sh
          ${PROJECT_SOURCE_DIR}/scripts/check_layering.sh)
set_tests_properties(layering layering_check_catches_bad_includes PROPERTIES LABELS fast)
