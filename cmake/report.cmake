# report: results -> static HTML report (templates/ rendered by src/report/tmpl.c).
# cp_report depends on cp_util only (no SUNDIALS, no other stage).
# libcmark renders docs/theory.md into every report (theory.html).
pkg_check_modules(CMARK REQUIRED IMPORTED_TARGET libcmark)
add_library(cp_report STATIC src/report/tmpl.c src/report/report.c src/report/report_folder.c
  src/report/report_entry.c)
target_include_directories(cp_report PUBLIC src/report)
target_link_libraries(cp_report PUBLIC cp_util PRIVATE PkgConfig::CMARK)
target_compile_definitions(cp_report PRIVATE
  CP_TEMPLATE_INSTALL_DIR="${CMAKE_INSTALL_PREFIX}/share/cartpend/templates"
  CP_DOCS_INSTALL_DIR="${CMAKE_INSTALL_PREFIX}/share/cartpend/docs")
install(DIRECTORY templates/ DESTINATION share/cartpend/templates)
install(FILES docs/theory.md DESTINATION share/cartpend/docs)

cp_add_test(test_tmpl cp_report)

# Synthetic sample report (cairo-drawn figures and frames) for the tests below.
pkg_check_modules(REPORT_CAIRO REQUIRED IMPORTED_TARGET cairo fontconfig)
add_library(cp_report_fixture STATIC tests/test_report_fixture.c)
target_link_libraries(cp_report_fixture PUBLIC cp_report PkgConfig::REPORT_CAIRO cp_testlib PRIVATE cp_warnings)
target_compile_definitions(cp_report_fixture PRIVATE CP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# test_report_sample OUT: writes the sample report (also used for screenshots).
add_executable(test_report_sample tests/test_report_sample.c)
target_link_libraries(test_report_sample PRIVATE cp_report_fixture cp_warnings)
add_test(NAME report_sample COMMAND test_report_sample ${CMAKE_BINARY_DIR}/report-sample/out)
set_tests_properties(report_sample PROPERTIES FIXTURES_SETUP report_sample)

cp_add_test(test_report cp_report_fixture)
cp_add_test(test_report_atomic cp_report_fixture)

# The browser test: headless Chromium via Playwright (tests/browser).  Skips
# (exit 77) only when node, chromium or playwright-core is missing, and says so.
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE)
  add_test(NAME test_report_browser
    COMMAND ${NODE_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/browser/report_browser.mjs
            ${CMAKE_BINARY_DIR}/report-sample/out)
else()
  add_test(NAME test_report_browser COMMAND ${CMAKE_COMMAND} -E echo
    "SKIPPED test_report_browser: node is not installed (run scripts/setup.sh)")
  set_tests_properties(test_report_browser PROPERTIES PASS_REGULAR_EXPRESSION "SKIPPED")
endif()
set_tests_properties(test_report_browser PROPERTIES FIXTURES_REQUIRED report_sample
  TIMEOUT 90 SKIP_RETURN_CODE 77)

# cp_case -> parameter tables of a page (needs cp_core; cp_report does not).
add_library(cp_report_params STATIC src/report/report_params.c)
target_link_libraries(cp_report_params PUBLIC cp_report cp_core)
cp_add_test(test_report_params cp_report_params)
