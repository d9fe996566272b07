# tests/fuzz: libFuzzer harnesses for the case loader and the template
# engine, built with clang (-fsanitize=fuzzer,address,undefined) beside the
# main build, whatever compiler that uses.  Without clang: no fuzzers, no
# smoke test (said at configure time).
find_program(CP_CLANG NAMES clang clang-16 clang-15 clang-14)
if(NOT CP_CLANG)
  message(STATUS "clang not found: fuzz harnesses (tests/fuzz) not built")
  return()
endif()
set(CP_FUZZ_FLAGS -std=c11 -D_XOPEN_SOURCE=700 -g -O1 -fsanitize=fuzzer,address,undefined
  -fno-sanitize-recover=all -I${CMAKE_SOURCE_DIR}/src -I${CMAKE_SOURCE_DIR}/src/util
  -I${CMAKE_SOURCE_DIR}/src/report -I${CMAKE_SOURCE_DIR}/tests/fuzz)
set(CP_FUZZ_CASE_SRC tests/fuzz/fuzz_case.c src/case.c src/case_keys.c src/case_read.c src/case_check.c src/outpath.c
  src/model.c src/util/fs.c src/util/log.c src/util/buf.c)
set(CP_FUZZ_TMPL_SRC tests/fuzz/fuzz_tmpl.c src/report/tmpl.c src/util/fs.c src/util/log.c src/util/buf.c)
foreach(f case tmpl)
  string(TOUPPER ${f} F)
  set(srcs)
  foreach(s ${CP_FUZZ_${F}_SRC})
    list(APPEND srcs ${CMAKE_SOURCE_DIR}/${s})
  endforeach()
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/fuzz_${f}
    COMMAND ${CP_CLANG} ${CP_FUZZ_FLAGS} ${srcs} -o ${CMAKE_BINARY_DIR}/fuzz_${f} ${YAML_LDFLAGS} ${NETTLE_LDFLAGS} -lm
    DEPENDS ${srcs} ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz.h WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} COMMENT "fuzz harness fuzz_${f} (clang, libFuzzer)" VERBATIM)
endforeach()
add_custom_target(fuzzers ALL DEPENDS ${CMAKE_BINARY_DIR}/fuzz_case ${CMAKE_BINARY_DIR}/fuzz_tmpl)
# a few seconds each on the seed corpus: a crash or a broken promise fails
add_test(NAME test_fuzz_smoke COMMAND bash ${CMAKE_SOURCE_DIR}/tests/fuzz/run.sh ${CMAKE_BINARY_DIR} 3)
set_tests_properties(test_fuzz_smoke PROPERTIES TIMEOUT 120 LABELS no-sanitize)
