# study: parameter studies — heat maps and small-multiple line figures on the
# plot library, their tests, and the Slurm test (label "slurm").
target_sources(cp_plot PRIVATE src/plot/heatmap.c)
cp_add_test(test_heatmap cp_plot PkgConfig::LIBXML2)
set_tests_properties(test_heatmap PROPERTIES
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/lsan_plot.supp")
