/* shader.c: read, compile and link the scene's GLSL files. */
#include "shader.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "fs.h"

/* Compile one file; on failure err gets the file name and the info log. */
static int compile(const cp_gl *gl, const char *path, GLenum type, GLuint *out, char *err, size_t errsz) {
  char *src = NULL, log[4096] = "";
  size_t n = 0;
  GLint ok = 0, len = 0;
  GLuint sh;
  if (fs_read_all(path, &src, &n, err, errsz) != 0) return -1;
  sh = gl->CreateShader(type);
  if (!sh) {
    snprintf(err, errsz, "%s: glCreateShader failed (%s)", path, glfn_error_name(gl->GetError()));
    free(src);
    return -1;
  }
  {
    const GLchar *s = src;
    len = (GLint)n;
    gl->ShaderSource(sh, 1, &s, &len);
  }
  gl->CompileShader(sh);
  free(src);
  gl->GetShaderiv(sh, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    gl->GetShaderInfoLog(sh, (GLsizei)sizeof log, NULL, log);
    snprintf(err, errsz, "%s: compile failed:\n%s", path, log);
    gl->DeleteShader(sh);
    return -1;
  }
  *out = sh;
  return 0;
}

int shader_build(const cp_gl *gl, const char *dir, const char *vs_name, const char *fs_name, GLuint *prog,
                 char *err, size_t errsz) {
  char log[4096] = "";
  cp_str vpath = {0}, fpath = {0};
  GLuint vs = 0, fsh = 0, p;
  GLint ok = 0;
  int rc = -1;
  if (str_path(&vpath, dir, vs_name) != 0 || str_path(&fpath, dir, fs_name) != 0) {
    snprintf(err, errsz, "shader_build: out of memory");
    goto done;
  }
  if (compile(gl, vpath.s, GL_VERTEX_SHADER, &vs, err, errsz) != 0) goto done;
  if (compile(gl, fpath.s, GL_FRAGMENT_SHADER, &fsh, err, errsz) != 0) {
    gl->DeleteShader(vs);
    goto done;
  }
  p = gl->CreateProgram();
  gl->AttachShader(p, vs);
  gl->AttachShader(p, fsh);
  gl->BindAttribLocation(p, 0, "a_pos");
  gl->BindAttribLocation(p, 1, "a_nrm");
  gl->LinkProgram(p);
  /* the program keeps the compiled stages; the shader objects can go */
  gl->DeleteShader(vs);
  gl->DeleteShader(fsh);
  gl->GetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    gl->GetProgramInfoLog(p, (GLsizei)sizeof log, NULL, log);
    snprintf(err, errsz, "%s + %s: link failed:\n%s", vpath.s, fpath.s, log);
    gl->DeleteProgram(p);
    goto done;
  }
  *prog = p;
  rc = 0;
done:
  str_free(&vpath);
  str_free(&fpath);
  return rc;
}
