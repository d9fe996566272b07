# render: frame states -> pixels (OpenGL 3.3 core via OSMesa or EGL) -> PNG
# frames (libpng, encoded in worker threads).  Libraries: cp_png (libpng
# writer), cp_render (scene, back ends, overlay), cp_anim (frame sequences).
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(PANGOCAIRO REQUIRED IMPORTED_TARGET pangocairo cairo)

add_library(cp_png STATIC src/pngio.c)
target_include_directories(cp_png PUBLIC src)
target_link_libraries(cp_png PUBLIC cp_util PkgConfig::PNG)

set(CP_SHADER_INSTALL_DIR ${CMAKE_INSTALL_PREFIX}/share/cartpend/shaders)
add_library(cp_render STATIC src/render/render.c src/render/glfn.c src/render/glctx.c
  src/render/glctx_osmesa.c src/render/glctx_egl.c src/render/mesh.c src/render/shader.c
  src/render/overlay.c src/render/aa.c)
target_include_directories(cp_render PUBLIC src/render src)
# the CPU anti-aliasing is the hot loop of every frame: let it vectorise
set_source_files_properties(src/render/aa.c PROPERTIES COMPILE_OPTIONS -O3)
target_compile_definitions(cp_render PRIVATE CP_SHADER_INSTALL_DIR="${CP_SHADER_INSTALL_DIR}")
target_link_libraries(cp_render PUBLIC cp_core cp_util PkgConfig::PANGOCAIRO Threads::Threads m)

# Back ends are optional: a build with neither still builds, and
# render_create then says which one is missing.  The GL entry points come
# from each back end's proc-address lookup, so libGL itself is not linked.
set(CP_RENDER_BACKENDS "")
if(CARTPEND_WITH_OSMESA)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
  if(OSMESA_FOUND)
    target_compile_definitions(cp_render PRIVATE CP_HAVE_OSMESA=1)
    target_link_libraries(cp_render PUBLIC PkgConfig::OSMESA)
    list(APPEND CP_RENDER_BACKENDS osmesa)
  else()
    message(WARNING "render: osmesa not found (libosmesa6-dev); building without the OSMesa back end")
  endif()
endif()
if(CARTPEND_WITH_EGL)
  pkg_check_modules(EGL IMPORTED_TARGET egl)
  if(EGL_FOUND)
    target_compile_definitions(cp_render PRIVATE CP_HAVE_EGL=1)
    target_link_libraries(cp_render PUBLIC PkgConfig::EGL)
    list(APPEND CP_RENDER_BACKENDS egl)
  else()
    message(WARNING "render: egl not found (libegl-dev); building without the EGL back end")
  endif()
endif()
message(STATUS "render: back ends: ${CP_RENDER_BACKENDS}")

add_library(cp_anim STATIC src/anim.c)
target_include_directories(cp_anim PUBLIC src)
target_link_libraries(cp_anim PUBLIC cp_render cp_png Threads::Threads)

install(DIRECTORY shaders/ DESTINATION share/cartpend/shaders)

# tests: renderer geometry, PNG writer, frame sequences.  A test whose back
# end is missing at run time exits 77 and shows as skipped.
cp_add_test(test_png cp_png)
cp_add_test(test_render cp_render cp_png)
cp_add_test(test_render_backends cp_render)
cp_add_test(test_anim cp_anim)
cp_add_test(test_still_labels cp_anim)
set_tests_properties(test_render test_render_backends test_anim test_still_labels PROPERTIES SKIP_RETURN_CODE 77)
if(CARTPEND_SANITIZE)
  # fontconfig and Mesa keep process-lifetime allocations; see the file
  set_tests_properties(test_png test_render test_render_backends test_anim test_still_labels PROPERTIES
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/test_render_lsan.supp:print_suppressions=0")
endif()

add_executable(bench_render bench/bench_render.c)
target_link_libraries(bench_render PRIVATE cp_anim cp_warnings)
