# analysis (asymptotics): the paper's multiple-scales solution, both slow flows
# and their steady states (cp_slowflow), and the per-case analysis driver
# (cp_analysis, which also uses the exact periodic responses of cp_exact).
set(CP_SLOWFLOW_SRC src/analysis/slowflow.c)
foreach(f mms steady)
  if(EXISTS ${CMAKE_SOURCE_DIR}/src/analysis/${f}.c)
    list(APPEND CP_SLOWFLOW_SRC src/analysis/${f}.c)
  endif()
endforeach()
add_library(cp_slowflow STATIC ${CP_SLOWFLOW_SRC})
target_include_directories(cp_slowflow PUBLIC src src/analysis)
target_link_libraries(cp_slowflow PUBLIC cp_util cp_core cp_sundials)

cp_add_test(test_slowflow cp_slowflow)
