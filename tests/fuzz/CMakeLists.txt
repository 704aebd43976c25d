# libFuzzer targets for the readers of untrusted input (-DLMM_FUZZ=ON, clang; preset "fuzz").
# scripts/run_fuzzers.sh runs them; README.md, section Fuzzing. Each target is instrumented with
# ASan and UBSan like the libraries (lmm_flags), and links libFuzzer's main.
function(lmm_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE LMM_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus")
endfunction()

lmm_fuzzer(scene_fuzzer SOURCES scene_fuzzer.cpp LIBS lmm_core)
lmm_fuzzer(ply_fuzzer SOURCES ply_fuzzer.cpp LIBS lmm_core)
lmm_fuzzer(obj_fuzzer SOURCES obj_fuzzer.cpp LIBS lmm_core)
lmm_fuzzer(gltf_fuzzer SOURCES gltf_fuzzer.cpp LIBS lmm_core)
lmm_fuzzer(light_mesh_cache_fuzzer SOURCES light_mesh_cache_fuzzer.cpp LIBS lmm_lightmesh)

# Writes the light-mesh cache seeds (the cache format changes with its version, so they are made
# by this build rather than committed).
add_executable(make_cache_seeds make_cache_seeds.cpp)
target_link_libraries(make_cache_seeds PRIVATE lmm_lightmesh)
