/* glfn.h: back end's proc-address lookup -> table of OpenGL 3.3 core entry points.
 *
 * The entry points are loaded by hand from OSMesaGetProcAddress or
 * eglGetProcAddress rather than through libepoxy: epoxy knows GLX/EGL/WGL but
 * not OSMesa, and linking libGL beside libOSMesa would give two competing sets
 * of gl* symbols.  With one explicit table per context both back ends share
 * all drawing code and neither needs libGL at link time. */
#ifndef CP_GLFN_H
#define CP_GLFN_H

#include <stddef.h>

#include <GL/glcorearb.h>

/* Generic function pointer, as returned by the back ends' lookups. */
typedef void (*cp_glproc)(void);
/* Proc-address lookup of one back end ("glClear" -> function or NULL). */
typedef cp_glproc (*cp_getproc_fn)(const char *name);

/* X(type, name): every function the renderer calls, without the gl prefix. */
#define CP_GL_FUNCS(X)                                                   \
  X(PFNGLGETSTRINGPROC, GetString)                                       \
  X(PFNGLGETINTEGERVPROC, GetIntegerv)                                   \
  X(PFNGLGETERRORPROC, GetError)                                         \
  X(PFNGLVIEWPORTPROC, Viewport)                                         \
  X(PFNGLCLEARCOLORPROC, ClearColor)                                     \
  X(PFNGLCLEARPROC, Clear)                                               \
  X(PFNGLENABLEPROC, Enable)                                             \
  X(PFNGLDISABLEPROC, Disable)                                           \
  X(PFNGLDEPTHFUNCPROC, DepthFunc)                                       \
  X(PFNGLDEPTHMASKPROC, DepthMask)                                       \
  X(PFNGLBLENDFUNCPROC, BlendFunc)                                       \
  X(PFNGLSTENCILFUNCPROC, StencilFunc)                                   \
  X(PFNGLSTENCILOPPROC, StencilOp)                                       \
  X(PFNGLSTENCILMASKPROC, StencilMask)                                   \
  X(PFNGLFRONTFACEPROC, FrontFace)                                       \
  X(PFNGLCULLFACEPROC, CullFace)                                         \
  X(PFNGLPOLYGONOFFSETPROC, PolygonOffset)                               \
  X(PFNGLREADPIXELSPROC, ReadPixels)                                     \
  X(PFNGLREADBUFFERPROC, ReadBuffer)                                     \
  X(PFNGLPIXELSTOREIPROC, PixelStorei)                                   \
  X(PFNGLFINISHPROC, Finish)                                             \
  X(PFNGLDRAWARRAYSPROC, DrawArrays)                                     \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                           \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                           \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)           \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)             \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                     \
  X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                         \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                         \
  X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, RenderbufferStorageMultisample) \
  X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                   \
  X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer)                           \
  X(PFNGLCREATESHADERPROC, CreateShader)                                 \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                                 \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                               \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                                   \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                         \
  X(PFNGLDELETESHADERPROC, DeleteShader)                                 \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                               \
  X(PFNGLATTACHSHADERPROC, AttachShader)                                 \
  X(PFNGLBINDATTRIBLOCATIONPROC, BindAttribLocation)                     \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                                   \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                 \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                       \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                               \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                                     \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                     \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                         \
  X(PFNGLUNIFORMMATRIX3FVPROC, UniformMatrix3fv)                         \
  X(PFNGLUNIFORM3FVPROC, Uniform3fv)                                     \
  X(PFNGLUNIFORM4FVPROC, Uniform4fv)                                     \
  X(PFNGLUNIFORM1FPROC, Uniform1f)                                       \
  X(PFNGLUNIFORM1IPROC, Uniform1i)                                       \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                           \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                           \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                     \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                                     \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                                     \
  X(PFNGLBUFFERDATAPROC, BufferData)                                     \
  X(PFNGLBUFFERSUBDATAPROC, BufferSubData)                               \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                               \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                   \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)

/* The loaded table: gl->Clear(...) etc. */
typedef struct {
#define CP_GL_FIELD(type, name) type name;
  CP_GL_FUNCS(CP_GL_FIELD)
#undef CP_GL_FIELD
} cp_gl;

/* Fill gl from lookup (the context must be current).  Returns 0, or -1 with
 * "missing OpenGL entry point glX" in err. */
int glfn_load(cp_gl *gl, cp_getproc_fn lookup, char *err, size_t errsz);

/* Name of a GL error code ("GL_INVALID_OPERATION"). */
const char *glfn_error_name(GLenum e);

#endif
