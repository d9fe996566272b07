/* shader.h: shader file names -> linked GLSL program, errors with file and info log. */
#ifndef CP_SHADER_H
#define CP_SHADER_H

#include <stddef.h>

#include "glfn.h"

/* Compile dir/vs_name and dir/fs_name and link them (attribute 0 = a_pos,
 * 1 = a_nrm).  On failure returns -1 with "path: compile failed:\n<GL info
 * log>" (the log gives "0:line(col)") or the link log in err. */
int shader_build(const cp_gl *gl, const char *dir, const char *vs_name, const char *fs_name, GLuint *prog,
                 char *err, size_t errsz);

#endif
