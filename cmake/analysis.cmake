# analysis (asymptotics): the paper's multiple-scales solution, both slow flows
# and their steady states (cp_slowflow), and the per-case analysis driver
# (cp_analysis, which also uses the exact periodic responses of cp_exact).
set(CP_SLOWFLOW_SRC src/analysis/slowflow.c)
foreach(f mms steady steady_quintic modal modal_trace)
  if(EXISTS ${CMAKE_SOURCE_DIR}/src/analysis/${f}.c)
    list(APPEND CP_SLOWFLOW_SRC src/analysis/${f}.c)
  endif()
endforeach()
add_library(cp_slowflow STATIC ${CP_SLOWFLOW_SRC})
target_include_directories(cp_slowflow PUBLIC src src/analysis)
target_link_libraries(cp_slowflow PUBLIC cp_util cp_core cp_sundials)

cp_add_test(test_slowflow cp_slowflow)
cp_add_test(test_steady cp_slowflow)

# benchmark (not a test): quintic steady states on 201 sigma1 points
add_executable(bench_steady bench/bench_steady.c)
target_link_libraries(bench_steady PRIVATE cp_slowflow cp_warnings)
cp_add_test(test_mms cp_slowflow)
cp_add_test(test_slowflow_mms cp_slowflow)

# the per-case driver: needs the exact periodic responses of cmake/exact.cmake
if(TARGET cp_exact OR EXISTS ${CMAKE_SOURCE_DIR}/cmake/exact.cmake)
  # the stage's registry and driver (analysis.c) and its methods' run functions (methods.c)
  add_library(cp_analysis STATIC src/analysis/analysis.c src/analysis/methods.c src/analysis/modal_run.c
              src/analysis/hb_run.c)
  target_sources(cp_analysis PRIVATE src/analysis/outputs.c) # exact_at.csv, events.csv
  target_sources(cp_analysis PRIVATE src/analysis/wide.c) # exact_wide.csv: both coupled modes
  target_link_libraries(cp_analysis PUBLIC cp_slowflow cp_exact cp_core)
  cp_add_test(test_analysis cp_analysis)
  cp_add_test(test_fold2p cp_analysis) # also the stage's hb and fold2p rows
  cp_add_test(test_wide cp_analysis) # the wide row: both coupled modes, against shooting
endif()

# modal asymptotics (docs/theory.md §8): coefficients against the model, states,
# accuracy against the exact response (needs cp_exact's shooting)
if(TARGET cp_exact OR EXISTS ${CMAKE_SOURCE_DIR}/cmake/exact.cmake)
  # each method's frequency response beside the exact one, and the errors
  add_library(cp_modal_cmp STATIC src/analysis/modal_cmp.c)
  target_link_libraries(cp_modal_cmp PUBLIC cp_slowflow cp_exact)
  target_link_libraries(cp_analysis PUBLIC cp_modal_cmp) # the accuracy row's slopes in f (mc_slopes)
  cp_add_test(test_modal cp_modal_cmp)
  # the accuracy table of docs/theory.md §8 (a study program, not a test)
  add_executable(modal_accuracy bench/modal_accuracy.c)
  target_link_libraries(modal_accuracy PRIVATE cp_modal_cmp cp_core cp_warnings)
endif()
cp_add_test(test_outputs cp_analysis) # the files a user builds on (tests/test_outputs.c)
