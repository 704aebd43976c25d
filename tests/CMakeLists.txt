find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per module, mirroring the libraries.
function(lmm_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    LMM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LMM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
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
