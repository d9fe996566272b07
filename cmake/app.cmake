# app: the cartpend command.  cp_pipeline: the stage lists (pipeline.c), the
# case stages (stages.c), the figure registry (figtypes.c), the report pages
# (report/pages.c), the result cache (cache.c, cache_run.c) and the shard run
# (shard.c), over every stage library.
add_library(cp_pipeline STATIC src/pipeline.c src/stages.c src/figtypes.c src/fig_fold2p.c src/cache.c src/cache_run.c src/shard.c src/report/pages.c src/study.c)
target_include_directories(cp_pipeline PUBLIC src src/report)
cp_add_test(test_cache cp_pipeline)
cp_add_test(test_figtypes cp_pipeline)
cp_add_test(test_report_study cp_pipeline)
target_link_libraries(cp_pipeline PUBLIC cp_core cp_analysis cp_figures cp_report_params cp_anim cp_study)
add_executable(cartpend src/main.c)
target_link_libraries(cartpend PRIVATE cp_pipeline cp_figures cp_warnings)
install(TARGETS cartpend RUNTIME DESTINATION bin)
install(DIRECTORY cases/ DESTINATION share/cartpend/cases)

# benchmarks: `cmake --build build --target bench` builds and runs every bench_*
add_executable(bench_sim bench/bench_sim.c)
target_link_libraries(bench_sim PRIVATE cp_core cp_warnings)
set(CP_BENCHES bench_sim bench_steady bench_exact bench_hb bench_plot bench_render)
list(APPEND CP_BENCHES bench_csv) # CSV number formatting (cmake/core.cmake)
set(CP_BENCH_CMDS)
foreach(b ${CP_BENCHES})
  if(TARGET ${b})
    list(APPEND CP_BENCH_CMDS COMMAND ${b})
  endif()
endforeach()
add_custom_target(bench ${CP_BENCH_CMDS} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} USES_TERMINAL)

# the whole pipeline end to end (report, browser, cache, atomicity, bad input)
add_test(NAME test_pipeline COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_pipeline.sh
  $<TARGET_FILE:cartpend> ${CMAKE_SOURCE_DIR})
set_tests_properties(test_pipeline PROPERTIES TIMEOUT 600
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/test_render_lsan.supp")

# faults during a run: disk full, read-only OUT, signals, kills, concurrent runs,
# cache corruption, links inside OUT (issue 10's run-side classes)
add_test(NAME test_faults COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_faults.sh
  $<TARGET_FILE:cartpend> ${CMAKE_SOURCE_DIR})
set_tests_properties(test_faults PROPERTIES TIMEOUT 600
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/test_render_lsan.supp")

# hostile case files: exit status, file:line:col, nothing written, time and memory bounds
add_test(NAME test_hostile COMMAND bash ${CMAKE_SOURCE_DIR}/tests/hostile/run.sh
  $<TARGET_FILE:cartpend> ${CMAKE_SOURCE_DIR})
set_tests_properties(test_hostile PROPERTIES TIMEOUT 300)
if(CARTPEND_SANITIZE)
  set_tests_properties(test_hostile PROPERTIES ENVIRONMENT "CP_HOSTILE_SANITIZED=1")
endif()
include(${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz.cmake)

# the project explains itself: nothing cites the reading notes or a file outside the repository
add_test(NAME test_citations COMMAND bash -c
  "! grep -rnE 'NOTES(\\.md)? ?§|NOTES\\.md|\\.\\./shared|shared/paper' src templates docs README.md cases scripts"
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
