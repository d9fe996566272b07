# plot: cairo/Pango plotting library (cp_plot) and the paper's figure types
# (cp_figures), their tests and the bench_plot benchmark.
pkg_check_modules(PLOTDEPS REQUIRED IMPORTED_TARGET cairo cairo-png cairo-svg cairo-pdf
  pangocairo pangoft2 fontconfig)
pkg_check_modules(LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)

add_library(cp_plot STATIC src/plot/plot.c src/plot/plot_text.c src/plot/plot_geom.c src/plot/plot_layout.c
  src/plot/plot_draw.c src/plot/plot_save.c src/plot/ticks.c src/plot/plot_fonts.c)
target_include_directories(cp_plot PUBLIC src/plot)
# figure PNGs are written by cp_png (libdeflate; cmake/render.cmake), formats drawn in helper threads
target_link_libraries(cp_plot PUBLIC cp_util cp_png PkgConfig::PLOTDEPS Threads::Threads m)

# --width's parser is in cp_util: the front end has it without the plot library
target_sources(cp_util PRIVATE src/plot/plot_width.c)

add_library(cp_figures STATIC src/figures.c)
target_link_libraries(cp_figures PUBLIC cp_plot)

cp_add_test(test_plot_ticks cp_plot)
cp_add_test(test_plot cp_plot PkgConfig::LIBXML2)
cp_add_test(test_figures cp_figures PkgConfig::LIBXML2)
cp_add_test(test_plot_threads cp_figures)
cp_add_test(test_plot_simplify cp_plot)

add_executable(bench_plot bench/bench_plot.c)
target_link_libraries(bench_plot PRIVATE cp_figures cp_warnings)
target_compile_definitions(bench_plot PRIVATE CP_BENCH_DEMO_DIR="${CMAKE_BINARY_DIR}/demo")
# fontconfig's own caches show up as leaks under LeakSanitizer; only those
# (frames inside libfontconfig) are suppressed.
set_tests_properties(test_plot test_figures test_plot_threads test_plot_simplify PROPERTIES
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/lsan_plot.supp")
