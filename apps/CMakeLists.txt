# apps: thin CLI mains. Only code here exits the process.
# Tools, not the renderer: libraries that lmm and the tests link, which no renderer library links.
# The benchmark scene generator (lmm generate).
add_library(lmm_generate STATIC generate/mesh_generator.cpp)
target_link_libraries(lmm_generate PUBLIC lmm_core)

# The benchmark sweeps, their report and contact sheets, a library so that tests can run a tiny
# sweep.
add_library(lmm_bench STATIC bench/bench_runner.cpp bench/bench_io.cpp bench/bench_report.cpp
            bench/bench_sheets.cpp bench/contact_sheet.cpp)
target_link_libraries(lmm_bench
  PUBLIC lmm_integrators lmm_generate lmm_raw_throughput fmt::fmt
  PRIVATE OpenImageIO::OpenImageIO)

add_executable(lmm
  lmm_main.cpp
  cli_options.cpp
  render_command.cpp
  scene_command.cpp
  compare_command.cpp
  generate_command.cpp
  embree_limit_command.cpp
  figures_command.cpp
  bench_command.cpp)
target_link_libraries(lmm PRIVATE lmm_bench lmm_integrators CLI11::CLI11 fmt::fmt)
# The binary is build/lmm, as README.md promises.
set_target_properties(lmm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The raw Embree micro-benchmark (Google Benchmark): not a test, run by hand or by lmm bench.
find_package(benchmark REQUIRED)
add_executable(lmm_embree_microbench bench/embree_microbench.cpp)
target_link_libraries(lmm_embree_microbench PRIVATE lmm_raw_throughput lmm_generate benchmark::benchmark)
target_include_directories(lmm_embree_microbench PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(lmm_embree_microbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The direct light delivered to a disc of a surface (integrators/surface_flux.h): LMM's caustic
# flux against RRTA's, run by scripts/caustic_flux_sweep.sh.
add_executable(lmm_flux flux_main.cpp)
target_link_libraries(lmm_flux PRIVATE lmm_integrators CLI11::CLI11 fmt::fmt)
set_target_properties(lmm_flux PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
