# report: results -> static HTML report (templates/ rendered by src/report/tmpl.c).
# cp_report depends on cp_util only (no SUNDIALS, no other stage).
add_library(cp_report STATIC src/report/tmpl.c)
target_include_directories(cp_report PUBLIC src/report)
target_link_libraries(cp_report PUBLIC cp_util)

cp_add_test(test_tmpl cp_report)
