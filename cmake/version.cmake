# Writes OUT (generated/version.h) from SRC/src/version.h.in with the commit
# the tree is at now.  Run at configure time and again at every build (the
# cp_version target): a commit read only when CMake configured goes stale
# after the next pull.  configure_file rewrites OUT only when its text
# changes, so a build with no new commit recompiles nothing.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${SRC} OUTPUT_VARIABLE CP_GIT_COMMIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT CP_GIT_COMMIT)
  set(CP_GIT_COMMIT "unknown")
else()
  # uncommitted changes to tracked files: say so, the commit alone would lie
  execute_process(COMMAND git diff --quiet HEAD --
    WORKING_DIRECTORY ${SRC} RESULT_VARIABLE dirty ERROR_QUIET)
  if(dirty EQUAL 1)
    string(APPEND CP_GIT_COMMIT "-dirty")
  endif()
endif()
set(PROJECT_VERSION ${VERSION})
set(CMAKE_SOURCE_DIR ${SRC})
set(CMAKE_BINARY_DIR ${BIN})
configure_file(${SRC}/src/version.h.in ${OUT} @ONLY)
