# study: parameter studies — heat maps and small-multiple line figures on the
# plot library, their tests, and the Slurm test (label "slurm").
target_sources(cp_plot PRIVATE src/plot/heatmap.c)
cp_add_test(test_heatmap cp_plot PkgConfig::LIBXML2)
set_tests_properties(test_heatmap PROPERTIES
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/lsan_plot.supp")

# sharded runs: the per-case result store (the split and the shard run, shard.c, are in cp_pipeline)
add_library(cp_study STATIC src/results.c)
target_include_directories(cp_study PUBLIC src)
target_link_libraries(cp_study PUBLIC cp_analysis cp_core)
cp_add_test(test_results cp_pipeline)

# sharded == unsharded (three shards at once into one OUT), and the same on
# a one-node Slurm cluster started by the test (label "slurm"); a study page
# past 64 cases (8 curves a panel, the table, lazy images)
foreach(t test_shard test_slurm test_study_page)
  add_test(NAME ${t} COMMAND bash ${CMAKE_SOURCE_DIR}/tests/${t}.sh $<TARGET_FILE:cartpend> ${CMAKE_SOURCE_DIR})
  set_tests_properties(${t} PROPERTIES TIMEOUT 300
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/test_render_lsan.supp")
endforeach()
set_tests_properties(test_slurm PROPERTIES LABELS slurm)
