cmake_minimum_required(VERSION 3.20)
project(cartpend VERSION 0.1.0 LANGUAGES C)

# C11, one strict warning set for every target (see STYLE.md), warning-free.
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(CARTPEND_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(CARTPEND_WERROR "Treat warnings as errors (CI and developers; off for users)" OFF)
option(CARTPEND_WITH_OSMESA "Build the OSMesa render back end" ON)
option(CARTPEND_WITH_EGL "Build the EGL (surfaceless) render back end" ON)

# The static libraries also make the engine module (cmake/app.cmake): position
# independent, and nothing exported but the module's entry table (engine.h).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_C_VISIBILITY_PRESET hidden)

add_library(cp_warnings INTERFACE)
target_compile_options(cp_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wstrict-prototypes
  -Wmissing-prototypes -Wformat=2 -Wundef -Wcast-qual -Wvla)
if(CARTPEND_WERROR)
  target_compile_options(cp_warnings INTERFACE -Werror)
endif()
target_compile_definitions(cp_warnings INTERFACE _XOPEN_SOURCE=700)
if(CARTPEND_SANITIZE)
  target_compile_options(cp_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(cp_warnings INTERFACE -fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(LAPACK REQUIRED)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)

# SUNDIALS 6.x (Debian 12): CVODES, dense linear solver, Newton and fixed-point iterations.
find_library(SUNDIALS_CVODES sundials_cvodes REQUIRED)
find_library(SUNDIALS_NVEC sundials_nvecserial REQUIRED)
find_library(SUNDIALS_SUNMAT sundials_sunmatrixdense REQUIRED)
find_library(SUNDIALS_SUNLS sundials_sunlinsoldense REQUIRED)
find_library(SUNDIALS_NLS sundials_sunnonlinsolnewton REQUIRED)
find_library(SUNDIALS_NLSFP sundials_sunnonlinsolfixedpoint REQUIRED)
add_library(cp_sundials INTERFACE)
target_link_libraries(cp_sundials INTERFACE ${SUNDIALS_CVODES}
  ${SUNDIALS_SUNLS} ${SUNDIALS_SUNMAT} ${SUNDIALS_NLS} ${SUNDIALS_NLSFP} ${SUNDIALS_NVEC} m)

# Version and git commit, baked in for provenance (cmake/version.cmake):
# written now, and again at every build so a later pull is not misreported.
set(CP_VERSION_ARGS -DSRC=${CMAKE_SOURCE_DIR} -DBIN=${CMAKE_BINARY_DIR}
  -DVERSION=${PROJECT_VERSION} -DOUT=${CMAKE_BINARY_DIR}/generated/version.h)
execute_process(COMMAND ${CMAKE_COMMAND} ${CP_VERSION_ARGS}
  -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake)
add_custom_target(cp_version
  COMMAND ${CMAKE_COMMAND} ${CP_VERSION_ARGS} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/version.h
  COMMENT "" VERBATIM)

enable_testing()
set(CP_TEST_DATA ${CMAKE_SOURCE_DIR}/tests/data)

# Each pipeline stage lives in its own fragment: it builds a static library
# cp_<stage> and that stage's tests.  The core (case files, model, simulation)
# comes first; the others may depend on it.
include(cmake/core.cmake)
foreach(stage exact analysis plot render report study)
  if(EXISTS ${CMAKE_SOURCE_DIR}/cmake/${stage}.cmake)
    include(cmake/${stage}.cmake)
  endif()
endforeach()
include(cmake/app.cmake)

# every target whose sources include version.h waits for cp_version
foreach(t cp_util cp_core cp_cli cp_report cp_pipeline cp_render cp_study cartpend cartpend_engine)
  if(TARGET ${t})
    add_dependencies(${t} cp_version)
  endif()
endforeach()
