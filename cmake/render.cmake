# render: frame states -> pixels (OpenGL 3.3 core via OSMesa or EGL) -> PNG
# frames (libdeflate, encoded in worker threads; libpng reads them back).  Libraries: cp_png (libpng
# writer), cp_render (scene, back ends, overlay), cp_anim (frame sequences).
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(DEFLATE REQUIRED IMPORTED_TARGET libdeflate)
pkg_check_modules(PANGOCAIRO REQUIRED IMPORTED_TARGET pangocairo cairo)

add_library(cp_png STATIC src/pngio.c)
target_include_directories(cp_png PUBLIC src)
# frames are compressed with libdeflate (faster than zlib, see pngio.h), read back with libpng
target_link_libraries(cp_png PUBLIC cp_util PkgConfig::PNG PRIVATE PkgConfig::DEFLATE)

set(CP_SHADER_INSTALL_DIR ${CMAKE_INSTALL_PREFIX}/share/cartpend/shaders)
add_library(cp_render STATIC src/render/render.c src/render/render_scene.c src/render/render_post.c src/render/glfn.c src/render/glctx.c
  src/render/glctx_osmesa.c src/render/glctx_egl.c src/render/mesh.c src/render/shader.c
  src/render/overlay.c src/render/aa.c)
target_include_directories(cp_render PUBLIC src/render src)
# the CPU anti-aliasing is the hot loop of every frame: let it vectorise, and
# let lrintf be the one rounding instruction (-fno-math-errno changes only
# errno, which lrintf of a value in 0..255 never sets; same pixels)
set_source_files_properties(src/render/aa.c PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno")
target_compile_definitions(cp_render PRIVATE CP_SHADER_INSTALL_DIR="${CP_SHADER_INSTALL_DIR}")
target_link_libraries(cp_render PUBLIC cp_core cp_util PkgConfig::PANGOCAIRO Threads::Threads m ${CMAKE_DL_LIBS})

# Back ends are optional: a build with neither still builds, and
# render_create then says which one is missing.  The GL entry points come
# from each back end's proc-address lookup, so libGL itself is not linked;
# nor are libOSMesa and libEGL: only their headers are used here, and the
# library is opened (dlopen) when the first frame is rendered, so commands
# that draw no frame do not load libLLVM (glctx.h).
set(CP_RENDER_BACKENDS "")
if(CARTPEND_WITH_OSMESA)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
  if(OSMESA_FOUND)
    target_compile_definitions(cp_render PRIVATE CP_HAVE_OSMESA=1)
    target_include_directories(cp_render PRIVATE ${OSMESA_INCLUDE_DIRS})
    list(APPEND CP_RENDER_BACKENDS osmesa)
  else()
    message(WARNING "render: osmesa not found (libosmesa6-dev); building without the OSMesa back end")
  endif()
endif()
if(CARTPEND_WITH_EGL)
  pkg_check_modules(EGL IMPORTED_TARGET egl)
  if(EGL_FOUND)
    target_compile_definitions(cp_render PRIVATE CP_HAVE_EGL=1)
    target_include_directories(cp_render PRIVATE ${EGL_INCLUDE_DIRS})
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

# tests: renderer geometry, PNG writer, frame sequences.  A test exits 77
# (skipped) only when no OpenGL context can be made on this machine; the
# back ends this build has are passed in CARTPEND_TEST_GL, and one of those
# that cannot make a context fails (tests/render_gate.h).
cp_add_test(test_png cp_png)
cp_add_test(test_render cp_render cp_png)
cp_add_test(test_render_backends cp_render)
cp_add_test(test_anim cp_anim)
cp_add_test(test_still_labels cp_anim)
set(CP_GL_TESTS test_render test_render_backends test_anim test_still_labels)
string(REPLACE ";" "," CP_TEST_GL "${CP_RENDER_BACKENDS}")
set_tests_properties(${CP_GL_TESTS} PROPERTIES SKIP_RETURN_CODE 77)
set_property(TEST ${CP_GL_TESTS} APPEND PROPERTY ENVIRONMENT "CARTPEND_TEST_GL=${CP_TEST_GL}")

# The render test against a shader folder with junk appended to scene.frag
# must fail (exit 1), not skip and not pass: a broken shader is a defect.
set(CP_BROKEN_SHADERS ${CMAKE_BINARY_DIR}/shaders-broken)
foreach(f scene.vert scene.frag flat.frag)
  file(READ ${CMAKE_SOURCE_DIR}/shaders/${f} CP_SHADER_SRC)
  if(f STREQUAL "scene.frag")
    string(APPEND CP_SHADER_SRC "\nthis line is not GLSL\n")
  endif()
  file(WRITE ${CP_BROKEN_SHADERS}/${f} "${CP_SHADER_SRC}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/shaders/${f})
endforeach()
add_test(NAME test_render_broken_shader COMMAND sh -c "\"$0\"; rc=$?; [ $rc -eq 77 ] && exit 77; [ $rc -eq 1 ]"
  $<TARGET_FILE:test_render>)
set_tests_properties(test_render_broken_shader PROPERTIES SKIP_RETURN_CODE 77
  ENVIRONMENT "CARTPEND_SHADER_DIR=${CP_BROKEN_SHADERS};CARTPEND_TEST_GL=${CP_TEST_GL}")

if(CARTPEND_SANITIZE)
  # fontconfig and Mesa keep process-lifetime allocations; see the file
  set_property(TEST test_png ${CP_GL_TESTS} test_render_broken_shader APPEND PROPERTY
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/test_render_lsan.supp:print_suppressions=0")
endif()

add_executable(bench_render bench/bench_render.c)
target_link_libraries(bench_render PRIVATE cp_anim cp_warnings)
