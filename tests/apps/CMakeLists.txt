# End-to-end: run the built binary on scene files and check exit codes and messages.
add_test(NAME cli_end_to_end
  COMMAND ${CMAKE_COMMAND} -E env LMM=$<TARGET_FILE:lmm> LMM_SOURCE_DIR=${PROJECT_SOURCE_DIR}
          bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh)
set_tests_properties(cli_end_to_end PROPERTIES TIMEOUT 300 LABELS fast)
add_test(NAME cli_outputs_end_to_end
  COMMAND ${CMAKE_COMMAND} -E env LMM=$<TARGET_FILE:lmm> LMM_SOURCE_DIR=${PROJECT_SOURCE_DIR}
          bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_outputs_test.sh)
set_tests_properties(cli_outputs_end_to_end PROPERTIES TIMEOUT 300 LABELS fast)

# The HTML report in headless Chromium (skipped, exit 77, where Chromium is absent).
add_test(NAME html_report_in_chromium
  COMMAND ${CMAKE_COMMAND} -E env LMM=$<TARGET_FILE:lmm> LMM_SOURCE_DIR=${PROJECT_SOURCE_DIR}
          LMM_ARTIFACTS=${PROJECT_BINARY_DIR}/test_artifacts
          bash ${CMAKE_CURRENT_SOURCE_DIR}/html_report_test.sh)
set_tests_properties(html_report_in_chromium PROPERTIES TIMEOUT 300 LABELS fast SKIP_RETURN_CODE 77)

# The bench sweeps and the report on the tiny test preset; the real model and its sweep.
lmm_test(bench_tests SOURCES bench_test.cpp bench_files_test.cpp report_html_test.cpp bench_compare_test.cpp
  model_scene_test.cpp
  LIBS lmm_bench
  SLOW TinyBench.* ModelScene.*)
target_include_directories(bench_tests PRIVATE ${PROJECT_SOURCE_DIR})

# Renders under mpirun -np 1, 2 and 3 against one process's (skipped, exit 77, without MPI).
add_test(NAME mpi_render
  COMMAND ${CMAKE_COMMAND} -E env LMM=$<TARGET_FILE:lmm> LMM_SOURCE_DIR=${PROJECT_SOURCE_DIR}
          LMM_HAVE_MPI=${LMM_HAVE_MPI}
          bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.sh)
set_tests_properties(mpi_render PROPERTIES TIMEOUT 600 LABELS slow SKIP_RETURN_CODE 77)
