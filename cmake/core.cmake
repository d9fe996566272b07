# core: file utilities, linear algebra, model equations (cp_util), the one
# CVODES set-up (cp_ode: simulation, slow flows and shooting integrate through
# it), then case files and simulation (cp_core).
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)
add_library(cp_util STATIC src/util/fs.c src/util/sig.c src/util/log.c src/util/buf.c src/model.c src/linalg.c)
target_include_directories(cp_util PUBLIC src src/util ${CMAKE_BINARY_DIR}/generated)
# LAPACK is opened on first use (linalg.c: dlopen), not linked: every command starts faster
target_link_libraries(cp_util PUBLIC cp_warnings PkgConfig::NETTLE Threads::Threads m ${CMAKE_DL_LIBS})
target_sources(cp_util PRIVATE src/util/csv.c) # full-precision CSV numbers (every CSV writer)
# csv.c's shortest round-trip digits: std::to_chars of the C++ library behind
# dtoa.cc, the one C++ file.  libstdc++ and libgcc are linked statically (only
# to_chars is taken), so no C++ runtime is loaded at start-up, and kept out of
# the engine module's exports (engine.h: one symbol).
enable_language(CXX)
add_library(cp_dtoa STATIC src/util/dtoa.cc)
set_target_properties(cp_dtoa PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF
  CXX_VISIBILITY_PRESET hidden)
target_compile_options(cp_dtoa PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wundef
  -Wcast-qual -Wold-style-cast -fno-exceptions -fno-rtti $<$<BOOL:${CARTPEND_WERROR}>:-Werror>)
if(CARTPEND_SANITIZE) # the digits land in csv.c's buffers: checked too (vptr needs RTTI)
  target_compile_options(cp_dtoa PRIVATE -fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all)
endif()
include(CheckLinkerFlag)
check_linker_flag(CXX -static-libstdc++ CP_HAVE_STATIC_LIBSTDCXX) # a system without libstdc++.a links it dynamically
if(CP_HAVE_STATIC_LIBSTDCXX)
  target_link_options(cp_dtoa INTERFACE -static-libstdc++ -static-libgcc
    LINKER:--exclude-libs,libstdc++.a:libgcc.a:libgcc_eh.a)
endif()
target_link_libraries(cp_util PUBLIC cp_dtoa)
target_sources(cp_util PRIVATE src/util/trace.c src/util/cores.c src/util/pool.c) # CARTPEND_TRACE timeline; the shared core budget; the task graph of a run

add_library(cp_ode STATIC src/ode.c)
target_link_libraries(cp_ode PUBLIC cp_util cp_sundials)

add_library(cp_core STATIC src/case.c src/case_keys.c src/case_read.c src/case_check.c src/anim_opts.c src/outpath.c src/sim.c src/meta.c)
target_link_libraries(cp_core PUBLIC cp_util cp_ode PkgConfig::YAML)

# test helper: tiny assertion macros shared by every test program
add_library(cp_testlib INTERFACE)
target_include_directories(cp_testlib INTERFACE tests)

# cp_add_test(name libs...): tests/<name>.c linked with libs, run by ctest.
function(cp_add_test name)
  if(NOT EXISTS ${CMAKE_SOURCE_DIR}/tests/${name}.c)
    message(WARNING "tests/${name}.c missing: test ${name} not built")
    return()
  endif()
  add_executable(${name} tests/${name}.c)
  target_link_libraries(${name} PRIVATE ${ARGN} cp_testlib cp_warnings)
  target_compile_definitions(${name} PRIVATE CP_TEST_DATA="${CP_TEST_DATA}"
    CP_SOURCE_DIR="${CMAKE_SOURCE_DIR}" CP_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_test(NAME ${name} COMMAND ${name})
endfunction()

cp_add_test(test_model cp_util)
cp_add_test(test_buf cp_util)
cp_add_test(test_csv cp_util) # csv_fmt = the %.15g..%.17g loop, byte for byte
add_executable(bench_csv bench/bench_csv.c) # ns per CSV number: loop, previous, current
target_link_libraries(bench_csv PRIVATE cp_util cp_warnings)
cp_add_test(test_case cp_core)
cp_add_test(test_sim cp_core)
cp_add_test(test_pool cp_util) # the task graph and the core budget (src/util/pool.h, cores.h)
