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
# the front end's part of the pipeline (cli.c: options, load and check);
# pipeline_main loads through it too, so `check` refuses what `run` would
add_library(cp_cli STATIC src/cli.c)
target_link_libraries(cp_cli PUBLIC cp_core)
target_link_libraries(cp_pipeline PUBLIC cp_cli)

# The engine module (engine.h): every stage and its libraries, opened by the
# front end when a command computes something.  One exported symbol (the
# static libraries are built -fPIC, -fvisibility=hidden: CMakeLists.txt).
add_library(cartpend_engine MODULE src/engine_mod.c)
set_target_properties(cartpend_engine PROPERTIES PREFIX "" OUTPUT_NAME cartpend-engine)
target_link_libraries(cartpend_engine PRIVATE cp_pipeline cp_figures cp_warnings)
target_link_options(cartpend_engine PRIVATE LINKER:--as-needed LINKER:-O1)
if(NOT CARTPEND_SANITIZE)
  # every symbol resolved at link time (a sanitizer's runtime comes with the executable)
  target_link_options(cartpend_engine PRIVATE LINKER:-z,defs)
endif()

# The executable: the front end only (main.c, cli.c, the case loader), linked
# with libc, libm, libyaml, libnettle: --as-needed drops the libraries of the
# static libraries' link interfaces (SUNDIALS, ...) it uses nothing of.
include(GNUInstallDirs)
set(CP_ENGINE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cartpend)
file(RELATIVE_PATH CP_ENGINE_REL_DIR /${CMAKE_INSTALL_BINDIR} /${CP_ENGINE_INSTALL_DIR})
add_executable(cartpend src/main.c src/engine.c)
target_link_libraries(cartpend PRIVATE cp_cli cp_warnings ${CMAKE_DL_LIBS})
target_link_options(cartpend PRIVATE LINKER:--as-needed LINKER:-O1)
target_include_directories(cartpend PRIVATE src/plot) # plot.h: pl_parse_width (plot_width.c, in cp_util)
target_compile_definitions(cartpend PRIVATE CP_ENGINE_REL_DIR="${CP_ENGINE_REL_DIR}")
add_dependencies(cartpend cartpend_engine) # a build of the program has its module
install(TARGETS cartpend RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS cartpend_engine LIBRARY DESTINATION ${CP_ENGINE_INSTALL_DIR})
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

# the front end without its module, a broken module, an installed tree (tests/test_engine.sh)
add_test(NAME test_engine COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_engine.sh
  $<TARGET_FILE:cartpend> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(test_engine PROPERTIES TIMEOUT 120
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/test_render_lsan.supp")
