/* glfn.c: fill the OpenGL entry-point table from a back end's lookup. */
#include "glfn.h"

#include <stdio.h>

int glfn_load(cp_gl *gl, cp_getproc_fn lookup, char *err, size_t errsz) {
  cp_glproc p;
  /* one lookup per entry; a NULL means the driver lacks the function */
#define CP_GL_LOAD(type, name)                                                   \
  p = lookup("gl" #name);                                                        \
  if (!p) {                                                                      \
    snprintf(err, errsz, "missing OpenGL entry point gl%s", #name);              \
    return -1;                                                                   \
  }                                                                              \
  gl->name = (type)p;
  CP_GL_FUNCS(CP_GL_LOAD)
#undef CP_GL_LOAD
  return 0;
}

const char *glfn_error_name(GLenum e) {
  switch (e) {
    case GL_NO_ERROR: return "GL_NO_ERROR";
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    default: return "unknown GL error";
  }
}
